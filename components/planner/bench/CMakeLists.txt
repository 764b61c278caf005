slider_add_bench(NAME planner_bench SOURCES planner_bench.cpp
  DEPS planner_core nlohmann_json::nlohmann_json)
if(TARGET planner_bench)
  target_include_directories(planner_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/test)
endif()
