# slider_detect_tags: runs the perception core's TagDetector on image files, prints JSON.
add_executable(slider_detect_tags detect_tags.cpp)
target_link_libraries(slider_detect_tags PRIVATE perception_core opencv_imgcodecs CLI11::CLI11
  nlohmann_json::nlohmann_json)
slider_target_defaults(slider_detect_tags)
install(TARGETS slider_detect_tags RUNTIME DESTINATION bin)

slider_add_test(NAME perception_detect_tags_test LABEL unit
  SOURCES test/detect_tags_test.cpp
  DEPS perception_test_support opencv_imgcodecs nlohmann_json::nlohmann_json)
if(TARGET perception_detect_tags_test)
  target_compile_definitions(perception_detect_tags_test PRIVATE
    SLIDER_DETECT_TAGS_EXE="$<TARGET_FILE:slider_detect_tags>")
  add_dependencies(perception_detect_tags_test slider_detect_tags)
endif()
