# node of planner: viewpoint/clusters + topology/graph + map + odom -> planning/trajectory + planning/status
slider_add_node(NAME slider_planner SOURCES planner_node.cpp DEPS planner_core slider::map)

# Component test (real process over DDS). slider_test_support is defined later, in tests/.
if(SLIDER_BUILD_TESTS)
  slider_add_test(NAME planner_node_test LABEL component SOURCES test/planner_node_test.cpp
    DEPS slider_test_support TIMEOUT 120)
  add_dependencies(planner_node_test slider_planner)
endif()
