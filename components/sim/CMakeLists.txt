add_subdirectory(core)
if(NOT SLIDER_CORES_ONLY)
  add_subdirectory(node)
endif()

# sim_snapshot: PNG pictures (top view with targets, one rendered camera frame).
add_executable(sim_snapshot tools/sim_snapshot.cpp)
target_link_libraries(sim_snapshot PRIVATE sim_core opencv_core opencv_imgproc opencv_imgcodecs)
slider_target_defaults(sim_snapshot)

slider_add_bench(NAME sim_bench SOURCES bench/sim_bench.cpp DEPS sim_core nlohmann_json::nlohmann_json)

# target_probe: why a run missed its targets (the run's trajectory through the observation model).
if(NOT SLIDER_CORES_ONLY)
  add_executable(target_probe tools/target_probe.cpp)
  target_link_libraries(target_probe PRIVATE sim_core slider::node nlohmann_json::nlohmann_json)
  target_include_directories(target_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)
  slider_target_defaults(target_probe)
endif()
