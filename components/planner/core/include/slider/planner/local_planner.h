#pragma once
// Local level of the hierarchical planner (SUPER-style, our own code): guide path (A* on the
// inflated grid, unknown = free) toward a local goal taken from the reference path, a safe
// corridor of axis-aligned boxes around it, and a piecewise-quintic minimum-jerk trajectory
// (closed-form, MINCO-like linear system, iterative time scaling and waypoint insertion) that
// stays inside the corridor and within v_max / a_max, with cubic yaw pieces within a yaw-rate
// limit. Every returned trajectory has been checked densely against the map.
#include <cstdint>
#include <string>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/occupancy_query.h"
#include "slider/core/trajectory.h"
#include "slider/planner/min_jerk.h"

namespace slider::planner {

using core::Vec3;

struct LocalPlannerConfig {
  double v_max = 5.0;                // m/s, (0, 20]
  double a_max = 5.0;                // m/s^2, (0, 30]
  double yaw_rate_max = 1.5;         // rad/s, (0, 10]
  double cruise_speed_ratio = 0.8;   // time allocation cruise speed / v_max, (0, 1]
  double alloc_accel_ratio = 0.5;    // time allocation acceleration / a_max, (0, 1]
  double horizon_m = 12.0;           // reference path kept this far along (m), (0, 200]
  double window_margin_m = 1.0;      // local goal stays this far inside the window (m), [0, 20]
  double astar_resolution_m = 0.2;   // A* cell size (m), (0, 2]; >= map resolution
  int astar_max_expansions = 80000;  // [100, 1e7]
  double astar_heuristic_weight = 1.5;  // [1, 5]
  double astar_search_margin_m = 3.0;   // A* box = bbox(start, goal, reference in window) + margin (m), [0.5, 50]
  double corridor_seed_len_m = 1.5;  // longest guide segment per box (m), [0.2, 20]
  double corridor_max_grow_m = 2.0;  // box growth beyond its seed per side (m), (0, 20]
  int max_refine_iterations = 30;    // corridor / limit refinement rounds, [1, 100]
  double corridor_slowdown = 1.2;    // a piece leaving its box is split and its time scaled by this, [1, 2]
  // true: when no trajectory inside the corridor is found within the limits, the unsplit
  // waypoints are refined for the limits only and the dense map check decides.
  bool relax_corridor = false;
  // Trajectory optimisation first (min_jerk.h optimizeInCorridor): inner waypoints free in
  // their boxes, durations traded against jerk; used when exactly inside the boxes and the
  // limits, else the fixed-waypoint refinement runs. Up to opt_max_pieces boxes.
  bool optimize = true;
  int opt_max_pieces = 24;           // [1, 200]
  double opt_time_weight = 2000.0;   // rho, (0, 1e6]: jerk integral per second of flight
  double opt_limit_ratio = 0.93;     // the penalties keep speed / acceleration under this fraction of the limits, (0, 1]
  int opt_max_iterations = 60;       // L-BFGS iterations, [1, 1000]
  double check_dt_s = 0.01;          // dense check step (s), (0, 0.1]
  double yaw_view_dist_m = 3.0;      // within this remaining distance yaw turns to the goal yaw (m), [0, 100]
  // true: while escaping from an inflated start the trajectory may not go deeper into the
  // inflated layer than the start (false: anything within start_escape_m of it is allowed).
  bool escape_never_deeper = true;
  double start_escape_m = 0.5;       // start inside the inflated layer: this close to it the trajectory may cross the layer, never deeper than the start (m), [0, 5]
  double min_plan_dist_m = 0.05;     // closer than this to the local goal: hover there (m), (0, 1]
  // When A* cannot reach the local goal: false = brake and report kNoGuidePath (the robot is
  // stuck, e.g. in a U-shaped trap without a topological reference); true = fly to the
  // reachable cell closest to the local goal.
  bool allow_partial_guide = false;
  // A failed plan keeps the trajectory being flown when the robot is on it, at least this much
  // of it is left and it is still free in the current map (it ends at rest, so it is a safe
  // plan by itself); the next replan tries again. 0 = off: every failure brakes (s), [0, 10].
  double keep_previous_min_s = 0.5;
  void validate() const;
};

// Start state of a plan.
struct PlanStart {
  Vec3 position_w = Vec3::Zero();
  Vec3 velocity_w = Vec3::Zero();
  Vec3 acceleration_w = Vec3::Zero();
  double yaw_rad = 0.0;
  double yaw_rate = 0.0;
  // The state of a trajectory being flown, as a start.
  static PlanStart from(const core::TrajectoryState& st) {
    return {st.position, st.velocity, st.acceleration, st.yaw, st.yaw_rate};
  }
};

enum class LocalFailure : std::uint8_t {
  kNone = 0,
  kStartInvalid = 1,        // start state not finite
  kNoGuidePath = 2,         // A* found nothing (start enclosed)
  kCorridorFailed = 3,      // could not build a box around a guide segment
  kTrajectoryFailed = 4,    // no trajectory inside the corridor within the limits
  kCollision = 5,           // trajectory failed the dense map check
};
const char* toString(LocalFailure f);

struct LocalPlanStats {
  int astar_expansions = 0;
  int guide_points = 0;
  bool guide_reached_goal = false;   // false: partial guide path to the closest reachable cell
  int corridor_boxes = 0;
  int refine_iterations = 0;
  bool corridor_relaxed = false;     // no trajectory inside the corridor: one within the limits, checked densely
  bool optimized = false;            // the trajectory is the optimiser's (free waypoints), not the refinement's
  int opt_iterations = 0;            // L-BFGS iterations run (0: not tried)
  int pieces = 0;
  double max_speed = 0.0, max_accel = 0.0, max_yaw_rate = 0.0;   // of the returned trajectory
  LocalFailure failure = LocalFailure::kNone;
  bool left_corridor = false;        // kTrajectoryFailed: the last round left the corridor (else it was over the limits)
  std::string detail;
};

struct LocalPlanResult {
  bool success = false;              // trajectory planned toward the local goal
  bool braking = false;              // trajectory is a braking / hold trajectory
  core::Trajectory trajectory;
  Vec3 local_goal_w = Vec3::Zero();
  std::vector<Vec3> guide_path_w;
  std::vector<core::Aabb> corridor;
  LocalPlanStats stats;
};

struct TrajectoryCheck {
  bool collision_free = true;
  bool within_limits = true;
  double first_collision_s = -1.0;   // local time of the first colliding sample
  double max_speed = 0.0, max_accel = 0.0, max_yaw_rate = 0.0;
};

class LocalPlanner {
 public:
  explicit LocalPlanner(const LocalPlannerConfig& cfg = {});

  // Plans from `start` along `reference_w` (polyline from near the robot to the goal; the
  // part beyond horizon_m or outside the window is cut off, the cut point is the local goal).
  // goal_yaw_rad is the yaw wanted at the end when the reference ends inside the horizon.
  // via_w: a point of the reference the trajectory passes through on its way (the goal, when
  // the reference goes on past it toward the next viewpoint). When it lies on the reference
  // before the local goal, the guide path is searched to it and on from it, so it is a
  // waypoint of the trajectory, passed at the speed its turn allows. A via in the inflated
  // layer ends the reference there; one A* cannot reach fails as an unreachable local goal
  // does (kNoGuidePath); one past which no guide path goes on becomes the local goal (the
  // trajectory ends at rest there).
  // On failure returns, with success = false, `previous` unchanged when it can be kept (see
  // keepableLeft), else brake(start, previous, ...).
  // Throws std::invalid_argument on a non-finite start, reference point, via or yaw.
  LocalPlanResult plan(const PlanStart& start, const std::vector<Vec3>& reference_w, double goal_yaw_rad,
                       const core::OccupancyQuery& map, core::TimeNs now_ns,
                       const core::Trajectory* previous = nullptr, const Vec3* via_w = nullptr) const;

  // Braking trajectory from `start`: to a stop along `previous` (if given and usable) within
  // a_max, else along the current velocity, else a hold at the start position. Never returns a
  // trajectory that fails the dense map check except the hold (which does not move).
  LocalPlanResult brake(const PlanStart& start, const core::Trajectory* previous, const core::OccupancyQuery& map,
                        core::TimeNs now_ns) const;

  // Seconds of `previous` left when a failed plan may keep flying it (the start state is on it,
  // at least keep_previous_min_s is left, the rest is free in `map`); 0 when it may not.
  double keepableLeft(const PlanStart& start, const core::Trajectory* previous, const core::OccupancyQuery& map,
                      core::TimeNs now_ns) const;

  // True when the part of `traj` from now_ns to its end hits the inflated map.
  bool isBlocked(const core::Trajectory& traj, const core::OccupancyQuery& map, core::TimeNs now_ns) const;

  // Dense check of a whole trajectory (local time 0..duration) against map and limits.
  TrajectoryCheck check(const core::Trajectory& traj, const core::OccupancyQuery& map,
                        const Vec3* escape_from = nullptr) const;

  // Building blocks (public for tests and the benchmark).
  // Local goal: walk the reference from its start, stop at horizon_m or where it leaves the
  // window shrunk by window_margin_m. *reaches_end = the reference end was kept; *walked_m =
  // the local goal's arc length along the reference.
  Vec3 localGoal(const std::vector<Vec3>& reference_w, const core::OccupancyQuery& map, bool* reaches_end,
                 double* walked_m = nullptr) const;
  // A* (26-connected) on cells of astar_resolution_m; partial path to the closest cell when the
  // goal cannot be reached. Empty when the search is impossible.
  std::vector<Vec3> guidePath(const Vec3& start, const Vec3& goal, const std::vector<Vec3>& reference_w,
                              const core::OccupancyQuery& map, LocalPlanStats& stats) const;
  std::vector<core::Aabb> corridor(const std::vector<Vec3>& path, const core::OccupancyQuery& map,
                                   std::vector<Vec3>& waypoints, LocalPlanStats& stats) const;

  [[nodiscard]] const LocalPlannerConfig& config() const { return cfg_; }

 private:
  LocalPlannerConfig cfg_;
};

}  // namespace slider::planner
