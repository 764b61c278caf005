#pragma once
// The planner core: target selection (global) + local trajectory planning, one call per
// replan. The node feeds it the latest viewpoint clusters, a shortest-path provider over the
// topological graph, the map replica, the odometry and the trajectory being flown; it returns
// the trajectory to publish and the planner status.
#include <optional>
#include <vector>

#include "slider/core/planning.h"
#include "slider/core/sensor.h"
#include "slider/core/trajectory.h"
#include "slider/core/viewpoint.h"
#include "slider/planner/graph_paths.h"
#include "slider/planner/local_planner.h"
#include "slider/planner/target_selector.h"

namespace slider::planner {

struct PlannerConfig {
  TargetSelectorConfig selector;
  LocalPlannerConfig local;
  // Start the new trajectory from the current one (continuity) when the robot is within this
  // distance of it, else from the odometry (m), (0, 10].
  double replan_deviation_m = 0.5;
  // After this many consecutive stuck replans toward the same goal the goal is abandoned
  // (its frontier cluster skipped), range [1, 1000].
  int max_stuck_replans = 10;
  // A goal toward which the robot has not come closer by progress_min_m within
  // progress_timeout_s of mission time is abandoned too (e.g. a viewpoint the local planner
  // keeps approaching but cannot reach, or one the robot hovers next to without the
  // cluster resolving). 0 disables it. (s), [0, 600]; (m), (0, 10].
  double progress_timeout_s = 8.0;
  double progress_min_m = 0.5;
  // The reference path goes on past the goal toward the next viewpoint of the tour, so the
  // trajectory flies through the goal instead of stopping at it (sensors are omnidirectional:
  // a viewpoint is a place to pass, not to hover at). false: stop at every goal.
  bool fly_through = false;
  void validate() const;
};

struct PlannerInput {
  core::TimeNs now_ns = 0;
  core::Odometry odometry;
  const core::ViewpointClusterSet* clusters = nullptr;    // required
  const GraphPathProvider* paths = nullptr;               // required
  const core::OccupancyQuery* map = nullptr;              // required
  const core::Trajectory* current = nullptr;              // trajectory being flown, may be null
};

struct PlannerOutput {
  core::Trajectory trajectory;
  core::PlannerStatus status;
  SelectionResult selection;
  LocalPlanStats local;
  bool local_success = false;
  bool braking = false;
  std::vector<Vec3> reference_w;   // global path to the goal cut to the horizon
  std::vector<Vec3> guide_path_w;
  std::vector<core::Aabb> corridor;
};

// Cuts a polyline after `length_m` of travel (the cut point is interpolated).
std::vector<Vec3> truncatePath(const std::vector<Vec3>& path_w, double length_m);

class Planner {
 public:
  explicit Planner(const PlannerConfig& cfg = {});
  // Full replan: select a goal, plan toward it. Throws std::invalid_argument when a required
  // input is missing or the odometry is not finite.
  PlannerOutput replan(const PlannerInput& in);
  // replan() in two steps, so that a node can time them separately (Sel. / local planning):
  // replan(in) == planSelected(in, selectGoal(in)).
  PlannerOutput selectGoal(const PlannerInput& in);
  PlannerOutput planSelected(const PlannerInput& in, PlannerOutput selected);
  // Plan to an explicit goal (e.g. return home). Throws std::invalid_argument on a non-finite goal.
  PlannerOutput planToGoal(const PlannerInput& in, const Vec3& goal_w, double goal_yaw_rad);
  // True when the part of the current trajectory still ahead hits the inflated map.
  [[nodiscard]] bool isBlocked(const core::Trajectory& traj, const core::OccupancyQuery& map, core::TimeNs now_ns) const {
    return local_.isBlocked(traj, map, now_ns);
  }
  [[nodiscard]] const TargetSelector& selector() const { return selector_; }
  [[nodiscard]] const LocalPlanner& localPlanner() const { return local_; }
  void reset();

 private:
  PlanStart startState(const PlannerInput& in) const;
  PlannerOutput planAlong(const PlannerInput& in, const PlanStart& s, const Vec3& goal_w, double goal_yaw,
                          PlannerOutput out, const Vec3* next_w = nullptr);
  void validateInput(const PlannerInput& in, bool need_clusters) const;

  PlannerConfig cfg_;
  TargetSelector selector_;
  LocalPlanner local_;
  std::uint64_t next_id_ = 1;
  std::uint32_t replans_ = 0, failed_ = 0;
  int stuck_count_ = 0;
  std::uint32_t stuck_goal_ = 0;
  // Progress toward the current goal (progress_timeout_s).
  std::uint32_t progress_goal_ = 0;
  double progress_best_m_ = 0.0;
  core::TimeNs progress_since_ns_ = 0;
};

}  // namespace slider::planner
