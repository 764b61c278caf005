#include "slider/planner/planner.h"

#include <cmath>
#include <stdexcept>

namespace slider::planner {

void PlannerConfig::validate() const {
  selector.validate();
  local.validate();
  if (!(std::isfinite(replan_deviation_m) && replan_deviation_m > 0.0 && replan_deviation_m <= 10.0))
    throw std::invalid_argument("PlannerConfig.replan_deviation_m must be in (0, 10]");
  if (max_stuck_replans < 1 || max_stuck_replans > 1000)
    throw std::invalid_argument("PlannerConfig.max_stuck_replans must be in [1, 1000]");
  if (!(std::isfinite(progress_timeout_s) && progress_timeout_s >= 0.0 && progress_timeout_s <= 600.0))
    throw std::invalid_argument("PlannerConfig.progress_timeout_s must be in [0, 600]");
  if (!(std::isfinite(progress_min_m) && progress_min_m > 0.0 && progress_min_m <= 10.0))
    throw std::invalid_argument("PlannerConfig.progress_min_m must be in (0, 10]");
}

std::vector<Vec3> truncatePath(const std::vector<Vec3>& path_w, double length_m) {
  std::vector<Vec3> out;
  if (path_w.empty()) return out;
  out.push_back(path_w.front());
  double walked = 0.0;
  for (std::size_t k = 1; k < path_w.size(); ++k) {
    const double len = (path_w[k] - path_w[k - 1]).norm();
    if (walked + len >= length_m) {
      const double f = len > 0.0 ? (length_m - walked) / len : 0.0;
      out.push_back(path_w[k - 1] + (path_w[k] - path_w[k - 1]) * f);
      return out;
    }
    walked += len;
    out.push_back(path_w[k]);
  }
  return out;
}

namespace {
// The selector orders the kept goal's VC for its next point only when fly-through uses it.
TargetSelectorConfig selectorFor(const PlannerConfig& cfg) {
  TargetSelectorConfig s = cfg.selector;
  s.next_for_kept_goal = cfg.fly_through;
  return s;
}
}  // namespace

Planner::Planner(const PlannerConfig& cfg) : cfg_(cfg), selector_(selectorFor(cfg)), local_(cfg.local) { cfg_.validate(); }

void Planner::reset() {
  selector_.reset();
  replans_ = failed_ = 0;
  stuck_count_ = 0;
}

void Planner::validateInput(const PlannerInput& in, bool need_clusters) const {
  if ((need_clusters && in.clusters == nullptr) || in.paths == nullptr || in.map == nullptr)
    throw std::invalid_argument("Planner: clusters, paths and map are required inputs");
  const auto& o = in.odometry;
  if (!core::allFinite(o.pose_w.position) || !core::allFinite(o.pose_w.orientation.coeffs()) ||
      !core::allFinite(o.velocity_w) || !core::allFinite(o.angular_velocity_b))
    throw std::invalid_argument("Planner: odometry holds a non-finite value (position, orientation or velocity)");
}

PlanStart Planner::startState(const PlannerInput& in) const {
  PlanStart s;
  const auto& o = in.odometry;
  s.position_w = o.pose_w.position;
  s.velocity_w = o.velocity_w;
  s.yaw_rad = o.pose_w.yaw();
  s.yaw_rate = o.angular_velocity_b.z();
  if (in.current != nullptr && !in.current->pieces.empty()) {
    const double t = core::toSec(in.now_ns - in.current->start_time_ns);
    if (t >= 0.0 && t <= in.current->duration()) {
      const auto st = in.current->evaluate(in.now_ns);
      if ((st.position - s.position_w).norm() < cfg_.replan_deviation_m && core::allFinite(st.position))
        s = PlanStart::from(st);
    }
  }
  return s;
}

PlannerOutput Planner::planAlong(const PlannerInput& in, const PlanStart& s, const Vec3& goal_w, double goal_yaw,
                                 PlannerOutput out, const Vec3* next_w) {
  const GraphPath gp = in.paths->shortestPath(s.position_w, goal_w);
  std::vector<Vec3> full = gp.found && gp.waypoints_w.size() >= 2 ? gp.waypoints_w : std::vector<Vec3>{s.position_w, goal_w};
  full.front() = s.position_w;
  full.back() = goal_w;
  const std::size_t goal_index = full.size() - 1;
  // Pull the string from the robot: skip graph nodes behind it when a later waypoint inside
  // the window is in inflated line of sight (the graph attaches the robot to a nearby node,
  // which may lie behind it). Never past the goal.
  for (std::size_t j = goal_index; j >= 2; --j) {
    if (in.map->inWindow(full[j]) && (full[j] - s.position_w).norm() <= cfg_.local.horizon_m &&
        in.map->lineFree(s.position_w, full[j], true)) {
      full.erase(full.begin() + 1, full.begin() + static_cast<std::ptrdiff_t>(j));
      break;
    }
  }
  // Fly through: go on toward the next viewpoint (graph path, else straight), passing through
  // the goal (the local planner's via point).
  const bool through = next_w != nullptr && cfg_.fly_through && core::allFinite(*next_w) && (*next_w - goal_w).norm() > 1e-3;
  if (through) {
    const GraphPath np = in.paths->shortestPath(goal_w, *next_w);
    if (np.found && np.waypoints_w.size() >= 2) {
      for (std::size_t k = 1; k + 1 < np.waypoints_w.size(); ++k) full.push_back(np.waypoints_w[k]);
    }
    full.push_back(*next_w);
  }
  out.reference_w = truncatePath(full, cfg_.local.horizon_m);
  LocalPlanResult lr = local_.plan(s, out.reference_w, goal_yaw, *in.map, in.now_ns, in.current, through ? &goal_w : nullptr);
  out.trajectory = std::move(lr.trajectory);
  out.local = lr.stats;
  out.local_success = lr.success;
  out.braking = lr.braking;
  out.guide_path_w = std::move(lr.guide_path_w);
  out.corridor = std::move(lr.corridor);
  out.status.has_goal = true;
  out.status.goal_w = goal_w;
  out.status.goal_yaw_rad = goal_yaw;
  const bool no_progress = lr.success && !lr.stats.guide_reached_goal &&
                           out.guide_path_w.size() >= 2 &&
                           (out.guide_path_w.back() - s.position_w).norm() < cfg_.local.min_plan_dist_m;
  if (!lr.success || no_progress) {
    ++failed_;
    out.status.state = core::PlannerState::kStuck;
    out.status.detail = std::string(toString(lr.stats.failure)) + ": " + lr.stats.detail;
  } else {
    out.status.state = core::PlannerState::kExploring;
    out.status.detail = out.selection.detail + (lr.stats.detail.empty() ? "" : "; " + lr.stats.detail);
  }
  return out;
}

PlannerOutput Planner::replan(const PlannerInput& in) { return planSelected(in, selectGoal(in)); }

PlannerOutput Planner::selectGoal(const PlannerInput& in) {
  validateInput(in, true);
  PlannerOutput out;
  const PlanStart s = startState(in);
  out.selection = selector_.select(s.position_w, s.velocity_w, s.yaw_rad, *in.clusters, *in.paths);
  return out;
}

PlannerOutput Planner::planSelected(const PlannerInput& in, PlannerOutput out) {
  validateInput(in, true);
  ++replans_;
  const PlanStart s = startState(in);
  out.status.stamp_ns = in.now_ns;
  out.status.tour = out.selection.tour;
  out.status.remaining_frontier_clusters = out.selection.remaining_frontier_clusters;
  if (out.selection.finished || !out.selection.has_goal) {
    LocalPlanResult br = local_.brake(s, in.current, *in.map, in.now_ns);
    out.trajectory = std::move(br.trajectory);
    out.local = br.stats;
    out.braking = true;
    out.status.state = out.selection.finished ? core::PlannerState::kFinished : core::PlannerState::kIdle;
    out.status.detail = out.selection.detail;
  } else {
    out.status.goal_cluster_id = out.selection.goal.vc_id;
    const Vec3 next = out.selection.next_w;
    out = planAlong(in, s, out.selection.goal.position_w, out.selection.goal.yaw_rad, std::move(out),
                    out.selection.has_next ? &next : nullptr);
    const std::uint32_t fid = out.selection.goal.frontier_id;
    if (out.status.state == core::PlannerState::kStuck) {
      stuck_count_ = (stuck_goal_ == fid) ? stuck_count_ + 1 : 1;
      stuck_goal_ = fid;
      if (stuck_count_ >= cfg_.max_stuck_replans) {
        selector_.abandonGoal();
        stuck_count_ = 0;
        out.status.detail += "; goal abandoned after repeated stuck replans";
      }
    } else {
      stuck_count_ = 0;
    }
    // No progress toward the same goal for progress_timeout_s: give it up.
    const double dist = (s.position_w - out.selection.goal.position_w).norm();
    if (fid != progress_goal_ || dist < progress_best_m_ - cfg_.progress_min_m) {
      progress_goal_ = fid;
      progress_best_m_ = dist;
      progress_since_ns_ = in.now_ns;
    } else if (cfg_.progress_timeout_s > 0.0 && core::toSec(in.now_ns - progress_since_ns_) > cfg_.progress_timeout_s) {
      selector_.abandonGoal();
      progress_goal_ = 0;
      out.status.detail += "; goal abandoned: no progress for " + std::to_string(cfg_.progress_timeout_s) + " s";
    }
  }
  out.trajectory.id = next_id_++;
  out.status.replans = replans_;
  out.status.failed_replans = failed_;
  return out;
}

PlannerOutput Planner::planToGoal(const PlannerInput& in, const Vec3& goal_w, double goal_yaw_rad) {
  validateInput(in, false);
  if (!core::allFinite(goal_w) || !std::isfinite(goal_yaw_rad))
    throw std::invalid_argument("Planner::planToGoal: goal position or yaw is not finite");
  ++replans_;
  PlannerOutput out;
  out.status.stamp_ns = in.now_ns;
  out = planAlong(in, startState(in), goal_w, goal_yaw_rad, std::move(out));
  if (out.status.state == core::PlannerState::kExploring) out.status.state = core::PlannerState::kReturning;
  out.trajectory.id = next_id_++;
  out.status.replans = replans_;
  out.status.failed_replans = failed_;
  return out;
}

}  // namespace slider::planner
