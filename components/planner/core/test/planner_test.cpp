#include <gtest/gtest.h>

#include "slider/planner/planner.h"
#include <iostream>

#include "test_grid.h"

using namespace slider;
using namespace slider::planner;
using slider::planner::testutil::TestGrid;

namespace {

core::ViewpointClusterSet singleGoal(const Vec3& p, double yaw, std::uint32_t fc) {
  core::ViewpointClusterSet set;
  core::ViewpointCluster c;
  c.id = fc;
  c.center_w = p;
  c.frontier_ids = {fc};
  core::Viewpoint v;
  v.position_w = p;
  v.yaw_rad = yaw;
  v.cluster_id = fc;
  c.viewpoints = {v};
  set.clusters.push_back(c);
  return set;
}

// Closed loop with perfect tracking: replan every 0.1 s, the window follows the robot.
struct SimResult { bool reached = false; bool collided = false; int stuck = 0; int steps = 0; double time_s = 0; };

SimResult fly(Planner& planner, TestGrid& g, const core::ViewpointClusterSet& set, const GraphPathProvider& paths,
              Vec3 start, const Vec3& goal, int max_steps, const Vec3& window_half) {
  SimResult out;
  core::Odometry odom;
  odom.pose_w = core::Pose::fromYaw(start, 0.0);
  core::Trajectory cur;
  core::TimeNs now = 0;
  for (int k = 0; k < max_steps; ++k) {
    g.setWindow(odom.pose_w.position, window_half);
    PlannerInput in;
    in.now_ns = now;
    in.odometry = odom;
    in.clusters = &set;
    in.paths = &paths;
    in.map = &g;
    in.current = cur.pieces.empty() ? nullptr : &cur;
    const auto o = planner.replan(in);
    out.stuck += o.status.state == core::PlannerState::kStuck;
    if (o.status.state == core::PlannerState::kStuck && out.stuck <= 3)
      std::cout << "stuck at " << odom.pose_w.position.transpose() << ": " << o.status.detail << "\n";
    cur = o.trajectory;
    for (double t = 0.0; t <= 0.1; t += 0.01)
      out.collided |= g.isInflated(cur.evaluate(now + core::fromSec(t)).position);
    now += core::fromSec(0.1);
    const auto st = cur.evaluate(now);
    odom.pose_w = core::Pose::fromYaw(st.position, st.yaw);
    odom.velocity_w = st.velocity;
    odom.angular_velocity_b = Vec3(0, 0, st.yaw_rate);
    out.steps = k + 1;
    if ((st.position - goal).norm() < 0.6) { out.reached = true; break; }
  }
  out.time_s = out.steps * 0.1;
  return out;
}

// U-shaped trap: the robot starts inside a U whose bottom (x = 6) blocks the way to the goal
// at (12, 0); the U opens toward -x. Walls are taller than the window.
TestGrid uTrap() {
  TestGrid g(Vec3(-14, -18, -4), Vec3(18, 18, 7), 0.1);
  g.addBox(Vec3(6, -10, -4), Vec3(6.3, 10, 7));     // bottom
  g.addBox(Vec3(-4, 10, -4), Vec3(6.3, 10.3, 7));   // arms
  g.addBox(Vec3(-4, -10.3, -4), Vec3(6.3, -10, 7));
  g.inflate(0.3);
  return g;
}

}  // namespace

TEST(Planner, UTrapEscapedWithTopologicalReferenceOnly) {
  const Vec3 start(0, 0, 1), goal(12, 0, 1);
  const auto set = singleGoal(goal, 0.0, 7);
  const Vec3 half(10, 10, 3);
  // Topological graph around the U (as the topology component would build it).
  core::TopoGraph graph;
  const std::vector<Vec3> nodes{start, Vec3(-7, 0, 1), Vec3(-7, 13, 1), Vec3(9, 13, 1), goal};
  for (std::uint32_t i = 0; i < nodes.size(); ++i) graph.nodes.push_back({i + 1, nodes[i], core::TopoNodeKind::kViewpoint});
  for (std::uint32_t i = 0; i + 1 < nodes.size(); ++i)
    graph.edges.push_back({i + 1, i + 2, (nodes[i + 1] - nodes[i]).norm()});

  {
    TestGrid g = uTrap();
    TopoGraphPathsConfig pc;
    pc.attach_radius_m = 4.0;
    TopoGraphPaths paths(graph, &g, pc);
    Planner planner;
    const auto r = fly(planner, g, set, paths, start, goal, 600, half);
    EXPECT_TRUE(r.reached) << "with reference: not reached after " << r.time_s << " s";
    EXPECT_FALSE(r.collided);
  }
  {
    // Without the graph the reference is the straight line: the local planner alone cannot
    // see a way around the U inside its window and gets stuck.
    TestGrid g = uTrap();
    FunctionPathProvider none([](const Vec3&, const Vec3&) { return GraphPath{}; });
    Planner planner;
    const auto r = fly(planner, g, set, none, start, goal, 300, half);
    EXPECT_FALSE(r.reached);
    EXPECT_FALSE(r.collided);
    EXPECT_GT(r.stuck, 100);
  }
}

TEST(Planner, GoalDoesNotFlipFlopWhileFlying) {
  // Two equal clusters left and right; the robot commits to one and flies there.
  core::ViewpointClusterSet set = singleGoal(Vec3(-8, 0, 1), M_PI, 1);
  set.clusters.push_back(singleGoal(Vec3(8, 0, 1), 0.0, 2).clusters[0]);
  TestGrid g(Vec3(-15, -15, -3), Vec3(15, 15, 5), 0.1);
  g.inflate(0.3);
  FunctionPathProvider straight([](const Vec3& a, const Vec3& b) { return GraphPath{true, (b - a).norm(), {a, b}}; });
  Planner planner;
  core::Odometry odom;
  odom.pose_w = core::Pose::fromYaw(Vec3(0, 0, 1), M_PI / 2);
  core::Trajectory cur;
  core::TimeNs now = 0;
  std::vector<std::uint32_t> goals;
  for (int k = 0; k < 60; ++k) {
    g.setWindow(odom.pose_w.position, Vec3(10, 10, 3));
    PlannerInput in{now, odom, &set, &straight, &g, cur.pieces.empty() ? nullptr : &cur};
    const auto o = planner.replan(in);
    ASSERT_TRUE(o.status.has_goal);
    if (o.selection.stats.previous_reached) break;  // the next goal may differ
    goals.push_back(o.selection.goal.frontier_id);
    cur = o.trajectory;
    now += core::fromSec(0.1);
    const auto st = cur.evaluate(now);
    odom.pose_w = core::Pose::fromYaw(st.position, st.yaw);
    odom.velocity_w = st.velocity;
  }
  EXPECT_GT(goals.size(), 10u);
  for (std::size_t k = 1; k < goals.size(); ++k) EXPECT_EQ(goals[k], goals[0]) << "replan " << k;
}

TEST(Planner, FinishedWhenNoClusterLeft) {
  TestGrid g(Vec3(-5, -5, -2), Vec3(5, 5, 3), 0.1);
  core::ViewpointClusterSet empty;
  FunctionPathProvider none([](const Vec3&, const Vec3&) { return GraphPath{}; });
  Planner planner;
  core::Odometry odom;
  odom.pose_w = core::Pose::fromYaw(Vec3(0, 0, 1), 0.0);
  odom.velocity_w = Vec3(1, 0, 0);
  const auto o = planner.replan(PlannerInput{0, odom, &empty, &none, &g, nullptr});
  EXPECT_EQ(o.status.state, core::PlannerState::kFinished);
  EXPECT_FALSE(o.status.has_goal);
  EXPECT_LT(o.trajectory.evaluateLocal(o.trajectory.duration()).velocity.norm(), 1e-6);
  EXPECT_GT(o.trajectory.id, 0u);
}

TEST(Planner, NanPoseAndGoalRejected) {
  TestGrid g(Vec3(-5, -5, -2), Vec3(5, 5, 3), 0.1);
  const auto set = singleGoal(Vec3(3, 0, 1), 0.0, 1);
  FunctionPathProvider none([](const Vec3&, const Vec3&) { return GraphPath{}; });
  Planner planner;
  core::Odometry odom;
  odom.pose_w.position = Vec3(std::nan(""), 0, 1);
  EXPECT_THROW(planner.replan(PlannerInput{0, odom, &set, &none, &g, nullptr}), std::invalid_argument);
  odom.pose_w.position = Vec3(0, 0, 1);
  odom.velocity_w = Vec3(0, std::numeric_limits<double>::infinity(), 0);
  EXPECT_THROW(planner.replan(PlannerInput{0, odom, &set, &none, &g, nullptr}), std::invalid_argument);
  odom.velocity_w = Vec3::Zero();
  EXPECT_THROW(planner.planToGoal(PlannerInput{0, odom, &set, &none, &g, nullptr}, Vec3(std::nan(""), 0, 0), 0.0),
               std::invalid_argument);
  EXPECT_THROW(planner.planToGoal(PlannerInput{0, odom, &set, &none, &g, nullptr}, Vec3(1, 0, 1), std::nan("")),
               std::invalid_argument);
  EXPECT_THROW(planner.replan(PlannerInput{0, odom, nullptr, &none, &g, nullptr}), std::invalid_argument);
  PlannerConfig bad;
  bad.max_stuck_replans = 0;
  EXPECT_THROW(Planner{bad}, std::invalid_argument);
  // A valid goal works.
  const auto o = planner.planToGoal(PlannerInput{0, odom, &set, &none, &g, nullptr}, Vec3(3, 0, 1), 0.0);
  EXPECT_EQ(o.status.state, core::PlannerState::kReturning);
}

// Two viewpoint clusters on a line: with fly_through the robot passes the first goal at
// speed on its way to the second; without it, it slows to (almost) a stop there.
TEST(Planner, FliesThroughTheGoalTowardTheNextViewpoint) {
  auto speedAtFirstGoal = [](bool fly_through) {
    TestGrid g(Vec3(-5, -10, -2), Vec3(40, 10, 4), 0.1);
    core::ViewpointClusterSet set = singleGoal(Vec3(10, 0, 1), 0.0, 1);
    set.clusters.push_back(singleGoal(Vec3(22, 0, 1), 0.0, 2).clusters[0]);
    FunctionPathProvider straight([](const Vec3& a, const Vec3& b) {
      GraphPath p;
      p.found = true;
      p.waypoints_w = {a, b};
      p.length_m = (b - a).norm();
      return p;
    });
    PlannerConfig cfg;
    cfg.fly_through = fly_through;
    Planner planner(cfg);
    core::Odometry odom;
    odom.pose_w = core::Pose::fromYaw(Vec3(0, 0, 1), 0.0);
    core::Trajectory cur;
    core::TimeNs now = 0;
    double closest = 1e9, speed_at_closest = -1.0;
    bool collided = false;
    for (int k = 0; k < 200 && odom.pose_w.position.x() < 14.0; ++k) {
      g.setWindow(odom.pose_w.position, Vec3(15, 8, 3));
      const auto o = planner.replan(PlannerInput{now, odom, &set, &straight, &g, cur.pieces.empty() ? nullptr : &cur});
      if (k == 0) {
        EXPECT_EQ(o.status.goal_w.x(), 10.0) << "the first goal is the nearer cluster";
      }
      cur = o.trajectory;
      for (double t = 0.0; t < 0.1; t += 0.01) {
        const auto st = cur.evaluate(now + core::fromSec(t));
        collided |= g.isInflated(st.position);
        const double d = (st.position - Vec3(10, 0, 1)).norm();
        if (d < closest) {
          closest = d;
          speed_at_closest = st.velocity.norm();
        }
      }
      now += core::fromSec(0.1);
      const auto st = cur.evaluate(now);
      odom.pose_w = core::Pose::fromYaw(st.position, st.yaw);
      odom.velocity_w = st.velocity;
    }
    EXPECT_LT(closest, 0.6) << "the robot never came near the goal";
    EXPECT_FALSE(collided);
    return speed_at_closest;
  };
  const double through = speedAtFirstGoal(true), stop = speedAtFirstGoal(false);
  // Without fly-through the robot brakes toward the goal until it counts as reached
  // (goal_reached_dist_m), then turns to the next one.
  EXPECT_GT(through, 3.0) << "fly-through should pass the goal at speed (stop: " << stop << " m/s)";
  EXPECT_GT(through, stop + 1.0) << "fly-through " << through << " m/s vs stop " << stop << " m/s";
}
