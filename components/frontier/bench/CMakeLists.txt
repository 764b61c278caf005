# Frontier-detection benchmark: F_local vs F_global per scan on a synthetic cluttered flight
# or a recorded simulator flight (slider_record: scan log + map/odom log), figures to JSON.
# sliding_map_core (when built) gives the point-store and grid memory of a replay.
if(TARGET sliding_map_core)
  slider_add_bench(NAME frontier_bench SOURCES frontier_bench.cpp
    DEPS frontier_core sliding_map_core slider::map nlohmann_json::nlohmann_json)
  if(TARGET frontier_bench)
    target_include_directories(frontier_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/test
      ${CMAKE_SOURCE_DIR}/components/topology/bench)
  endif()
endif()
# frontier_probe: why camera frontiers stay open beside a recorded flight's path (the detector's
# view test against the truth world's, per scan).
if(SLIDER_BUILD_BENCH AND TARGET sim_core AND TARGET slider::node)
  add_executable(frontier_probe frontier_probe.cpp)
  target_link_libraries(frontier_probe PRIVATE frontier_core sim_core slider::map slider::node nlohmann_json::nlohmann_json)
  target_include_directories(frontier_probe PRIVATE ${CMAKE_SOURCE_DIR}/components/topology/bench
    ${CMAKE_SOURCE_DIR}/components/frontier/node)
  slider_target_defaults(frontier_probe)
endif()
