# core of frontier (see components/frontier/README.md)
slider_add_core(NAME frontier_core
  SOURCES src/frontier_config.cpp src/sensor_model.cpp src/observation_map.cpp src/pose_history.cpp
          src/frontier_detector.cpp src/scan_log.cpp
  DEPS nanoflann::nanoflann)

slider_add_test(NAME frontier_core_test LABEL unit
  SOURCES test/frontier_detector_test.cpp test/scan_log_test.cpp test/support_test.cpp test/observation_map_test.cpp
  DEPS frontier_core)
if(TARGET frontier_core_test)
  target_include_directories(frontier_core_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
endif()
