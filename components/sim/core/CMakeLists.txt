# core of sim (see components/sim/README.md)
slider_add_core(NAME sim_core
  SOURCES
    src/voxel_world.cpp
    src/world_gen.cpp
    src/map_io.cpp
    src/targets.cpp
    src/lidar.cpp
    src/camera.cpp
    src/observation.cpp
    src/vehicle.cpp
    src/simulator.cpp
  DEPS apriltag::apriltag Threads::Threads)
# image_u8_* (used with apriltag_to_image) live in apriltag-utils, which the core helper's
# allow-list does not name; it is part of the same AprilTag package, so link it here.
target_link_libraries(sim_core PUBLIC apriltag::apriltag-utils)

slider_add_test(NAME sim_core_test LABEL unit TIMEOUT 600
  SOURCES
    test/world_test.cpp
    test/map_io_test.cpp
    test/targets_test.cpp
    test/lidar_test.cpp
    test/camera_test.cpp
    test/vehicle_test.cpp
    test/simulator_test.cpp
  DEPS sim_core)
