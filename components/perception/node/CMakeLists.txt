# node of perception: camera/images + odom -> targets/detections (see ../README.md)
slider_add_node(NAME slider_perception SOURCES perception_node.cpp DEPS perception_core)

# Component test (real process over DDS). slider_test_support is defined later, in tests/
# (added after the components when tests are on); link names resolve at generate time.
if(SLIDER_BUILD_TESTS)
  slider_add_test(NAME perception_node_test LABEL component SOURCES test/perception_node_test.cpp
    DEPS slider_test_support perception_test_support TIMEOUT 120)
  add_dependencies(perception_node_test slider_perception)
endif()
