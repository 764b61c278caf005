# node of ground_station (see components/ground_station/README.md)
slider_add_node(NAME slider_ground_station SOURCES ground_station_node.cpp
  DEPS ground_station_core nlohmann_json::nlohmann_json)

slider_add_test(NAME ground_station_node_test LABEL component SOURCES test/ground_station_node_test.cpp
  DEPS slider_test_support nlohmann_json::nlohmann_json TIMEOUT 120)

# slider_echo: one-line summaries of topics (a debugging aid for operators).
add_executable(slider_echo echo_main.cpp)
target_link_libraries(slider_echo PRIVATE ground_station_core slider::dds slider::msg CLI11::CLI11)
slider_target_defaults(slider_echo)
install(TARGETS slider_echo RUNTIME DESTINATION bin)

# slider_record: records a flight (scans, frontier-cluster deltas, map updates + odometry) for
# the component benchmarks (frontier, vptopo, planner) and the fixture tests; a lockstep
# participant with run_sim.sh --record. The map/odom log format is header-only in
# components/topology/bench/map_odom_log.h (shared with the benches).
if(TARGET frontier_core AND TARGET viewpoint_core)
  slider_add_node(NAME slider_record SOURCES record_main.cpp DEPS frontier_core viewpoint_core CLI11::CLI11)
  target_include_directories(slider_record PRIVATE ${CMAKE_SOURCE_DIR}/components/topology/bench)
endif()
