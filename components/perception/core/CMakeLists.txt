# core of perception (see components/perception/README.md)
slider_add_core(NAME perception_core
  SOURCES
    src/tag_detector.cpp
    src/odometry_buffer.cpp
    src/target_fuser.cpp
  DEPS opencv_core opencv_imgproc apriltag::apriltag Eigen3::Eigen)
# image_u8 helpers of libapriltag live in apriltag-utils (not on the core allow-list of
# slider_add_core, but DDS-free like apriltag itself).
target_link_libraries(perception_core PUBLIC apriltag::apriltag-utils)
add_library(slider::perception_core ALIAS perception_core)

if(SLIDER_BUILD_TESTS OR SLIDER_BUILD_BENCH)
  # Synthetic tag images (pinhole projection of tag patterns into shaded backgrounds), for
  # the unit tests and the benchmark.
  add_library(perception_test_support STATIC test/support/tag_renderer.cpp)
  target_include_directories(perception_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test/support)
  target_link_libraries(perception_test_support PUBLIC perception_core opencv_core opencv_imgproc)
  slider_target_defaults(perception_test_support)
endif()

slider_add_test(NAME perception_core_test LABEL unit
  SOURCES
    test/tag_detector_test.cpp
    test/odometry_buffer_test.cpp
    test/target_fuser_test.cpp
  DEPS perception_core perception_test_support)
