#pragma once
// Shared fixtures: procedural worlds are built once per test binary.
#include "slider/sim/world.h"

namespace slider::sim::test {

inline const World& forest() {
  static const World w = makeForest(1);
  return w;
}
inline const World& garage() {
  static const World w = makeGarage(1);
  return w;
}
inline const World& campus() {
  static const World w = makeCampus(1);
  return w;
}

// An empty box world (ground only) of the given size, start at (1, 1, 1.5).
inline World boxWorld(double x, double y, double z) {
  World w;
  w.name = "box";
  w.grid = VoxelWorld(Aabb{Vec3(0, 0, 0), Vec3(x, y, z)}, 0.1);
  w.grid.fillBox(Vec3(0, 0, 0), Vec3(x, y, 0.099));
  w.flight_z_min_m = 0.1;
  w.flight_z_max_m = z;
  w.start_pose_w = core::Pose::fromYaw(Vec3(1, 1, 1.5), 0.0);
  return w;
}

}  // namespace slider::sim::test
