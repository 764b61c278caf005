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
