# node of frontier: lidar/points + odom + map/update -> frontier/clusters (+ _state) (see ../README.md)
slider_add_node(NAME slider_frontier SOURCES frontier_node.cpp DEPS frontier_core viewpoint_core slider::map)  # viewpoint_core: the cluster-delta file format (checkpoint)

# Component test (real process over DDS). slider_test_support is defined later, in tests/.
if(SLIDER_BUILD_TESTS)
  slider_add_test(NAME frontier_node_test LABEL component SOURCES test/frontier_node_test.cpp
    DEPS slider_test_support frontier_core TIMEOUT 120)
  target_include_directories(frontier_node_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/test)
  add_dependencies(frontier_node_test slider_frontier)
endif()
