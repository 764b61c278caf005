#pragma once
// The simulator YAML's world, targets and observation keys -> SimulatorConfig: shared by the
// node and target_probe (--config / --set), so the probe rebuilds the world, the targets and
// the observation model the node ran.
#include <string>
#include <vector>

#include "slider/node/config.h"
#include "slider/sim/simulator.h"

namespace slider::sim {

// `c` is the component's section (config/sim.yaml's `sim:`). Keys absent keep cfg's values; the
// sensors, the clock and the lockstep keys are the node's own and are not read here.
inline void readWorldConfig(const config::Section& c, SimulatorConfig& cfg) {
  auto w = c.section("world");
  w.getChoice("kind", cfg.world.kind, {"forest", "garage", "campus", "file"});
  w.get("seed", cfg.world.seed);
  w.get("resolution_m", cfg.world.resolution_m, {0.01, 1.0}, "m");
  w.get("density", cfg.world.density, {0.1, 3.0});
  w.get("map_path", cfg.world.map_path);
  std::vector<double> bounds, start;
  w.get("map_bounds", bounds, 6);
  if (!bounds.empty()) {
    core::Aabb b;
    b.extend(core::Vec3(bounds[0], bounds[1], bounds[2]));
    b.extend(core::Vec3(bounds[3], bounds[4], bounds[5]));
    cfg.world.map_bounds = b;
  }
  w.get("map_padding_m", cfg.world.map_padding_m, {0.0, 50.0}, "m");
  w.get("map_add_ground", cfg.world.map_add_ground);
  w.get("start", start, 4);  // x y z yaw (m, m, m, rad)
  if (!start.empty()) cfg.world.start_pose_w = core::Pose::fromYaw(core::Vec3(start[0], start[1], start[2]), start[3]);

  auto t = c.section("targets");
  t.get("count", cfg.targets.count, {0, 587});
  t.get("seed", cfg.targets.seed);
  t.get("first_tag_id", cfg.targets.first_tag_id, {0, 586});
  t.get("min_height_m", cfg.targets.min_height_m, {0.0, 100.0}, "m");
  t.get("max_height_m", cfg.targets.max_height_m, {0.0, 100.0}, "m");
  t.get("min_separation_m", cfg.targets.min_separation_m, {0.0, 100.0}, "m");
  t.get("max_normal_z", cfg.targets.max_normal_z, {0.0, 1.0});

  auto o = c.section("observation");
  o.get("r_good_m", cfg.observation.r_good_m, {0.1, 50.0}, "m");
  o.get("r_camera_m", cfg.observation.r_camera_m, {0.1, 50.0}, "m");
  o.get("max_view_angle_deg", cfg.observation.max_view_angle_deg, {1.0, 90.0}, "deg");

  auto v = c.section("vehicle");
  v.get("robot_radius_m", cfg.vehicle.robot_radius_m, {0.01, 2.0}, "m");
  v.get("v_max_mps", cfg.vehicle.v_max_mps, {0.1, 50.0}, "m/s");
  v.get("a_max_mps2", cfg.vehicle.a_max_mps2, {0.1, 100.0}, "m/s^2");
  v.get("limit_tolerance", cfg.vehicle.limit_tolerance, {0.0, 1.0});
  cfg.targets.robot_radius_m = cfg.vehicle.robot_radius_m;  // the targets' reachability test
}

}  // namespace slider::sim
