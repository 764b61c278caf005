#pragma once
// The planner YAML's limits and local sections -> LocalPlannerConfig: shared by the node and
// planner_bench (--config / --set), so the bench flies what the node would.
#include "slider/node/config.h"
#include "slider/planner/local_planner.h"

namespace slider::planner {

// `planner` is the component's section (config/planner.yaml's `planner:`).
inline void readLocalConfig(const config::Section& planner, LocalPlannerConfig& l) {
  auto lim = planner.section("limits");
  lim.get("v_max", l.v_max, {0.1, 20.0}, "m/s");
  lim.get("a_max", l.a_max, {0.1, 30.0}, "m/s^2");
  lim.get("yaw_rate_max", l.yaw_rate_max, {0.1, 10.0}, "rad/s");
  auto loc = planner.section("local");
  loc.get("horizon_m", l.horizon_m, {0.5, 200.0}, "m");
  loc.get("window_margin_m", l.window_margin_m, {0.0, 20.0}, "m");
  loc.get("astar_resolution_m", l.astar_resolution_m, {0.05, 2.0}, "m");
  loc.get("corridor_max_grow_m", l.corridor_max_grow_m, {0.1, 20.0}, "m");
  loc.get("yaw_view_dist_m", l.yaw_view_dist_m, {0.0, 100.0}, "m");
  loc.get("escape_never_deeper", l.escape_never_deeper);
  loc.get("keep_previous_min_s", l.keep_previous_min_s, {0.0, 10.0}, "s");
  loc.get("cruise_speed_ratio", l.cruise_speed_ratio, {0.01, 1.0});
  loc.get("alloc_accel_ratio", l.alloc_accel_ratio, {0.01, 1.0});
  loc.get("relax_corridor", l.relax_corridor);
  loc.get("optimize", l.optimize);
  loc.get("opt_time_weight", l.opt_time_weight, {1.0, 1e6});
  loc.get("opt_limit_ratio", l.opt_limit_ratio, {0.5, 1.0});
  loc.get("opt_max_iterations", l.opt_max_iterations, {1, 1000});
  l.validate();
}

}  // namespace slider::planner
