# core of planner (see components/planner/README.md)
slider_add_core(NAME planner_core SOURCES
  src/atsp.cpp
  src/graph_paths.cpp
  src/target_selector.cpp
  src/banded_lu.cpp
  src/min_jerk.cpp
  src/local_planner.cpp
  src/planner.cpp)

slider_add_test(NAME planner_core_test LABEL unit SOURCES
  test/atsp_test.cpp
  test/banded_lu_test.cpp
  test/target_selector_test.cpp
  test/local_planner_test.cpp
  test/planner_test.cpp
  DEPS planner_core)
if(TARGET planner_core_test)
  target_include_directories(planner_core_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
endif()
