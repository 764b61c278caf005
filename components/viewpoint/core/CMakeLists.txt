# viewpoint_core: viewpoint generation + incremental viewpoint clustering (see ../README.md)
slider_add_core(NAME viewpoint_core
  SOURCES
    src/viewpoint_config.cpp
    src/viewpoint_generator.cpp
    src/viewpoint_core.cpp
    src/delta_recording.cpp)

slider_add_test(NAME viewpoint_core_test LABEL unit
  SOURCES
    test/viewpoint_generator_test.cpp
    test/viewpoint_core_test.cpp
    test/delta_recording_test.cpp
  DEPS viewpoint_core)
if(TARGET viewpoint_core_test)
  target_include_directories(viewpoint_core_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
endif()
