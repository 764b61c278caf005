#include "slider/planner/target_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace slider::planner {

void TargetSelectorConfig::validate() const {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!(in(v_max, 0.0, 20.0) && v_max > 0.0)) throw std::invalid_argument("TargetSelectorConfig.v_max must be in (0, 20]");
  if (!(in(yaw_rate_max, 0.0, 10.0) && yaw_rate_max > 0.0)) throw std::invalid_argument("TargetSelectorConfig.yaw_rate_max must be in (0, 10]");
  if (!in(w_yaw, 0.0, 10.0)) throw std::invalid_argument("TargetSelectorConfig.w_yaw must be in [0, 10]");
  if (!in(w_direction, 0.0, 10.0)) throw std::invalid_argument("TargetSelectorConfig.w_direction must be in [0, 10]");
  if (!in(min_speed_for_direction, 0.0, 10.0)) throw std::invalid_argument("TargetSelectorConfig.min_speed_for_direction must be in [0, 10]");
  if (!in(no_path_factor, 1.0, 100.0)) throw std::invalid_argument("TargetSelectorConfig.no_path_factor must be in [1, 100]");
  if (!(in(hysteresis_ratio, 0.0, 1.0) && hysteresis_ratio > 0.0)) throw std::invalid_argument("TargetSelectorConfig.hysteresis_ratio must be in (0, 1]");
  if (!in(local_first_radius_m, 0.0, 1000.0)) throw std::invalid_argument("TargetSelectorConfig.local_first_radius_m must be in [0, 1000]");
  if (!(in(goal_reached_dist_m, 0.0, 10.0) && goal_reached_dist_m > 0.0)) throw std::invalid_argument("TargetSelectorConfig.goal_reached_dist_m must be in (0, 10]");
  if (!(in(goal_reached_yaw_rad, 0.0, M_PI) && goal_reached_yaw_rad > 0.0)) throw std::invalid_argument("TargetSelectorConfig.goal_reached_yaw_rad must be in (0, pi]");
  atsp.validate();
}

TargetSelector::TargetSelector(const TargetSelectorConfig& cfg) : cfg_(cfg) { cfg_.validate(); }

void TargetSelector::reset() {
  goal_.reset();
  visited_.clear();
  previous_tour_.clear();
}

void TargetSelector::abandonGoal() {
  if (goal_) visited_.insert(goal_->frontier_id);
  goal_.reset();
}

double TargetSelector::transition(double length_m, double yaw_from, double yaw_to) const {
  const double travel = length_m / cfg_.v_max;
  const double yaw = cfg_.w_yaw * std::abs(core::wrapAngle(yaw_to - yaw_from)) / cfg_.yaw_rate_max;
  return std::max(travel, yaw);
}

double TargetSelector::robotPenalty(const Vec3& robot, const Vec3& vel, const Vec3& target) const {
  const double speed = vel.norm();
  const Vec3 d = target - robot;
  if (speed < cfg_.min_speed_for_direction || d.norm() < 1e-6) return 0.0;
  const double c = std::clamp(vel.dot(d) / (speed * d.norm()), -1.0, 1.0);
  return cfg_.w_direction * std::acos(c);
}

double TargetSelector::length(const Eigen::MatrixXd& L, Eigen::Index i, Eigen::Index j, const Vec3& a, const Vec3& b) const {
  const double l = L(i, j);
  return std::isfinite(l) ? l : cfg_.no_path_factor * (b - a).norm();
}

SelectionResult TargetSelector::select(const Vec3& robot_w, const Vec3& velocity_w, double robot_yaw_rad,
                                       const core::ViewpointClusterSet& vcs, const GraphPathProvider& paths) {
  if (!core::allFinite(robot_w) || !core::allFinite(velocity_w) || !std::isfinite(robot_yaw_rad))
    throw std::invalid_argument("TargetSelector::select: robot position, velocity or yaw is not finite");
  SelectionResult res;

  // Valid viewpoints; count frontier clusters.
  std::unordered_set<std::uint32_t> present;
  std::vector<Node> all;
  for (std::size_t c = 0; c < vcs.clusters.size(); ++c) {
    const auto& vc = vcs.clusters[c];
    for (auto f : vc.frontier_ids) present.insert(f);
    for (const auto& vp : vc.viewpoints) {
      if (!core::allFinite(vp.position_w) || !std::isfinite(vp.yaw_rad)) continue;  // dropped: bad input
      present.insert(vp.cluster_id);
      all.push_back({vp.position_w, vp.yaw_rad, vc.id, vp.cluster_id, c});
    }
  }
  res.remaining_frontier_clusters = static_cast<std::uint32_t>(present.size());
  for (auto it = visited_.begin(); it != visited_.end();) it = present.count(*it) ? std::next(it) : visited_.erase(it);
  res.stats.viewpoints = static_cast<int>(all.size());
  if (all.empty()) {
    goal_.reset();
    res.finished = true;
    res.detail = present.empty() ? "no frontier cluster left" : "no viewpoint left for the remaining frontier clusters";
    return res;
  }

  // Current goal: still present? reached?
  if (goal_) {
    auto it = std::find_if(all.begin(), all.end(), [&](const Node& n) { return n.frontier_id == goal_->frontier_id; });
    if (it == all.end()) {
      res.stats.previous_gone = true;
      goal_.reset();
    } else {
      goal_->position_w = it->p;
      goal_->yaw_rad = it->yaw;
      goal_->vc_id = it->vc_id;
      if ((robot_w - it->p).norm() < cfg_.goal_reached_dist_m &&
          std::abs(core::wrapAngle(robot_yaw_rad - it->yaw)) < cfg_.goal_reached_yaw_rad) {
        res.stats.previous_reached = true;
        visited_.insert(goal_->frontier_id);
        goal_.reset();
      }
    }
  }

  std::vector<Node> cand;
  for (const auto& n : all)
    if (!visited_.count(n.frontier_id)) cand.push_back(n);
  if (cand.empty()) {  // every viewpoint visited but the clusters persist: try them again
    visited_.clear();
    cand = all;
  }

  if (cfg_.mode == SelectionMode::kGreedyNearest) {
    std::vector<Vec3> pts;
    for (const auto& n : cand) pts.push_back(n.p);
    const std::vector<double> l = paths.lengthsFrom(robot_w, pts);
    auto cost = [&](std::size_t k) {
      const double len = std::isfinite(l[k]) ? l[k] : cfg_.no_path_factor * (cand[k].p - robot_w).norm();
      return transition(len, robot_yaw_rad, cand[k].yaw) + robotPenalty(robot_w, velocity_w, cand[k].p);
    };
    std::size_t best = 0;
    for (std::size_t k = 1; k < cand.size(); ++k)
      if (cost(k) < cost(best)) best = k;
    res.stats.new_cost_s = cost(best);
    std::size_t chosen = best;
    if (goal_) {
      for (std::size_t k = 0; k < cand.size(); ++k)
        if (cand[k].frontier_id == goal_->frontier_id) {
          res.stats.keep_cost_s = cost(k);
          if (!(res.stats.new_cost_s < cfg_.hysteresis_ratio * res.stats.keep_cost_s)) {
            chosen = k;
            res.stats.kept_previous = true;
          }
        }
    }
    const Node& g = cand[chosen];
    goal_ = Goal{g.p, g.yaw, g.vc_id, g.frontier_id};
    res.has_goal = true;
    res.goal = *goal_;
    res.tour = {g.vc_id};
    res.stats.clusters_used = 1;
    res.detail = res.stats.kept_previous ? "greedy: kept goal" : "greedy: nearest viewpoint";
    return res;
  }

  // VC level: representative = candidate viewpoint nearest to the VC centre.
  std::unordered_map<std::size_t, std::size_t> rep_of;  // vc index -> index into cand
  std::vector<std::size_t> vc_order;                    // vc indices with candidates
  for (std::size_t k = 0; k < cand.size(); ++k) {
    const std::size_t c = cand[k].vc_index;
    auto it = rep_of.find(c);
    const Vec3& ctr = vcs.clusters[c].center_w;
    if (it == rep_of.end()) { rep_of[c] = k; vc_order.push_back(c); }
    else if ((cand[k].p - ctr).squaredNorm() < (cand[it->second].p - ctr).squaredNorm()) it->second = k;
  }
  const auto nv = static_cast<Eigen::Index>(vc_order.size());
  res.stats.clusters_used = static_cast<int>(nv);
  std::vector<Vec3> pts{robot_w};
  std::vector<double> yaws{robot_yaw_rad};
  for (auto c : vc_order) { pts.push_back(cand[rep_of[c]].p); yaws.push_back(cand[rep_of[c]].yaw); }
  const Eigen::MatrixXd L = paths.pathLengths(pts);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(nv + 1, nv + 1);
  for (Eigen::Index i = 0; i <= nv; ++i)
    for (Eigen::Index j = 1; j <= nv; ++j) {
      if (i == j) continue;
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      C(i, j) = transition(length(L, i, j, pts[ui], pts[uj]), yaws[ui], yaws[uj]);
      if (i == 0) C(i, j) += robotPenalty(robot_w, velocity_w, pts[uj]);
    }
  if (cfg_.local_first_radius_m > 0.0) {
    // A tour that comes back from a far VC to a near one pays a penalty larger than any tour
    // over them, so the cheapest tours visit every near VC first.
    constexpr double kComeBackPenaltyS = 1e6;
    std::vector<bool> near(static_cast<std::size_t>(nv + 1), false);
    for (Eigen::Index j = 1; j <= nv; ++j)
      near[static_cast<std::size_t>(j)] = length(L, 0, j, pts[0], pts[static_cast<std::size_t>(j)]) <= cfg_.local_first_radius_m;
    for (Eigen::Index i = 1; i <= nv; ++i)
      for (Eigen::Index j = 1; j <= nv; ++j)
        if (i != j && !near[static_cast<std::size_t>(i)] && near[static_cast<std::size_t>(j)]) C(i, j) += kComeBackPenaltyS;
  }
  std::unordered_map<std::uint32_t, int> index_of_id;  // VC id -> index into pts (1..nv), for the previous tour
  if (cfg_.warm_start_tour || cfg_.follow_previous_tour)
    for (Eigen::Index j = 1; j <= nv; ++j)
      index_of_id.emplace(vcs.clusters[vc_order[static_cast<std::size_t>(j - 1)]].id, static_cast<int>(j));
  std::vector<int> warm;  // the previous tour's VCs still present, in its order
  if (cfg_.warm_start_tour)
    for (const std::uint32_t id : previous_tour_)
      if (const auto it = index_of_id.find(id); it != index_of_id.end()) warm.push_back(it->second);
  const AtspResult tour = solveOpenAtsp(C, cfg_.atsp, warm);
  res.stats.atsp_nodes = static_cast<int>(nv + 1);
  res.stats.atsp_exact = tour.exact;
  res.stats.new_cost_s = tour.cost;
  int first = tour.order.size() > 1 ? tour.order[1] : 1;  // index into pts (1..nv)

  // Hysteresis: the tour that starts with the current goal's VC or, without a goal (reached,
  // gone, abandoned), with the first VC of the previous tour still present: new frontiers
  // reshuffle a heuristic tour over hundreds of VCs, and following the new tour's first VC
  // each time makes the robot zig-zag between far-apart VCs.
  int keep_vc = -1;
  if (goal_) {
    auto g = std::find_if(cand.begin(), cand.end(), [&](const Node& n) { return n.frontier_id == goal_->frontier_id; });
    if (g != cand.end())
      for (Eigen::Index j = 1; j <= nv; ++j)
        if (vc_order[static_cast<std::size_t>(j - 1)] == g->vc_index) keep_vc = static_cast<int>(j);
  } else if (cfg_.follow_previous_tour) {
    for (const std::uint32_t id : previous_tour_) {
      const auto it = index_of_id.find(id);
      if (it == index_of_id.end()) continue;
      keep_vc = it->second;
      res.stats.followed_tour = true;
      break;
    }
  }
  std::vector<int> final_order = tour.order;
  bool keep = false;
  if (keep_vc > 0) {
    if (keep_vc == first) {
      keep = true;
      res.stats.keep_cost_s = tour.cost;
    } else {
      // Sub-problem: start at keep_vc, visit the others.
      std::vector<int> idx{keep_vc};
      for (int j = 1; j <= nv; ++j)
        if (j != keep_vc) idx.push_back(j);
      const auto m = static_cast<Eigen::Index>(idx.size());
      Eigen::MatrixXd K(m, m);
      for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b < m; ++b) K(a, b) = (b == 0) ? 0.0 : C(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
      AtspResult kt;
      if (m <= cfg_.atsp.exact_max_nodes) {
        kt = solveOpenAtsp(K, cfg_.atsp);
      } else {
        // Large instance: the new tour with the kept VC moved to the front (an upper bound of
        // the best such tour, and cheap).
        std::vector<int> pos_in_idx(static_cast<std::size_t>(nv + 1), 0);
        for (std::size_t a = 0; a < idx.size(); ++a) pos_in_idx[static_cast<std::size_t>(idx[a])] = static_cast<int>(a);
        kt.order = {0};
        for (std::size_t k = 1; k < tour.order.size(); ++k)
          if (tour.order[k] != keep_vc) kt.order.push_back(pos_in_idx[static_cast<std::size_t>(tour.order[k])]);
        kt.cost = openPathCost(K, kt.order);
      }
      res.stats.keep_cost_s = C(0, keep_vc) + kt.cost;
      if (!(tour.cost < cfg_.hysteresis_ratio * res.stats.keep_cost_s)) {
        keep = true;
        final_order = {0};
        for (int k : kt.order) final_order.push_back(idx[static_cast<std::size_t>(k)]);
      }
    }
  }
  if (!keep) res.stats.followed_tour = false;
  for (std::size_t k = 1; k < final_order.size(); ++k)
    res.tour.push_back(vcs.clusters[vc_order[static_cast<std::size_t>(final_order[k] - 1)]].id);
  previous_tour_ = res.tour;

  // Order of the viewpoints of the first VC: a small open ATSP from the robot (or, when the
  // goal is kept, from the goal: what comes after it), ending at the next VC's representative
  // when there is one. Returns indices into cand, -1 for the next VC's representative.
  const bool has_next = final_order.size() > 2;
  const Vec3 next_p = has_next ? pts[static_cast<std::size_t>(final_order[2])] : Vec3::Zero();
  const double next_yaw = has_next ? yaws[static_cast<std::size_t>(final_order[2])] : 0.0;
  const std::size_t first_vc = vc_order[static_cast<std::size_t>(final_order[1] - 1)];
  auto innerOrder = [&](const Goal* from_goal) {
    std::vector<std::size_t> members;
    for (std::size_t k = 0; k < cand.size(); ++k)
      if (cand[k].vc_index == first_vc && !(from_goal != nullptr && cand[k].frontier_id == from_goal->frontier_id))
        members.push_back(k);
    std::vector<int> order;
    if (members.empty()) {
      if (has_next) order.push_back(-1);
      return order;
    }
    const Vec3 p0 = from_goal != nullptr ? from_goal->position_w : robot_w;
    const double yaw0 = from_goal != nullptr ? from_goal->yaw_rad : robot_yaw_rad;
    std::vector<Vec3> mp;
    for (auto k : members) mp.push_back(cand[k].p);
    // From the robot along the graph; from the goal straight (a VC's viewpoints are mutually visible).
    const std::vector<double> l0 = from_goal != nullptr ? std::vector<double>{} : paths.lengthsFrom(robot_w, mp);
    const auto mm = static_cast<Eigen::Index>(members.size());
    const Eigen::Index nn = mm + 1 + (has_next ? 1 : 0);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nn, nn);
    const double big = 1e6;
    for (Eigen::Index a = 0; a < nn; ++a)
      for (Eigen::Index b = 1; b < nn; ++b) {
        if (a == b) continue;
        const bool b_next = has_next && b == nn - 1, a_next = has_next && a == nn - 1;
        if (a_next) { M(a, b) = big; continue; }  // the next VC comes last
        const Vec3 pa = a == 0 ? p0 : cand[members[static_cast<std::size_t>(a - 1)]].p;
        const double ya = a == 0 ? yaw0 : cand[members[static_cast<std::size_t>(a - 1)]].yaw;
        const Vec3 pb = b_next ? next_p : cand[members[static_cast<std::size_t>(b - 1)]].p;
        const double yb = b_next ? next_yaw : cand[members[static_cast<std::size_t>(b - 1)]].yaw;
        double len = (pb - pa).norm();
        if (a == 0 && !b_next && from_goal == nullptr) {
          const double l = l0[static_cast<std::size_t>(b - 1)];
          len = std::isfinite(l) ? l : cfg_.no_path_factor * len;
        }
        M(a, b) = transition(len, ya, yb) + (a == 0 && from_goal == nullptr ? robotPenalty(robot_w, velocity_w, pb) : 0.0);
      }
    const AtspResult inner = solveOpenAtsp(M, cfg_.atsp);
    for (std::size_t k = 1; k < inner.order.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(inner.order[k]);
      order.push_back(has_next && i == nn - 1 ? -1 : static_cast<int>(members[static_cast<std::size_t>(i - 1)]));
    }
    return order;
  };
  auto setNext = [&](int k) {
    res.has_next = true;
    res.next_w = k < 0 ? next_p : cand[static_cast<std::size_t>(k)].p;
  };

  if (keep && goal_) {
    if (cfg_.next_for_kept_goal) {
      const std::vector<int> after = innerOrder(&*goal_);
      if (!after.empty()) setNext(after.front());
    }
    res.stats.kept_previous = true;
    res.has_goal = true;
    res.goal = *goal_;
    res.detail = "tour: kept current goal";
    return res;
  }

  const std::vector<int> order = innerOrder(nullptr);
  const Node& g = cand[static_cast<std::size_t>(order.at(0))];
  goal_ = Goal{g.p, g.yaw, g.vc_id, g.frontier_id};
  if (order.size() > 1) setNext(order[1]);
  res.has_goal = true;
  res.goal = *goal_;
  res.detail = res.stats.followed_tour ? "tour: next VC of the previous tour" : "tour: new goal";
  return res;
}

}  // namespace slider::planner
