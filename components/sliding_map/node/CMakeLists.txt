# node of sliding_map: lidar/points (+ odom) -> map/update, map/keyframe (see ../README.md)
slider_add_node(NAME slider_sliding_map SOURCES sliding_map_node.cpp DEPS sliding_map_core)

# Component test (real process over DDS). slider_test_support is defined later, in tests/.
if(SLIDER_BUILD_TESTS)
  slider_add_test(NAME sliding_map_node_test LABEL component SOURCES test/sliding_map_node_test.cpp
    DEPS slider_test_support sliding_map_core TIMEOUT 120)
  target_include_directories(sliding_map_node_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/test)
  add_dependencies(sliding_map_node_test slider_sliding_map)
endif()
