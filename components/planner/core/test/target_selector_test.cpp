#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <unordered_map>

#include "slider/planner/target_selector.h"

using namespace slider;
using namespace slider::planner;

namespace {

// Straight-line lengths (an empty graph: direct links only).
class EuclidPaths final : public GraphPathProvider {
 public:
  GraphPath shortestPath(const Vec3& a, const Vec3& b) const override {
    return GraphPath{true, (b - a).norm(), {a, b}};
  }
};

core::ViewpointCluster vc(std::uint32_t id, std::vector<std::pair<Vec3, double>> vps, std::uint32_t first_fc) {
  core::ViewpointCluster c;
  c.id = id;
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < vps.size(); ++k) {
    core::Viewpoint v;
    v.position_w = vps[k].first;
    v.yaw_rad = vps[k].second;
    v.cluster_id = first_fc + static_cast<std::uint32_t>(k);
    v.gain = 10;
    c.viewpoints.push_back(v);
    c.frontier_ids.push_back(v.cluster_id);
    sum += v.position_w;
  }
  c.center_w = sum / static_cast<double>(std::max<std::size_t>(1, vps.size()));
  return c;
}

}  // namespace

TEST(TargetSelector, FinishedWhenNothingLeft) {
  TargetSelector sel;
  core::ViewpointClusterSet set;
  const auto r = sel.select(Vec3::Zero(), Vec3::Zero(), 0.0, set, EuclidPaths{});
  EXPECT_TRUE(r.finished);
  EXPECT_FALSE(r.has_goal);
  EXPECT_EQ(r.remaining_frontier_clusters, 0u);
}

TEST(TargetSelector, TourDiffersFromGreedyOnALine) {
  // Robot at 0; one VC behind at x=-4, four ahead at 3.5, 7, 10.5, 14. Greedy takes the
  // nearest (3.5) and must come back; the tour goes to -4 first.
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(-4, 0, 1), M_PI}}, 100));
  for (int k = 0; k < 4; ++k) set.clusters.push_back(vc(2 + k, {{Vec3(3.5 * (k + 1), 0, 1), 0.0}}, 200 + k * 10));
  TargetSelectorConfig cfg;
  cfg.w_yaw = 0.0;
  TargetSelector tour(cfg);
  const auto rt = tour.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(rt.has_goal);
  EXPECT_EQ(rt.goal.vc_id, 1u);
  EXPECT_EQ(rt.tour, (std::vector<std::uint32_t>{1, 2, 3, 4, 5}));
  cfg.mode = SelectionMode::kGreedyNearest;
  TargetSelector greedy(cfg);
  const auto rg = greedy.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(rg.has_goal);
  EXPECT_EQ(rg.goal.vc_id, 2u);
}

TEST(TargetSelector, LocalFirstFinishesTheSurroundingsBeforeLeaving) {
  // Robot at 0; a VC 6 m behind, two far behind (x = -100, -110), four ahead (10..40). The
  // cheapest open tour goes ahead and takes the one 6 m behind on the way to the far ones
  // (the left-behind cluster: new frontiers ahead keep it last). With local_first_radius_m =
  // 8 it is visited first, then the ones ahead, then the far ones.
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(-6, 0, 1), 0.0}}, 100));
  set.clusters.push_back(vc(2, {{Vec3(-100, 0, 1), 0.0}}, 110));
  set.clusters.push_back(vc(3, {{Vec3(-110, 0, 1), 0.0}}, 120));
  for (int k = 0; k < 4; ++k) set.clusters.push_back(vc(4 + k, {{Vec3(10.0 * (k + 1), 0, 1), 0.0}}, 200 + k * 10));
  TargetSelectorConfig cfg;
  TargetSelector plain(cfg);
  const auto rp = plain.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(rp.has_goal);
  ASSERT_EQ(rp.tour.size(), 7u);
  EXPECT_EQ(std::vector<std::uint32_t>(rp.tour.begin() + 4, rp.tour.end()), (std::vector<std::uint32_t>{1, 2, 3}))
      << "the near VC after the four ahead";
  cfg.local_first_radius_m = 8.0;
  TargetSelector local(cfg);
  // First without the near VC: the goal is ahead. When the near VC appears, the goal ahead is
  // given up for it (the tour keeping it would come back: the penalty outweighs the hysteresis).
  core::ViewpointClusterSet ahead = set;
  ahead.clusters.erase(ahead.clusters.begin());
  const auto first = local.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, ahead, EuclidPaths{});
  ASSERT_TRUE(first.has_goal);
  EXPECT_NE(first.goal.vc_id, 1u);
  const auto rl = local.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(rl.has_goal);
  EXPECT_EQ(rl.goal.vc_id, 1u);
  ASSERT_EQ(rl.tour.size(), 7u);
  EXPECT_EQ(rl.tour.front(), 1u);
  EXPECT_EQ(std::vector<std::uint32_t>(rl.tour.end() - 2, rl.tour.end()), (std::vector<std::uint32_t>{2, 3}));
  cfg.local_first_radius_m = -1.0;
  EXPECT_THROW(TargetSelector{cfg}, std::invalid_argument);
}

TEST(TargetSelector, GraphCostBeatsEuclideanProximity) {
  // VC A is 3 m away in a straight line but 30 m by the graph (a wall); B is 6 m away.
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(3, 0, 1), 0.0}}, 10));
  set.clusters.push_back(vc(2, {{Vec3(0, 6, 1), 0.0}}, 20));
  FunctionPathProvider paths([](const Vec3& a, const Vec3& b) {
    const bool crosses = (a.x() < 1.5) != (b.x() < 1.5);
    const double len = (b - a).norm() * (crosses ? 10.0 : 1.0);
    return GraphPath{true, len, {a, b}};
  });
  TargetSelectorConfig cfg;
  cfg.w_yaw = 0.0;
  TargetSelector sel(cfg);
  const auto r = sel.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, paths);
  ASSERT_TRUE(r.has_goal);
  EXPECT_EQ(r.goal.vc_id, 2u);
}

TEST(TargetSelector, OrdersViewpointsInsideTheFirstCluster) {
  // One VC with three viewpoints on a line ahead, next VC further on: the goal is the
  // nearest viewpoint, not the one closest to the VC centre.
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(6, 0, 1), 0.0}, {Vec3(2, 0, 1), 0.0}, {Vec3(4, 0, 1), 0.0}}, 10));
  set.clusters.push_back(vc(2, {{Vec3(20, 0, 1), 0.0}}, 20));
  TargetSelector sel;
  const auto r = sel.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(r.has_goal);
  EXPECT_EQ(r.goal.vc_id, 1u);
  EXPECT_EQ(r.goal.frontier_id, 11u);
  EXPECT_TRUE(r.goal.position_w.isApprox(Vec3(2, 0, 1)));
}

// Where the tour goes after the goal (fly-through's next point): the next viewpoint of the
// goal's VC, also on the replans that keep the goal; the next VC when the goal is its last.
TEST(TargetSelector, TheNextPointIsWhatFollowsTheGoalInItsCluster) {
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(2, 0, 1), 0.0}, {Vec3(4, 3, 1), 0.0}}, 10));
  set.clusters.push_back(vc(2, {{Vec3(20, -3, 1), 0.0}}, 20));
  TargetSelector sel;
  auto r = sel.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(r.has_goal && r.has_next);
  EXPECT_EQ(r.goal.frontier_id, 10u);
  EXPECT_TRUE(r.next_w.isApprox(Vec3(4, 3, 1))) << r.next_w.transpose();
  r = sel.select(Vec3(0.5, 0, 1), Vec3(1, 0, 0), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(r.stats.kept_previous && r.has_next);
  EXPECT_TRUE(r.next_w.isApprox(Vec3(4, 3, 1))) << "kept: still the goal's VC's next viewpoint, not VC 2: " << r.next_w.transpose();
  // The second viewpoint's cluster is gone: after the goal comes VC 2.
  set.clusters[0] = vc(1, {{Vec3(2, 0, 1), 0.0}}, 10);
  r = sel.select(Vec3(1.0, 0, 1), Vec3(1, 0, 0), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(r.stats.kept_previous && r.has_next);
  EXPECT_TRUE(r.next_w.isApprox(Vec3(20, -3, 1))) << r.next_w.transpose();
  // Not asked for on kept goals (fly-through off): no next point then.
  TargetSelectorConfig quiet;
  quiet.next_for_kept_goal = false;
  TargetSelector q(quiet);
  ASSERT_TRUE(q.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{}).has_next);
  const auto kept = q.select(Vec3(0.5, 0, 1), Vec3(1, 0, 0), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(kept.stats.kept_previous);
  EXPECT_FALSE(kept.has_next);
  // Nothing after the goal: no next point.
  set.clusters.pop_back();
  r = sel.select(Vec3(1.2, 0, 1), Vec3(1, 0, 0), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(r.has_goal);
  EXPECT_FALSE(r.has_next);
}

TEST(TargetSelector, NoFlipFlopBetweenEqualClusters) {
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(-5, 0, 1), 0.0}}, 10));
  set.clusters.push_back(vc(2, {{Vec3(5, 0, 1), 0.0}}, 20));
  auto run = [&](double ratio) {
    TargetSelectorConfig cfg;
    cfg.w_yaw = 0.0;
    cfg.hysteresis_ratio = ratio;
    TargetSelector sel(cfg);
    int changes = 0;
    std::uint32_t last = 0;
    for (int k = 0; k < 40; ++k) {
      // Odometry noise alternately favouring either side by a few centimetres.
      const Vec3 robot(k % 2 ? 0.05 : -0.05, 0, 1);
      const auto r = sel.select(robot, Vec3::Zero(), 0.0, set, EuclidPaths{});
      EXPECT_TRUE(r.has_goal);
      if (k > 0 && r.goal.frontier_id != last) ++changes;
      last = r.goal.frontier_id;
    }
    return changes;
  };
  EXPECT_EQ(run(0.8), 0);
  // Without hysteresis the same situation does flip (shows the test can fail).
  EXPECT_GT(run(1.0), 10);
}

TEST(TargetSelector, KeepsGoalUntilReachedOrGone) {
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(4, 0, 1), 0.0}}, 10));
  set.clusters.push_back(vc(2, {{Vec3(-6, 0, 1), 0.0}}, 20));
  TargetSelectorConfig cfg;
  cfg.w_yaw = 0.0;
  TargetSelector sel(cfg);
  auto r = sel.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_EQ(r.goal.frontier_id, 10u);
  // Moving a little toward the other one does not switch (hysteresis).
  r = sel.select(Vec3(-1.0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  EXPECT_EQ(r.goal.frontier_id, 10u);
  EXPECT_TRUE(r.stats.kept_previous);
  // Reached: the next goal is the other cluster even though FC 10 still exists.
  r = sel.select(Vec3(3.9, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  EXPECT_TRUE(r.stats.previous_reached);
  EXPECT_EQ(r.goal.frontier_id, 20u);
  // Its cluster disappears: a new goal.
  set.clusters.pop_back();
  set.clusters.push_back(vc(3, {{Vec3(8, 8, 1), 0.0}}, 30));
  r = sel.select(Vec3(3.9, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
  EXPECT_TRUE(r.stats.previous_gone);
  EXPECT_EQ(r.goal.frontier_id, 30u);
}

TEST(TargetSelector, FollowsThePreviousTourWhenTheGoalIsGone) {
  // Robot at 0; VCs A (4, 0), B (7, -6), C (12, 2): the tour is A, B, C and the goal A.
  // A's cluster disappears (seen on the way) when the robot is at A, and a new one, D
  // (-4, -10), appears: the best new tour is C, B, D (29.4 m), the best one that keeps the
  // previous tour's next VC is B, C, D (36.1 m, within 1 / hysteresis_ratio): B is kept.
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(4, 0, 1), 0.0}}, 10));
  set.clusters.push_back(vc(2, {{Vec3(7, -6, 1), 0.0}}, 20));
  set.clusters.push_back(vc(3, {{Vec3(12, 2, 1), 0.0}}, 30));
  auto run = [&](bool follow) {
    TargetSelectorConfig cfg;
    cfg.follow_previous_tour = follow;
    TargetSelector sel(cfg);
    auto r = sel.select(Vec3(0, 0, 1), Vec3::Zero(), 0.0, set, EuclidPaths{});
    EXPECT_EQ(r.goal.frontier_id, 10u);
    EXPECT_EQ(r.tour, (std::vector<std::uint32_t>{1, 2, 3}));
    core::ViewpointClusterSet next;
    next.clusters.push_back(set.clusters[1]);
    next.clusters.push_back(set.clusters[2]);
    next.clusters.push_back(vc(4, {{Vec3(-4, -10, 1), 0.0}}, 40));
    r = sel.select(Vec3(4, 0, 1), Vec3::Zero(), 0.0, next, EuclidPaths{});
    EXPECT_TRUE(r.stats.previous_gone);
    return r;
  };
  const auto followed = run(true);
  EXPECT_EQ(followed.goal.frontier_id, 20u);
  EXPECT_TRUE(followed.stats.followed_tour);
  EXPECT_EQ(followed.detail, "tour: next VC of the previous tour");
  // Without it the new tour's first VC wins (shows the test can fail).
  const auto fresh = run(false);
  EXPECT_EQ(fresh.goal.frontier_id, 30u);
  EXPECT_FALSE(fresh.stats.followed_tour);
}

// 80 VCs scattered over 60 x 60 m (beyond Held-Karp), the robot flying along its tours and
// every 5th replan one VC seen and one new: with warm_start_tour each replan's tour holds every
// VC once (but the reached ones), and its tours cost no more in sum than fresh ones (seeded: the figures are fixed; a
// selector that ignored the option would give equal sums and fail).
TEST(TargetSelector, WarmStartedToursStayValidAndNoDearer) {
  auto run = [](bool warm) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-30.0, 30.0);
    core::ViewpointClusterSet set;
    std::uint32_t next_id = 1;
    for (int k = 0; k < 80; ++k, ++next_id) set.clusters.push_back(vc(next_id, {{Vec3(u(rng), u(rng), 1), 0.0}}, 100 * next_id));
    TargetSelectorConfig cfg;
    cfg.warm_start_tour = warm;
    TargetSelector sel(cfg);
    Vec3 robot(0, 0, 1);
    double sum = 0.0;
    int reached = 0;
    for (int step = 0; step < 40; ++step) {
      const auto r = sel.select(robot, Vec3::Zero(), 0.0, set, EuclidPaths{});
      EXPECT_TRUE(r.has_goal);
      // Every VC once, but for those whose goal was reached (skipped while their cluster persists).
      reached += r.stats.previous_reached;
      std::vector<std::uint32_t> ids = r.tour;
      std::sort(ids.begin(), ids.end());
      EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "step " << step;
      for (const auto id : ids)
        EXPECT_TRUE(std::any_of(set.clusters.begin(), set.clusters.end(), [&](const auto& c) { return c.id == id; }));
      EXPECT_GE(ids.size() + static_cast<std::size_t>(reached), set.clusters.size()) << "step " << step;
      sum += r.stats.new_cost_s;
      robot += 0.5 * (r.goal.position_w - robot);
      if (step % 5 == 4) {
        set.clusters.erase(set.clusters.begin() + static_cast<std::ptrdiff_t>(rng() % set.clusters.size()));
        set.clusters.push_back(vc(next_id, {{Vec3(u(rng), u(rng), 1), 0.0}}, 100 * next_id));
        ++next_id;
      }
    }
    return sum;
  };
  const double cold = run(false), warm = run(true);
  std::printf("tour cost sum over the replans: warm %.2f s, cold %.2f s\n", warm, cold);
  EXPECT_LE(warm, cold);
  EXPECT_NE(warm, cold);
}

TEST(TargetSelector, DirectionPenaltyPrefersStraightAhead) {
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(-5, 0, 1), 0.0}}, 10));
  set.clusters.push_back(vc(2, {{Vec3(5.2, 0, 1), 0.0}}, 20));
  TargetSelectorConfig cfg;
  cfg.w_yaw = 0.0;
  TargetSelector sel(cfg);
  const auto r = sel.select(Vec3(0, 0, 1), Vec3(3, 0, 0), 0.0, set, EuclidPaths{});
  EXPECT_EQ(r.goal.frontier_id, 20u);
}

TEST(TargetSelector, BadInputRejectedOrDropped) {
  TargetSelector sel;
  core::ViewpointClusterSet set;
  set.clusters.push_back(vc(1, {{Vec3(std::nan(""), 0, 1), 0.0}, {Vec3(3, 0, 1), 0.0}}, 10));
  EXPECT_THROW(sel.select(Vec3(std::nan(""), 0, 0), Vec3::Zero(), 0.0, set, EuclidPaths{}), std::invalid_argument);
  EXPECT_THROW(sel.select(Vec3::Zero(), Vec3::Zero(), std::nan(""), set, EuclidPaths{}), std::invalid_argument);
  const auto r = sel.select(Vec3::Zero(), Vec3::Zero(), 0.0, set, EuclidPaths{});
  ASSERT_TRUE(r.has_goal);
  EXPECT_EQ(r.goal.frontier_id, 11u);  // the NaN viewpoint was dropped
  EXPECT_EQ(r.stats.viewpoints, 1);
  TargetSelectorConfig bad;
  bad.hysteresis_ratio = 1.5;
  EXPECT_THROW(TargetSelector{bad}, std::invalid_argument);
}

TEST(TopoGraphPaths, DijkstraFollowsTheGraph) {
  core::TopoGraph g;
  g.nodes = {{1, Vec3(0, 0, 0), core::TopoNodeKind::kViewpoint}, {2, Vec3(0, 20, 0), core::TopoNodeKind::kViewpoint},
             {3, Vec3(20, 20, 0), core::TopoNodeKind::kViewpoint}, {4, Vec3(20, 0, 0), core::TopoNodeKind::kViewpoint}};
  g.edges = {{1, 2, 20.0}, {2, 3, 20.0}, {3, 4, 20.0}};
  TopoGraphPathsConfig cfg;
  cfg.attach_radius_m = 3.0;
  TopoGraphPaths paths(g, nullptr, cfg);
  const auto p = paths.shortestPath(Vec3(1, 0, 0), Vec3(19, 0, 0));
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length_m, 62.0, 1e-9);
  ASSERT_EQ(p.waypoints_w.size(), 6u);
  const auto L = paths.pathLengths({Vec3(1, 0, 0), Vec3(19, 0, 0)});
  EXPECT_NEAR(L(0, 1), 62.0, 1e-9);
  EXPECT_NEAR(paths.lengthsFrom(Vec3(1, 0, 0), {Vec3(19, 0, 0)})[0], 62.0, 1e-9);
  g.edges.push_back({9, 1, 1.0});
  EXPECT_THROW(TopoGraphPaths(g, nullptr, cfg), std::invalid_argument);
}

// pathLengths (one Dijkstra per row), lengthsFrom and shortestPath (one per pair) give the
// graph's shortest lengths, against Bellman-Ford on a random graph with two components
// (points whose attachments are in the other component have no path).
TEST(TopoGraphPaths, LengthsMatchBellmanFordOnARandomGraph) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 100.0), stretch(1.0, 1.3);
  core::TopoGraph g;
  for (std::uint32_t k = 0; k < 300; ++k) {
    // Two islands: x in [0, 45] and [55, 100], joined by nothing.
    Vec3 p(u(rng), u(rng), 0.0);
    if (p.x() > 45.0 && p.x() < 55.0) p.x() += 12.0;
    g.nodes.push_back({k + 1, p, core::TopoNodeKind::kViewpoint});
  }
  for (std::size_t a = 0; a < g.nodes.size(); ++a)
    for (std::size_t b = a + 1; b < g.nodes.size(); ++b) {
      const double d = (g.nodes[a].position_w - g.nodes[b].position_w).norm();
      const bool same_side = (g.nodes[a].position_w.x() < 50.0) == (g.nodes[b].position_w.x() < 50.0);
      if (d < 9.0 && same_side) g.edges.push_back({g.nodes[a].id, g.nodes[b].id, d * stretch(rng)});
    }
  TopoGraphPathsConfig cfg;
  cfg.attach_radius_m = 6.0;
  cfg.max_attachments = 3;
  TopoGraphPaths paths(g, nullptr, cfg);
  std::vector<Vec3> pts;
  for (int k = 0; k < 14; ++k) pts.emplace_back(u(rng), u(rng), 0.0);
  pts.emplace_back(200.0, 200.0, 0.0);  // far from every node: attached to the nearest one only

  const double inf = std::numeric_limits<double>::infinity();
  auto attach = [&](const Vec3& p) {  // the documented rule: nearest first within the radius, else the nearest
    std::vector<std::pair<double, std::size_t>> near;
    std::pair<double, std::size_t> nearest{inf, 0};
    for (std::size_t k = 0; k < g.nodes.size(); ++k) {
      const double d = (g.nodes[k].position_w - p).norm();
      if (d <= cfg.attach_radius_m) near.emplace_back(d, k);
      nearest = std::min(nearest, std::make_pair(d, k));
    }
    std::sort(near.begin(), near.end());
    if (near.size() > static_cast<std::size_t>(cfg.max_attachments)) near.resize(static_cast<std::size_t>(cfg.max_attachments));
    if (near.empty()) near.push_back(nearest);
    return near;
  };
  auto reference = [&](const Vec3& a, const Vec3& b) {
    std::vector<double> dist(g.nodes.size(), inf);
    for (const auto& [c, k] : attach(a)) dist[k] = std::min(dist[k], c);
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& e : g.edges) {
        const std::size_t i = e.from - 1, j = e.to - 1;
        if (dist[i] + e.cost_m < dist[j]) { dist[j] = dist[i] + e.cost_m; changed = true; }
        if (dist[j] + e.cost_m < dist[i]) { dist[i] = dist[j] + e.cost_m; changed = true; }
      }
    }
    double best = (b - a).norm() <= cfg.attach_radius_m ? (b - a).norm() : inf;
    for (const auto& [c, k] : attach(b)) best = std::min(best, dist[k] + c);
    return best;
  };

  const Eigen::MatrixXd L = paths.pathLengths(pts);
  const std::vector<double> from0 = paths.lengthsFrom(pts[0], pts);
  int finite = 0, none = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (i == j) continue;
      const double ref = reference(pts[i], pts[j]);
      const double l = L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      const GraphPath sp = paths.shortestPath(pts[i], pts[j]);
      if (std::isinf(ref)) {
        ++none;
        EXPECT_TRUE(std::isinf(l)) << i << " -> " << j;
        EXPECT_FALSE(sp.found) << i << " -> " << j;
        continue;
      }
      ++finite;
      EXPECT_NEAR(l, ref, 1e-9 * ref) << i << " -> " << j;
      ASSERT_TRUE(sp.found) << i << " -> " << j;
      EXPECT_EQ(sp.length_m, l) << i << " -> " << j << ": one Dijkstra per pair and one per row disagree";
      double walked = 0.0;
      for (std::size_t k = 1; k < sp.waypoints_w.size(); ++k) walked += (sp.waypoints_w[k] - sp.waypoints_w[k - 1]).norm();
      EXPECT_LE(walked, sp.length_m * 1.0000001) << "the waypoints are not the path (edges cost at least their length)";
      if (i == 0) {
        EXPECT_EQ(from0[j], l) << "lengthsFrom 0 -> " << j;
      }
    }
  EXPECT_GT(finite, 40);  // both kinds occur: the test looks at paths and at their absence
  EXPECT_GT(none, 40);
}

// pathLengths keeps its rows between calls and setGraph carries them to the next graph: through
// a graph that grows, loses edges and nodes, has edge costs raised and lowered, is rejected once
// is renumbered once (a restarted topology) and replaced once, the kept rows give exactly (bit for bit) the
// lengths of a fresh TopoGraphPaths on each graph, and each way of keeping a row occurs.
TEST(TopoGraphPaths, KeptRowsMatchAFreshDijkstraThroughGraphChanges) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 60.0), unit(0.0, 1.0), stretch(1.0, 1.4);
  core::TopoGraph g;
  std::uint32_t next_id = 1;
  auto addNode = [&] {
    const Vec3 p(u(rng), u(rng), 0.0);
    const std::uint32_t id = next_id++;
    for (const auto& n : g.nodes) {
      const double d = (n.position_w - p).norm();
      if (d < 10.0) g.edges.push_back({n.id, id, d * stretch(rng)});
    }
    g.nodes.push_back({id, p, core::TopoNodeKind::kViewpoint});
  };
  for (int k = 0; k < 40; ++k) addNode();
  TopoGraphPathsConfig cfg;
  cfg.attach_radius_m = 5.0;
  cfg.max_attachments = 3;
  TopoGraphPaths kept(g, nullptr, cfg);
  std::vector<Vec3> pts;
  for (int k = 0; k < 12; ++k) pts.emplace_back(u(rng), u(rng), 0.0);  // the representatives: they stay
  pts.emplace_back(0.0, 0.0, 0.0);                                        // the robot: it moves
  auto expectSame = [&](int step) {
    const TopoGraphPaths fresh(g, nullptr, cfg);
    const Eigen::MatrixXd a = kept.pathLengths(pts), b = fresh.pathLengths(pts);
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index j = 0; j < a.cols(); ++j)
        ASSERT_EQ(a(i, j), b(i, j)) << "step " << step << ": " << i << " -> " << j;
    EXPECT_EQ(kept.nodeCount(), fresh.nodeCount());
  };
  expectSame(0);
  for (int step = 1; step <= 80; ++step) {
    if (step == 50) {  // a rejected graph keeps the previous one
      core::TopoGraph bad = g;
      bad.edges.push_back({9999, g.nodes.front().id, 1.0});
      EXPECT_THROW(kept.setGraph(bad), std::invalid_argument);
      expectSame(step);
    }
    pts.back() += Vec3(0.7, 0.6, 0.0);
    for (int k = 0, n = 1 + static_cast<int>(unit(rng) * 4); k < n; ++k) addNode();
    const double r = unit(rng);
    if (r < 0.3 && !g.edges.empty()) {  // an edge goes
      g.edges.erase(g.edges.begin() + static_cast<std::ptrdiff_t>(unit(rng) * static_cast<double>(g.edges.size() - 1)));
    } else if (r < 0.45 && !g.edges.empty()) {  // an edge gets longer (repaired around a new obstacle)
      g.edges[static_cast<std::size_t>(unit(rng) * static_cast<double>(g.edges.size() - 1))].cost_m *= 1.5;
    } else if (r < 0.55 && !g.edges.empty()) {  // or shorter
      auto& e = g.edges[static_cast<std::size_t>(unit(rng) * static_cast<double>(g.edges.size() - 1))];
      e.cost_m *= 0.8;
    } else if (r < 0.65 && g.nodes.size() > 10) {  // a node goes (it fell into the inflated map)
      const std::uint32_t id = g.nodes[static_cast<std::size_t>(unit(rng) * static_cast<double>(g.nodes.size() - 1))].id;
      std::erase_if(g.nodes, [&](const core::TopoNode& n) { return n.id == id; });
      std::erase_if(g.edges, [&](const core::TopoEdge& e) { return e.from == id || e.to == id; });
    }
    if (step == 60) {  // a restarted topology numbers its nodes from 1 again
      std::unordered_map<std::uint32_t, std::uint32_t> renumber;
      next_id = 1;
      for (auto& n : g.nodes) n.id = renumber[n.id] = next_id++;
      for (auto& e : g.edges) e = {renumber.at(e.from), renumber.at(e.to), e.cost_m};
    }
    if (step == 70) {  // every node replaced: the slots start over next time
      g = core::TopoGraph{};
      for (int k = 0; k < 30; ++k) addNode();
    }
    kept.setGraph(g);
    expectSame(step);
  }
  const PathRowStats& st = kept.rowStats();
  EXPECT_GT(st.reused, 200u);    // the representatives' rows were kept ...
  EXPECT_GT(st.carried, 200u);   // ... through the graph's growth ...
  EXPECT_GT(st.repaired, 20u);   // ... and when an edge they used went or got longer
  EXPECT_GT(st.dropped, 0u);     // and the slots started over once
  EXPECT_GT(st.computed, 80u);   // the robot's row each time
  EXPECT_LT(st.computed, 81u * 13u / 2u);
}
