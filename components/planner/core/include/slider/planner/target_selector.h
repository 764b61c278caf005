#pragma once
// Global level of the hierarchical planner (paper Sec. IV-E): an open asymmetric TSP over the
// viewpoint clusters (VC) from the robot, then the order of the viewpoints (one per frontier
// cluster) inside the first VC, giving one concrete goal (position + yaw). Keeps the current
// goal unless a new tour is clearly cheaper (hysteresis), and until the goal is reached or its
// frontier cluster has disappeared.
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "slider/core/viewpoint.h"
#include "slider/planner/atsp.h"
#include "slider/planner/graph_paths.h"

namespace slider::planner {

enum class SelectionMode : std::uint8_t {
  kTour = 0,            // ATSP over VCs + order inside the first VC (SLIDER)
  kGreedyNearest = 1,   // nearest viewpoint by path cost (Yamauchi-style baseline)
};

struct TargetSelectorConfig {
  SelectionMode mode = SelectionMode::kTour;
  double v_max = 5.0;                  // m/s, (0, 20]: path length / v_max is the travel time
  double yaw_rate_max = 1.5;           // rad/s, (0, 10]: yaw time = |dyaw| / yaw_rate_max
  double w_yaw = 0.0;                  // weight of the yaw time, [0, 10]; cost = max(travel, w_yaw * yaw time); 0: omnidirectional sensors, yaw does not matter
  double w_direction = 1.5;            // s per rad of heading change vs. the current velocity, [0, 10]
  double min_speed_for_direction = 0.3;// m/s, [0, 10]: below it no direction penalty
  double no_path_factor = 3.0;         // no graph path: Euclidean distance times this, [1, 100]
  double hysteresis_ratio = 0.8;       // switch goal only if new cost < ratio * keep cost, (0, 1]
  bool follow_previous_tour = false;    // tour mode, no current goal: the same hysteresis for the previous tour's first VC still present
  // Tour mode: the ATSP starts from the previous replan's tour (its VCs still present, the new
  // ones inserted where they cost least) instead of two fresh constructions.
  bool warm_start_tour = false;
  // Tour mode: the VCs within this path length of the robot come first in the tour, in the
  // order the ATSP finds for them (TARE's local horizon: the robot finishes its surroundings
  // before it leaves them); m, [0, 1000], 0 = off.
  double local_first_radius_m = 0.0;
  // Tour mode: also on replans that keep the goal, order the goal's VC from the goal to give
  // SelectionResult::next_w (a small ATSP per replan; the planner asks for it only with fly_through).
  bool next_for_kept_goal = true;
  double goal_reached_dist_m = 0.6;    // m, (0, 10]
  double goal_reached_yaw_rad = M_PI;  // rad, (0, pi]
  AtspConfig atsp;                     // solver for the VC tour and the in-VC order
  void validate() const;
};

struct Goal {
  Vec3 position_w = Vec3::Zero();
  double yaw_rad = 0.0;
  std::uint32_t vc_id = 0;             // viewpoint cluster id (may change when VCs are rebuilt)
  std::uint32_t frontier_id = 0;       // frontier cluster the viewpoint observes (stable key)
};

struct SelectionStats {
  int clusters_used = 0;               // VCs with at least one viewpoint
  int viewpoints = 0;
  int atsp_nodes = 0;
  bool atsp_exact = false;
  bool kept_previous = false;          // current goal kept (hysteresis)
  bool followed_tour = false;          // no goal: the previous tour's next VC kept (hysteresis)
  bool previous_reached = false;
  bool previous_gone = false;
  double new_cost_s = 0.0;             // cost of the best new tour
  double keep_cost_s = 0.0;            // cost of the tour that keeps the current goal
};

struct SelectionResult {
  bool finished = false;               // no viewpoint left
  bool has_goal = false;
  Goal goal;
  std::vector<std::uint32_t> tour;     // VC ids in visiting order
  // Where the tour goes after the goal (the next viewpoint of the first VC, else the next
  // VC's representative): the planner flies through the goal toward it (PlannerConfig::fly_through).
  bool has_next = false;
  Vec3 next_w = Vec3::Zero();
  std::uint32_t remaining_frontier_clusters = 0;
  SelectionStats stats;
  std::string detail;
};

class TargetSelector {
 public:
  explicit TargetSelector(const TargetSelectorConfig& cfg = {});
  // robot_yaw_rad: current heading; velocity used for the direction penalty.
  // Throws std::invalid_argument on non-finite robot state.
  SelectionResult select(const Vec3& robot_w, const Vec3& velocity_w, double robot_yaw_rad,
                         const core::ViewpointClusterSet& vcs, const GraphPathProvider& paths);
  [[nodiscard]] const std::optional<Goal>& currentGoal() const { return goal_; }
  void reset();
  // Gives up the current goal (e.g. after repeated stuck replans): its frontier cluster is
  // skipped until it disappears or every other one has been visited.
  void abandonGoal();
  [[nodiscard]] const TargetSelectorConfig& config() const { return cfg_; }

 private:
  struct Node { Vec3 p; double yaw; std::uint32_t vc_id; std::uint32_t frontier_id; std::size_t vc_index; };
  double transition(double length_m, double yaw_from, double yaw_to) const;
  double robotPenalty(const Vec3& robot, const Vec3& vel, const Vec3& target) const;
  double length(const Eigen::MatrixXd& L, Eigen::Index i, Eigen::Index j, const Vec3& a, const Vec3& b) const;

  TargetSelectorConfig cfg_;
  std::optional<Goal> goal_;
  std::unordered_set<std::uint32_t> visited_;   // frontier ids whose viewpoint was reached
  std::vector<std::uint32_t> previous_tour_;    // VC ids of the last tour, in order
};

}  // namespace slider::planner
