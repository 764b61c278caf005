#pragma once
// The planner YAML's limits, local and selection sections -> LocalPlannerConfig and
// TargetSelectorConfig: shared by the node and planner_bench (--config / --set), so the bench
// flies and selects what the node would.
#include <string>

#include "slider/node/config.h"
#include "slider/planner/graph_paths.h"
#include "slider/planner/local_planner.h"
#include "slider/planner/target_selector.h"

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

// `planner` as above: its mode and selection section. The limits (v_max, yaw_rate_max) come
// from the local config (readLocalConfig first).
inline void readSelectionConfig(const config::Section& planner, const LocalPlannerConfig& l, TargetSelectorConfig& s,
                                TopoGraphPathsConfig& paths) {
  std::string mode = s.mode == SelectionMode::kGreedyNearest ? "greedy" : "tour";
  planner.getChoice("mode", mode, {"tour", "greedy"});
  s.mode = mode == "greedy" ? SelectionMode::kGreedyNearest : SelectionMode::kTour;
  auto sel = planner.section("selection");
  sel.get("w_yaw", s.w_yaw, {0.0, 10.0});
  sel.get("w_direction", s.w_direction, {0.0, 10.0}, "s/rad");
  sel.get("hysteresis_ratio", s.hysteresis_ratio, {0.01, 1.0});
  sel.get("follow_previous_tour", s.follow_previous_tour);
  sel.get("warm_start_tour", s.warm_start_tour);
  sel.get("local_first_radius_m", s.local_first_radius_m);
  sel.get("goal_reached_dist_m", s.goal_reached_dist_m, {0.01, 10.0}, "m");
  sel.get("goal_reached_yaw_rad", s.goal_reached_yaw_rad, {0.01, 3.14159}, "rad");
  sel.get("graph_attach_radius_m", paths.attach_radius_m, {0.1, 1000.0}, "m");
  s.v_max = l.v_max;
  s.yaw_rate_max = l.yaw_rate_max;
  s.validate();
  paths.validate();
}

}  // namespace slider::planner
