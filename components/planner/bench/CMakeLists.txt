# planner_bench: ATSP / Sel. / local planning on synthetic situations, or (--replay DIR) on the
# situations of a recorded simulator flight, rebuilt through the viewpoint and topology cores, or
# (--closed-loop WORLD) flying a goal chain on a simulator world's truth grid.
if(TARGET viewpoint_core AND TARGET topology_core AND TARGET sim_core)
  slider_add_bench(NAME planner_bench SOURCES planner_bench.cpp
    DEPS planner_core viewpoint_core topology_core sim_core slider::map slider::node nlohmann_json::nlohmann_json)
  if(TARGET planner_bench)
    target_include_directories(planner_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/test
      ${CMAKE_CURRENT_SOURCE_DIR}/../node ${CMAKE_SOURCE_DIR}/components/topology/bench)
  endif()
endif()
# seen_floor_probe: why the seen floor allowed the robot at a point of a recorded flight (the
# poses that claimed its column, the beam's path with the truth world's and the map's cells).
if(TARGET sim_core)
  add_executable(seen_floor_probe seen_floor_probe.cpp)
  target_link_libraries(seen_floor_probe PRIVATE sim_core slider::map slider::core)
  target_include_directories(seen_floor_probe PRIVATE ${CMAKE_SOURCE_DIR}/components/topology/bench)
endif()
