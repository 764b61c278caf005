#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dense_test_grid.h"  // components/viewpoint/core/test (shared test grid)
#include "slider/topology/topology_core.h"

namespace slider::topology {
namespace {

using core::Vec3;
using testing::DenseTestGrid;

DenseTestGrid openGrid() { return DenseTestGrid(Vec3(-20, -20, 0), Vec3(40, 40, 8), 0.1, 0.3); }

void expectPathFree(const GraphPath& p, const DenseTestGrid& g) {
  for (std::size_t i = 1; i < p.waypoints_w.size(); ++i) {
    EXPECT_TRUE(g.lineFree(p.waypoints_w[i - 1], p.waypoints_w[i], true))
        << "segment " << p.waypoints_w[i - 1].transpose() << " -> " << p.waypoints_w[i].transpose();
  }
}
double length(const GraphPath& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.waypoints_w.size(); ++i) l += (p.waypoints_w[i] - p.waypoints_w[i - 1]).norm();
  return l;
}

TEST(TopologyConfig, DefaultsValidateAndBadFieldsAreNamed) {
  EXPECT_NO_THROW(TopologyConfig{}.validate());
  TopologyConfig c;
  c.k_rate = 0.5;
  try {
    c.validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k_rate"), std::string::npos);
  }
  c = TopologyConfig{};
  c.refine_range_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TopologyCore{c}, std::invalid_argument);
}

TEST(TopologyCore, RefinementMovesAwayFromObstaclesAndStaysFree) {
  DenseTestGrid g = openGrid();
  g.addBox(Vec3(5.0, -10, 0), Vec3(5.2, 10, 8));  // wall at x = 5
  TopologyCore topo{TopologyConfig{}};
  const Vec3 p(4.2, 0.0, 4.0);
  const auto r = topo.refine(p, g);
  ASSERT_TRUE(r);
  EXPECT_LT(r->x(), p.x() - 0.2) << "not pushed away from the wall";
  EXPECT_FALSE(g.isInflated(*r));
  const auto free = topo.refine(Vec3(-10, -10, 4), g);  // open space: rays all full length
  ASSERT_TRUE(free);
  EXPECT_LT((*free - Vec3(-10, -10, 4)).norm(), 0.1);
  EXPECT_FALSE(topo.refine(Vec3(5.1, 0, 4), g)) << "a point in the obstacle is not refined";
}

TEST(TopologyCore, GraphStaysConnectedAlongAFlownPath) {
  DenseTestGrid g = openGrid();
  for (double x = 0; x < 30; x += 6) g.addBox(Vec3(x + 2, -3, 0), Vec3(x + 3, 3, 8));  // obstacles to weave around
  TopologyCore topo{TopologyConfig{}};
  // Weave: y = +-5 alternating around each obstacle, sampled every 0.25 m.
  std::vector<Vec3> path;
  for (double x = -2; x <= 32; x += 0.25) path.emplace_back(x, 5.0 * std::sin(x * M_PI / 6.0 - 0.8), 1.5);
  std::size_t odom = 0;
  for (const Vec3& p : path) {
    if (g.isInflated(p)) continue;
    odom += topo.update(TopologyInput{p, nullptr, std::nullopt}, g).odometry_nodes_added;
  }
  EXPECT_GE(odom, 10u);
  EXPECT_EQ(topo.connectedComponents(), 1u);
  const auto res = topo.shortestPath(path.front(), path.back(), g);
  ASSERT_TRUE(res);
  expectPathFree(*res, g);
  for (const auto& n : topo.graph(0).nodes) EXPECT_FALSE(g.isInflated(n.position_w));
}

TEST(TopologyCore, EdgeThroughANewWallIsPruned) {
  DenseTestGrid g = openGrid();
  TopologyCore topo{TopologyConfig{}};
  const auto st = topo.addViewpoints({Vec3(0, 0, 2), Vec3(5, 0, 2)}, g);
  ASSERT_EQ(st.nodes_added, 2u);
  ASSERT_EQ(topo.edgeCount(), 1u);
  const auto ids = topo.graph(0).nodes;
  // A wall much wider than k_rate allows to go around appears between them.
  g.addBox(Vec3(2.4, -15, 0), Vec3(2.6, 15, 8));
  core::Aabb changed;
  changed.extend(Vec3(2.4, -15, 0));
  changed.extend(Vec3(2.6, 15, 8));
  const auto st2 = topo.update(TopologyInput{Vec3(0, 0, 2), nullptr, changed}, g);
  EXPECT_EQ(st2.edges_pruned, 1u);
  EXPECT_TRUE(topo.neighbors(ids[0].id).empty() || topo.neighbors(ids[0].id) != std::vector<std::uint32_t>{ids[1].id});
  EXPECT_FALSE(topo.shortestPath(ids[0].id, ids[1].id));
  EXPECT_FALSE(topo.shortestPath(Vec3(0, 0, 2), Vec3(5, 0, 2), g));
}

TEST(TopologyCore, BlockedEdgeIsRepairedWhenADetourIsShortEnough) {
  DenseTestGrid g = openGrid();
  TopologyCore topo{TopologyConfig{}};
  topo.addViewpoints({Vec3(0, 0, 2), Vec3(5, 0, 2)}, g);
  ASSERT_EQ(topo.edgeCount(), 1u);
  g.addCylinder(2.5, 0.0, 0.3, 0, 8);  // a thin pole on the edge
  const auto st = topo.update(TopologyInput{Vec3(0, 0, 2), nullptr, std::nullopt}, g);
  EXPECT_EQ(st.edges_repaired, 1u);
  EXPECT_EQ(st.edges_pruned, 0u);
  const auto e = topo.graph(0).edges;
  ASSERT_FALSE(e.empty());
  const auto path = topo.shortestPath(Vec3(0, 0, 2), Vec3(5, 0, 2), g);
  ASSERT_TRUE(path);
  expectPathFree(*path, g);
  EXPECT_GT(path->cost_m, 5.0);
  EXPECT_LE(path->cost_m, 1.5 * 5.0 + 1e-6);
}

// U-shaped obstacle open towards -x; start inside, goal right behind the bottom of the U.
TEST(TopologyCore, UShapedObstacleIsRoutedAround) {
  DenseTestGrid g = openGrid();
  g.addBox(Vec3(6.0, -4.0, 0), Vec3(6.3, 4.0, 8));   // bottom of the U
  g.addBox(Vec3(0.0, -4.3, 0), Vec3(6.3, -4.0, 8));  // arms
  g.addBox(Vec3(0.0, 4.0, 0), Vec3(6.3, 4.3, 8));
  TopologyCore topo{TopologyConfig{}};
  std::vector<Vec3> vps;
  vps.emplace_back(3.0, 0.0, 2.0);  // inside
  // a ring of viewpoints around the U, ~2 m away from it
  for (double x = -2.0; x <= 9.0; x += 2.5) {
    vps.emplace_back(x, 6.5, 2.0);
    vps.emplace_back(x, -6.5, 2.0);
  }
  for (double y = -4.0; y <= 4.0; y += 2.5) vps.emplace_back(9.0, y, 2.0);
  vps.emplace_back(-2.0, 0.0, 2.0);
  topo.addViewpoints(vps, g);
  EXPECT_EQ(topo.connectedComponents(), 1u);
  const Vec3 from(3.0, 0.0, 2.0), to(9.0, 0.0, 2.0);
  ASSERT_FALSE(g.lineFree(from, to, true));
  const auto path = topo.shortestPath(from, to, g);
  ASSERT_TRUE(path);
  expectPathFree(*path, g);
  EXPECT_NEAR(path->cost_m, length(*path), 1e-6);
  EXPECT_GT(path->cost_m, 15.0) << "must leave the U through its opening and go around an arm";
  bool went_out = false;
  for (const Vec3& w : path->waypoints_w) went_out = went_out || w.x() < 0.5 || std::abs(w.y()) > 4.3;
  EXPECT_TRUE(went_out);
}

TEST(TopologyCore, LongEdgesAreSplitAndNodesMerged) {
  DenseTestGrid g = openGrid();
  TopologyConfig cfg;
  cfg.max_edge_length_m = 4.0;
  TopologyCore topo{cfg};
  const auto st = topo.addViewpoints({Vec3(0, 0, 2), Vec3(9, 0, 2), Vec3(9.3, 0.2, 2.1)}, g);
  EXPECT_EQ(st.merged, 1u);
  EXPECT_EQ(st.split_nodes_added, 2u);  // 9 m in pieces of at most 4 m
  const auto gr = topo.graph(0);
  EXPECT_EQ(gr.nodes.size(), 4u);
  EXPECT_EQ(gr.edges.size(), 3u);
  for (const auto& e : gr.edges) EXPECT_LE(e.cost_m, 4.0 + 1e-9);
  const auto p = topo.shortestPath(gr.nodes[0].id, gr.nodes[1].id);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->cost_m, 9.0, 0.1);
  EXPECT_EQ(p->node_ids.size(), 4u);
  const auto costs = topo.costsFrom(Vec3(0, 0, 2), g);
  ASSERT_TRUE(costs.count(gr.nodes[1].id));
  EXPECT_NEAR(costs.at(gr.nodes[1].id), 9.0, 0.1);  // refined ends move slightly
}

TEST(TopologyCore, OutsideTheWindowEverythingKeepsItsState) {
  DenseTestGrid g(Vec3(-10, -10, 0), Vec3(10, 10, 8), 0.1, 0.3);
  TopologyCore topo{TopologyConfig{}};
  topo.addViewpoints({Vec3(0, 0, 2), Vec3(5, 0, 2)}, g);
  ASSERT_EQ(topo.edgeCount(), 1u);
  // The window slides away: the old area is unknown now, the edge is kept untouched.
  g.reset(Vec3(30, 30, 0), Vec3(50, 50, 8));
  const auto st = topo.update(TopologyInput{Vec3(40, 40, 2), nullptr, std::nullopt}, g);
  EXPECT_EQ(st.edges_checked, 0u);
  EXPECT_EQ(st.nodes_removed, 0u);
  EXPECT_EQ(topo.edgeCount(), 1u);
}

TEST(TopologyCore, CorruptAndCollidingInputIsDroppedAndCounted) {
  DenseTestGrid g = openGrid();
  g.addBox(Vec3(5, -1, 0), Vec3(6, 1, 8));
  TopologyCore topo{TopologyConfig{}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  core::ViewpointClusterSet set;
  core::ViewpointCluster vc;
  vc.id = 7;
  vc.frontier_ids = {1, 2, 3};
  vc.viewpoints.resize(3);
  vc.viewpoints[0].position_w = Vec3(nan, 0, 2);
  vc.viewpoints[1].position_w = Vec3(5.5, 0, 2);  // inside the obstacle
  vc.viewpoints[2].position_w = Vec3(0, 0, 2);
  for (std::uint32_t i = 0; i < 3; ++i) vc.viewpoints[i].cluster_id = i + 1;
  set.clusters.push_back(vc);
  auto st = topo.update(TopologyInput{Vec3(nan, 0, 0), &set, std::nullopt}, g);
  EXPECT_EQ(st.dropped_invalid, 2u);  // NaN viewpoint + NaN robot position
  EXPECT_EQ(st.rejected_in_collision, 1u);
  EXPECT_EQ(st.nodes_added, 1u);
  // The same VC again: its viewpoints (same FC, same position) are not re-offered.
  st = topo.update(TopologyInput{Vec3(0, 0, 2), &set, std::nullopt}, g);
  EXPECT_EQ(st.candidates, 1u) << "only the NaN one is offered (and dropped) again";
  EXPECT_EQ(st.dropped_invalid, 1u);
  EXPECT_EQ(st.nodes_added, 0u);
  EXPECT_EQ(topo.nodeCount(), 1u) << "odometry node merged with the viewpoint node it stands on";
  EXPECT_FALSE(topo.shortestPath(Vec3(nan, 0, 0), Vec3(0, 0, 2), g));
}

}  // namespace
}  // namespace slider::topology
