#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <iostream>
#include <map>
#include <random>
#include <stdexcept>

#include "slider/planner/local_planner.h"
#include "test_grid.h"

using namespace slider;
using namespace slider::planner;
using slider::planner::testutil::TestGrid;

namespace {

struct DenseResult { bool collision = false; double vmax = 0, amax = 0, wmax = 0; };

// Independent dense check (every 10 ms and the end point) against the map and limits.
DenseResult denseCheck(const core::Trajectory& t, const core::OccupancyQuery& map) {
  DenseResult r;
  const double D = t.duration();
  for (double s = 0.0;; s += 0.01) {
    const double ss = std::min(s, D);
    const auto st = t.evaluateLocal(ss);
    r.collision |= map.isInflated(st.position);
    r.vmax = std::max(r.vmax, st.velocity.norm());
    r.amax = std::max(r.amax, st.acceleration.norm());
    r.wmax = std::max(r.wmax, std::abs(st.yaw_rate));
    if (ss >= D) break;
  }
  return r;
}

TestGrid openGrid() {
  TestGrid g(Vec3(-20, -20, -2), Vec3(20, 20, 6), 0.1);
  g.inflate(0.3);
  g.setWindow(Vec3(0, 0, 1), Vec3(15, 15, 3));
  return g;
}

}  // namespace

TEST(MinJerk, MeetsBoundaryConditionsAndIsContinuous) {
  std::vector<Vec3> w{Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 2, 1), Vec3(4, 0, 1)};
  std::vector<double> T{1.0, 0.8, 1.2};
  const Vec3 v0(1, 0, 0), a0(0, 0.5, 0);
  const auto pcs = solveMinJerk(w, T, v0, a0, Vec3::Zero(), Vec3::Zero());
  core::Trajectory tr;
  tr.pieces = pcs;
  auto s0 = tr.evaluateLocal(0.0);
  EXPECT_TRUE(s0.position.isApprox(w[0]));
  EXPECT_TRUE(s0.velocity.isApprox(v0));
  EXPECT_TRUE(s0.acceleration.isApprox(a0));
  const auto se = tr.evaluateLocal(tr.duration() - 1e-9);
  EXPECT_LT((se.position - w[3]).norm(), 1e-6);
  EXPECT_LT(se.velocity.norm(), 1e-6);
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < pcs.size(); ++k) {
    t += T[k];
    const auto a = tr.evaluateLocal(t - 1e-7), b = tr.evaluateLocal(t + 1e-7);
    EXPECT_LT((a.position - w[k + 1]).norm(), 1e-5);
    EXPECT_LT((a.velocity - b.velocity).norm(), 1e-4);
    EXPECT_LT((a.acceleration - b.acceleration).norm(), 1e-3);
  }
  EXPECT_THROW(solveMinJerk(w, {1.0}, v0, a0, v0, a0), std::invalid_argument);
  EXPECT_THROW(solveMinJerk(w, {1.0, 0.0, 1.0}, v0, a0, v0, a0), std::invalid_argument);
}

TEST(LocalPlanner, FreeSpaceReachesGoalWithinLimits) {
  TestGrid g = openGrid();
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  const auto r = lp.plan(s, {Vec3(0, 0, 1), Vec3(8, 3, 1)}, 1.0, g, 0);
  ASSERT_TRUE(r.success) << r.stats.detail;
  const auto end = r.trajectory.evaluateLocal(r.trajectory.duration());
  EXPECT_LT((end.position - Vec3(8, 3, 1)).norm(), 1e-3);
  EXPECT_NEAR(core::wrapAngle(end.yaw - 1.0), 0.0, 0.05);
  const auto d = denseCheck(r.trajectory, g);
  EXPECT_FALSE(d.collision);
  EXPECT_LE(d.vmax, 5.0 + 1e-3);
  EXPECT_LE(d.amax, 5.0 + 1e-3);
  EXPECT_LE(d.wmax, 1.5 + 1e-3);
  EXPECT_GT(d.vmax, 2.0);  // it actually moves briskly
}

TEST(LocalPlanner, RelaxedCorridorIsFlownOnlyWhenTheDenseCheckPasses) {
  // Flying sideways at 4 m/s with a goal straight ahead and thin boxes (0.2 m growth): the
  // turn cannot stay inside the corridor. Relaxed, the limits-only trajectory is flown when
  // it passes the dense map check, and refused when it would reach a wall.
  TestGrid g = openGrid();
  LocalPlannerConfig cfg;
  cfg.corridor_max_grow_m = 0.2;
  PlanStart s;
  s.position_w = Vec3(2, 5, 2);
  s.velocity_w = Vec3(0, 4, 0);
  const std::vector<Vec3> ref{s.position_w, Vec3(12, 5, 2)};
  const auto strict = LocalPlanner(cfg).plan(s, ref, 0.0, g, 0);
  EXPECT_FALSE(strict.success);
  EXPECT_EQ(strict.stats.failure, LocalFailure::kTrajectoryFailed) << strict.stats.detail;
  cfg.relax_corridor = true;
  const auto relaxed = LocalPlanner(cfg).plan(s, ref, 0.0, g, 0);
  ASSERT_TRUE(relaxed.success) << relaxed.stats.detail;
  EXPECT_TRUE(relaxed.stats.corridor_relaxed);
  const auto d = denseCheck(relaxed.trajectory, g);
  EXPECT_FALSE(d.collision);
  EXPECT_LE(d.vmax, 5.0 + 1e-3);
  EXPECT_LE(d.amax, 5.0 + 1e-3);
  double y_max = 0.0;
  for (double t = 0; t <= relaxed.trajectory.duration(); t += 0.01) y_max = std::max(y_max, relaxed.trajectory.evaluateLocal(t).position.y());
  EXPECT_GT(y_max, 5.0 + 0.2 + 0.5);  // well outside the boxes
  // A wall the sideways overshoot reaches: refused (and the fallback never collides).
  TestGrid walled = openGrid();
  walled.addBox(Vec3(0, y_max - 0.5, -2), Vec3(15, y_max, 6));
  walled.inflate(0.3);
  const auto blocked = LocalPlanner(cfg).plan(s, ref, 0.0, walled, 0);
  EXPECT_FALSE(blocked.success);
  EXPECT_EQ(blocked.stats.failure, LocalFailure::kCollision) << blocked.stats.detail;
  EXPECT_FALSE(denseCheck(blocked.trajectory, walled).collision);
}

TEST(LocalPlanner, GoalOutsideWindowProjectedAlongReference) {
  TestGrid g = openGrid();
  g.setWindow(Vec3(0, 0, 1), Vec3(5, 5, 3));
  LocalPlanner lp;
  bool reaches = true;
  const Vec3 lg = lp.localGoal({Vec3(0, 0, 1), Vec3(3, 0, 1), Vec3(3, 20, 1)}, g, &reaches);
  EXPECT_FALSE(reaches);
  EXPECT_NEAR(lg.x(), 3.0, 1e-9);
  EXPECT_LE(lg.y(), 4.0 + 1e-9);
  EXPECT_GT(lg.y(), 3.5);
}

TEST(LocalPlanner, RandomObstacleFieldsNeverCollideNorExceedLimits) {
  int successes = 0, plans = 0;
  std::map<std::string, int> failures;
  for (int seed = 0; seed < 12; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    TestGrid g(Vec3(-2, -12, -1), Vec3(30, 12, 4), 0.1);
    const Vec3 start(0, 0, 1), goal(26, 0, 1);
    testutil::addForest(g, Vec3(2, -11, -1), Vec3(28, 11, 4), 90, 0.6, rng, {start, goal}, 1.0);
    g.inflate(0.3);
    LocalPlannerConfig cfg;
    LocalPlanner lp(cfg);
    // Closed loop: perfect tracking, replan every 0.1 s from the current trajectory state.
    PlanStart s;
    s.position_w = start;
    core::Trajectory cur;
    core::TimeNs now = 0;
    for (int step = 0; step < 120; ++step) {
      g.setWindow(s.position_w, Vec3(10, 10, 2.5));
      const auto r = lp.plan(s, {s.position_w, goal}, 0.0, g, now, cur.pieces.empty() ? nullptr : &cur);
      ++plans;
      successes += r.success;
      if (!r.success) ++failures[std::string(toString(r.stats.failure)) + ": " + r.stats.detail.substr(0, 60)];
      ASSERT_FALSE(r.trajectory.pieces.empty());
      const auto d = denseCheck(r.trajectory, g);
      ASSERT_FALSE(d.collision) << "seed " << seed << " step " << step << " " << r.stats.detail;
      ASSERT_LE(d.vmax, 5.0 * 1.001) << "seed " << seed;
      ASSERT_LE(d.amax, 5.0 * 1.001) << "seed " << seed;
      ASSERT_LE(d.wmax, 1.5 * 1.001) << "seed " << seed;
      cur = r.trajectory;
      now += core::fromSec(0.1);
      const auto st = cur.evaluate(now);
      s.position_w = st.position;
      s.velocity_w = st.velocity;
      s.acceleration_w = st.acceleration;
      s.yaw_rad = st.yaw;
      s.yaw_rate = st.yaw_rate;
      if ((s.position_w - goal).norm() < 0.3) break;
    }
    EXPECT_LT((s.position_w - goal).norm(), 0.5) << "seed " << seed << " did not arrive";
  }
  for (const auto& [why, n] : failures) std::cout << "  failed plans: " << n << " x " << why << "\n";
  // Failed plans brake and replan (by design); most plans must succeed.
  EXPECT_GT(successes, plans * 3 / 4);
}

TEST(LocalPlanner, BrakesWhenThePathIsFullyBlocked) {
  TestGrid g = openGrid();
  g.setWindow(Vec3(0, 0, 1), Vec3(10, 10, 3));
  // A wall across the whole window at x = 6.
  g.addBox(Vec3(6, -15, -2), Vec3(6.3, 15, 6));
  g.inflate(0.3);
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  s.velocity_w = Vec3(3, 0, 0);
  const auto r = lp.plan(s, {Vec3(0, 0, 1), Vec3(9, 0, 1)}, 0.0, g, 0);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.braking);
  EXPECT_EQ(r.stats.failure, LocalFailure::kNoGuidePath);
  const auto d = denseCheck(r.trajectory, g);
  EXPECT_FALSE(d.collision);
  EXPECT_LE(d.amax, 5.0 + 1e-3);
  const auto end = r.trajectory.evaluateLocal(r.trajectory.duration() - 1e-9);
  EXPECT_LT(end.velocity.norm(), 1e-3);
  EXPECT_LT(end.position.x(), 5.7);
  EXPECT_GT(end.position.x(), 0.5);  // it brakes forward, it does not jump back
}

TEST(LocalPlanner, AFailedPlanKeepsFlyingThePreviousTrajectoryWhileItIsSafe) {
  TestGrid g = openGrid();
  LocalPlanner lp;
  PlanStart s0;
  s0.position_w = Vec3(0, 0, 1);
  const auto prev = lp.plan(s0, {Vec3(0, 0, 1), Vec3(4, 0, 1)}, 0.0, g, 0);
  ASSERT_TRUE(prev.success) << prev.stats.detail;
  // Now a wall across the whole window at x = 6: the new goal (9, 0) cannot be reached, the
  // previous trajectory (ending at rest at x = 4) is still free.
  TestGrid walled = openGrid();
  walled.addBox(Vec3(6, -15, -2), Vec3(6.3, 15, 6));
  walled.inflate(0.3);
  auto startOn = [&](double t) { return PlanStart::from(prev.trajectory.evaluateLocal(t)); };
  const core::TimeNs now = core::fromSec(0.5);
  const PlanStart on = startOn(0.5);
  const auto r = lp.plan(on, {on.position_w, Vec3(9, 0, 1)}, 0.0, walled, now, &prev.trajectory);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.braking);
  EXPECT_EQ(r.stats.failure, LocalFailure::kNoGuidePath);
  EXPECT_NE(r.stats.detail.find("kept the previous trajectory"), std::string::npos) << r.stats.detail;
  ASSERT_EQ(r.trajectory.pieces.size(), prev.trajectory.pieces.size());
  EXPECT_EQ(r.trajectory.start_time_ns, prev.trajectory.start_time_ns);
  EXPECT_FALSE(denseCheck(r.trajectory, walled).collision);

  // Not kept: the rest of it is blocked now ...
  TestGrid blocked = openGrid();
  blocked.addBox(Vec3(6, -15, -2), Vec3(6.3, 15, 6));
  blocked.addBox(Vec3(3, -1, 0), Vec3(3.3, 1, 2));
  blocked.inflate(0.3);
  EXPECT_TRUE(lp.plan(on, {on.position_w, Vec3(9, 0, 1)}, 0.0, blocked, now, &prev.trajectory).braking);
  // ... the robot is not on it (the start came from odometry) ...
  PlanStart off = on;
  off.position_w.y() += 0.3;
  EXPECT_TRUE(lp.plan(off, {off.position_w, Vec3(9, 0, 1)}, 0.0, walled, now, &prev.trajectory).braking);
  // ... less than keep_previous_min_s of it is left ...
  const double near_end = prev.trajectory.duration() - 0.2;
  const PlanStart late = startOn(near_end);
  EXPECT_TRUE(lp.plan(late, {late.position_w, Vec3(9, 0, 1)}, 0.0, walled, core::fromSec(near_end), &prev.trajectory).braking);
  // ... or the fallback is off.
  LocalPlannerConfig cfg;
  cfg.keep_previous_min_s = 0.0;
  EXPECT_TRUE(LocalPlanner(cfg).plan(on, {on.position_w, Vec3(9, 0, 1)}, 0.0, walled, now, &prev.trajectory).braking);
  cfg.keep_previous_min_s = -1.0;
  EXPECT_THROW(LocalPlanner{cfg}, std::invalid_argument);
}

TEST(LocalPlanner, NeverReturnsACollidingTrajectoryEvenWhenBrakingCannotAvoidIt) {
  TestGrid g = openGrid();
  g.addBox(Vec3(1.2, -15, -2), Vec3(1.5, 15, 6));
  g.inflate(0.3);
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  s.velocity_w = Vec3(5, 0, 0);  // stop distance > 0.6 m: braking straight would collide
  const auto r = lp.plan(s, {Vec3(0, 0, 1), Vec3(9, 0, 1)}, 0.0, g, 0);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(denseCheck(r.trajectory, g).collision);
}

TEST(LocalPlanner, IsBlockedDetectsNewObstacles) {
  TestGrid g = openGrid();
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  const auto r = lp.plan(s, {Vec3(0, 0, 1), Vec3(10, 0, 1)}, 0.0, g, 0);
  ASSERT_TRUE(r.success);
  EXPECT_FALSE(lp.isBlocked(r.trajectory, g, 0));
  TestGrid g2 = openGrid();
  g2.addBox(Vec3(6, -1, 0), Vec3(6.5, 1, 2));
  g2.inflate(0.3);
  EXPECT_TRUE(lp.isBlocked(r.trajectory, g2, 0));
  // Once past the obstacle the remaining part is free.
  EXPECT_FALSE(lp.isBlocked(r.trajectory, g2, r.trajectory.start_time_ns + core::fromSec(r.trajectory.duration())));
}

TEST(LocalPlanner, FlightBandKeepsTheTrajectoryOutOfTheUnseenFloor) {
  // A wall across the window from z = 1.2 up: the only way past it is underneath, through
  // space the map holds as unknown (= free). Without a band the planner takes it; inside a
  // band [1.0, 4.0] it must not leave the band (it brakes instead).
  TestGrid g = openGrid();
  g.setWindow(Vec3(0, 0, 1), Vec3(10, 10, 3));
  g.addBox(Vec3(5, -15, 1.2), Vec3(5.3, 15, 6));
  g.inflate(0.3);
  LocalPlannerConfig cfg;
  LocalPlanner lp(cfg);
  PlanStart s;
  s.position_w = Vec3(0, 0, 1.5);
  const std::vector<Vec3> ref{Vec3(0, 0, 1.5), Vec3(9, 0, 1.5)};
  const auto free_run = lp.plan(s, ref, 0.0, g, 0);
  ASSERT_TRUE(free_run.success) << free_run.stats.detail;
  double min_z = 1e9;
  for (double t = 0; t <= free_run.trajectory.duration(); t += 0.01)
    min_z = std::min(min_z, free_run.trajectory.evaluateLocal(t).position.z());
  EXPECT_LT(min_z, 1.0);  // it dips under the wall

  const core::FlightEnvelopeQuery band(g, 1.0, 4.0);
  const auto banded = lp.plan(s, ref, 0.0, band, 0);
  EXPECT_FALSE(banded.success);
  const auto d = denseCheck(banded.trajectory, band);
  EXPECT_FALSE(d.collision);
  for (double t = 0; t <= banded.trajectory.duration(); t += 0.01) {
    const double z = banded.trajectory.evaluateLocal(t).position.z();
    EXPECT_GE(z, 1.0 - 1e-6);
    EXPECT_LE(z, 4.0 + 1e-6);
  }
  // A goal reachable inside the band is still reached.
  const auto ok = lp.plan(s, {Vec3(0, 0, 1.5), Vec3(4, 3, 2.5)}, 0.0, band, 0);
  ASSERT_TRUE(ok.success) << ok.stats.detail;
  EXPECT_FALSE(denseCheck(ok.trajectory, band).collision);
}

TEST(LocalPlanner, EscapeFromTheInflatedLayerNeverGoesDeeper) {
  // A shelf top at z = 1.0, inflated to 1.3; the robot starts 0.05 m inside the layer.
  TestGrid g = openGrid();
  g.addBox(Vec3(-2, -2, 0), Vec3(6, 2, 1.0));
  g.inflate(0.3);
  LocalPlannerConfig cfg;
  cfg.escape_never_deeper = true;
  LocalPlanner lp(cfg);
  const Vec3 start(0, 0, 1.25);
  ASSERT_TRUE(g.isInflated(start));
  auto traj = [&](const Vec3& end) {
    core::Trajectory t;
    t.pieces = solveMinJerk({start, end}, {1.0}, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
    return t;
  };
  // Sinking 0.2 m onto the shelf while within the escape radius: rejected.
  EXPECT_FALSE(lp.check(traj(Vec3(0.3, 0, 1.05)), g, &start).collision_free);
  // Climbing out: accepted; sideways at the same height: accepted (not deeper).
  EXPECT_TRUE(lp.check(traj(Vec3(0.2, 0, 1.6)), g, &start).collision_free);
  EXPECT_TRUE(lp.check(traj(Vec3(0.4, 0, 1.25)), g, &start).collision_free);
  // Without the escape the same climb counts as a collision (it starts inflated); with the
  // rule off the sinking trajectory passes (what the rule changes).
  EXPECT_FALSE(lp.check(traj(Vec3(0.2, 0, 1.6)), g, nullptr).collision_free);
  LocalPlannerConfig any_escape;
  any_escape.escape_never_deeper = false;
  EXPECT_TRUE(LocalPlanner(any_escape).check(traj(Vec3(0.3, 0, 1.05)), g, &start).collision_free);
  // Less than a cell: from 0.01 m inside the layer, 0.08 m deeper is rejected (whole-cell
  // depths with half a cell of slack accepted it, and each replan could sink again).
  const Vec3 edge(0, 0, 1.29);
  ASSERT_TRUE(g.isInflated(edge));
  core::Trajectory sink;
  sink.pieces = solveMinJerk({edge, Vec3(0.3, 0, 1.21)}, {1.0}, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  EXPECT_FALSE(lp.check(sink, g, &edge).collision_free);
  core::Trajectory level;
  level.pieces = solveMinJerk({edge, Vec3(0.3, 0, 1.29)}, {1.0}, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  EXPECT_TRUE(lp.check(level, g, &edge).collision_free);
}

TEST(FlightEnvelopeQuery, BandIsInflatedObstacleButNotRawOccupancy) {
  TestGrid g = openGrid();
  const core::FlightEnvelopeQuery band(g, 0.5, 3.5);
  EXPECT_TRUE(band.isInflated(Vec3(0, 0, 0.4)));
  EXPECT_TRUE(band.isInflated(Vec3(0, 0, 3.6)));
  EXPECT_FALSE(band.isInflated(Vec3(0, 0, 2.0)));
  EXPECT_FALSE(band.isOccupied(Vec3(0, 0, 0.4)));  // visibility is unaffected
  EXPECT_FALSE(band.lineFree(Vec3(0, 0, 2), Vec3(3, 0, 0.2), true));
  EXPECT_TRUE(band.lineFree(Vec3(0, 0, 2), Vec3(3, 0, 0.2), false));
  EXPECT_TRUE(band.lineFree(Vec3(0, 0, 2), Vec3(3, 0, 1.0), true));
}

TEST(LocalPlanner, BadInputRejected) {
  TestGrid g = openGrid();
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(std::nan(""), 0, 1);
  EXPECT_THROW(lp.plan(s, {Vec3(1, 0, 1)}, 0.0, g, 0), std::invalid_argument);
  s.position_w = Vec3(0, 0, 1);
  EXPECT_THROW(lp.plan(s, {Vec3(1, std::nan(""), 1)}, 0.0, g, 0), std::invalid_argument);
  EXPECT_THROW(lp.plan(s, {Vec3(1, 0, 1)}, std::nan(""), g, 0), std::invalid_argument);
  LocalPlannerConfig bad;
  bad.v_max = -1;
  EXPECT_THROW(LocalPlanner{bad}, std::invalid_argument);
  bad = {};
  bad.check_dt_s = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.opt_time_weight = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.opt_limit_ratio = 1.5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.opt_max_iterations = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// ---- SeenFloor and the flight envelope -------------------------------------------------

namespace {
// Reference: the definition, pose by pose, for the column holding (x, y): each pose's span
// [lowest beam at the nearest point, min(highest beam there, range at the farthest point)],
// widened to the body's [z - clearance, z + clearance] in the columns its disc touches,
// merged as a union when it overlaps the column's span and replacing it when not.
std::pair<float, float> referenceSpan(const std::vector<Vec3>& poses, const core::SeenFloorConfig& c, double x, double y) {
  const double t = std::tan(-c.min_elevation_deg * M_PI / 180.0), up = std::tan(c.max_elevation_deg * M_PI / 180.0);
  const double lx = std::floor(x / c.column_m) * c.column_m, ly = std::floor(y / c.column_m) * c.column_m;
  float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();
  auto merge = [&](float a, float b) {
    if (lo <= hi && a <= hi && b >= lo) {
      lo = std::min(lo, a);
      hi = std::max(hi, b);
    } else {
      lo = a;
      hi = b;
    }
  };
  for (const Vec3& q : poses) {
    const double fx = std::max(std::abs(lx - q.x()), std::abs(lx + c.column_m - q.x()));
    const double fy = std::max(std::abs(ly - q.y()), std::abs(ly + c.column_m - q.y()));
    const double nx = std::clamp(q.x(), lx, lx + c.column_m) - q.x();
    const double ny = std::clamp(q.y(), ly, ly + c.column_m) - q.y();
    const double dn = std::hypot(nx, ny);
    if (fx * fx + fy * fy <= c.range_m * c.range_m)
      merge(static_cast<float>(q.z() - t * dn),
            static_cast<float>(q.z() + std::min(up * dn, std::sqrt(c.range_m * c.range_m - fx * fx - fy * fy))));
    // The columns the body's disc (radius clearance_m) touches.
    if (c.clearance_m > 0.0 && dn <= c.clearance_m) merge(static_cast<float>(q.z() - c.clearance_m), static_cast<float>(q.z() + c.clearance_m));
  }
  return {lo, hi};
}
}  // namespace

TEST(SeenFloor, ConeFloorPerColumnMatchesTheDefinition) {
  core::SeenFloorConfig c;
  c.enabled = true;
  core::SeenFloor f(c);
  const double t = std::tan(7.0 * M_PI / 180.0);
  EXPECT_TRUE(std::isinf(f.floorAt(0.1, 0.1)));  // nothing swept yet
  f.addSensorPose(Vec3(0.2, 0.2, 2.5));
  EXPECT_FLOAT_EQ(f.floorAt(0.1, 0.3), 2.2f);                                  // own column: the body was there, radius 0.3
  EXPECT_FLOAT_EQ(f.floorAt(0.6, 0.3), 2.2f);                                  // the next column, 0.3 m away: the body's disc touches it
  EXPECT_NEAR(f.floorAt(1.1, 0.3), 2.5 - t * 0.8, 1e-5);                       // beyond the disc: the cone, 0.8 m away
  EXPECT_NEAR(f.floorAt(10.25, 0.25), 2.5 - t * 9.8, 1e-5);                    // nearest point (10, 0.2)
  EXPECT_TRUE(std::isinf(f.floorAt(13.1, 0.25)));                              // partly beyond range
  EXPECT_TRUE(f.allows(Vec3(0.2, 0.2, 2.5)));                                  // hovering where the body is
  EXPECT_FALSE(f.allows(Vec3(0.2, 0.2, 2.49)));                                // no descent on the spot
  // At (10.25, 0.25) the disc touches [9.5, 10) x [0, 0.5) too, the highest floor (nearest (9.5, 0.2)).
  EXPECT_TRUE(f.allows(Vec3(10.25, 0.25, 2.5 - t * 9.3 + 0.31)));              // clearance 0.3 above every touched floor
  EXPECT_FALSE(f.allows(Vec3(10.25, 0.25, 2.5 - t * 9.3 + 0.29)));
  EXPECT_FALSE(f.allows(Vec3(12.85, 0.25, 2.0)));                              // its disc reaches a column beyond range
  EXPECT_FALSE(f.allows(Vec3(40, 0, 100)));                                    // never swept: nowhere allowed
  // Random poses across tile borders and negative coordinates against the reference.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-30, 30), z(0.5, 3.5);
  std::vector<Vec3> poses{Vec3(0.2, 0.2, 2.5)};
  for (int i = 0; i < 40; ++i) {
    poses.emplace_back(xy(rng), xy(rng), z(rng));
    f.addSensorPose(poses.back());
  }
  int swept = 0;
  for (int i = 0; i < 4000; ++i) {
    const double x = xy(rng) * 1.3, y = xy(rng) * 1.3;
    const auto [ref_lo, ref_hi] = referenceSpan(poses, c, x, y);
    const float got = f.floorAt(x, y), got_top = f.topAt(x, y);
    if (std::isinf(ref_lo)) {
      EXPECT_TRUE(std::isinf(got)) << x << " " << y;
      EXPECT_TRUE(std::isinf(got_top) && got_top < 0) << x << " " << y;
    } else {
      ++swept;
      EXPECT_NEAR(got, ref_lo, 1e-4) << x << " " << y;
      EXPECT_NEAR(got_top, ref_hi, 1e-4) << x << " " << y;
    }
  }
  EXPECT_GT(swept, 1000);
  EXPECT_GT(f.bytes(), f.tiles() * 1024);
}

TEST(SeenFloor, TheMapOccludesTheSweep) {
  // Open ground (z in [0, 0.1]) and a sensor at 0.93 m: the -7 deg beam meets the ground
  // 6.8 m out; beyond, the bare cone claims space under the ground (-0.58 m at 12.3 m),
  // the occluded sweep occluder_margin_m (0.2) over the ground's top. A box 0.6 m high at x
  // in [6, 6.5]: behind it no claim under its top + the margin. A pillar taller than the
  // sensor at y = 5: nothing behind it is claimed.
  TestGrid g(Vec3(-20, -20, 0), Vec3(20, 20, 4), 0.1);
  g.addBox(Vec3(-20, -20, 0.0), Vec3(20, 20, 0.05));
  core::SeenFloorConfig c;
  core::SeenFloor cone(c), occ(c);
  const Vec3 q(0.05, 0.05, 0.93);
  cone.addSensorPose(q);
  occ.addSensorPose(q, &g);
  EXPECT_NEAR(cone.floorAt(-12.2, 0.25), 0.93 - std::tan(7.0 * M_PI / 180.0) * 12.05, 1e-3);  // nearest point (-12, 0.05)
  EXPECT_NEAR(occ.floorAt(-12.2, 0.25), 0.3, 0.02);  // the margin over the ground's top, not below it
  EXPECT_NEAR(occ.floorAt(-3.2, 0.25), cone.floorAt(-3.2, 0.25), 0.02);  // before the ground blocks: the cone
  EXPECT_NEAR(occ.floorAt(0.1, 0.1), 0.63, 1e-5);  // the body's own column
  g.addBox(Vec3(6.0, -2, 0.0), Vec3(6.45, 2, 0.55));
  g.addBox(Vec3(-0.25, 5.0, 0.0), Vec3(0.25, 5.45, 3.0));
  core::SeenFloor occ2(c);
  occ2.addSensorPose(q, &g);
  // Behind the box at 10 m: its top (0.6 m) + the margin; the beam raised to pass a cell over
  // it (0.7 m at 6.45 m) is lower there (0.93 - 0.23 * 10 / 6.5 = 0.58 m).
  const float behind = occ2.floorAt(10.2, 0.2);
  EXPECT_NEAR(behind, 0.8f, 0.02f);
  EXPECT_TRUE(std::isinf(occ2.floorAt(0.1, 9.2)));  // behind the pillar
  EXPECT_TRUE(std::isfinite(cone.floorAt(0.1, 9.2)));
  EXPECT_TRUE(std::isfinite(occ2.floorAt(-0.1, -9.2)));  // the other side is open
  // Without obstacles the occluded sweep is the cone (to a step of the march).
  TestGrid empty(Vec3(-20, -20, -5), Vec3(20, 20, 4), 0.1);
  core::SeenFloor open(c);
  const Vec3 q2(1.3, -2.2, 2.5);
  open.addSensorPose(q2, &empty);
  core::SeenFloor bare(c);
  bare.addSensorPose(q2);
  int compared = 0;
  for (double x = -12; x <= 14; x += 0.5)
    for (double y = -15; y <= 11; y += 0.5) {
      const float a = open.floorAt(x + 0.25, y + 0.25), b = bare.floorAt(x + 0.25, y + 0.25);
      ASSERT_EQ(std::isinf(a), std::isinf(b)) << x << " " << y;
      if (std::isinf(a)) continue;
      EXPECT_NEAR(a, b, 0.02) << x << " " << y;
      ++compared;
    }
  EXPECT_GT(compared, 1500);
  c.azimuth_rays = 4;
  EXPECT_THROW(core::SeenFloor{c}, std::invalid_argument);
}

// level_behind_occluders: behind a cell at the sensor's height (a trunk) a ray claims the
// pose's level, [z - clearance_m, z]: the robot may pass behind it at the height it looked
// from, never lower; where no trunk is in the way the claims are those of the default.
TEST(SeenFloor, BehindATrunkOnlyThePosesLevelIsClaimed) {
  TestGrid g(Vec3(-20, -20, 0), Vec3(20, 20, 4), 0.1);
  g.addBox(Vec3(-20, -20, 0.0), Vec3(20, 20, 0.05));
  g.addBox(Vec3(-0.25, 5.0, 0.0), Vec3(0.25, 5.45, 3.0));  // a pillar taller than the sensor
  core::SeenFloorConfig c;
  core::SeenFloor dflt(c);
  c.level_behind_occluders = true;
  core::SeenFloor level(c);
  const Vec3 q(0.05, 0.05, 0.93);
  dflt.addSensorPose(q, &g);
  level.addSensorPose(q, &g);
  ASSERT_TRUE(std::isinf(dflt.floorAt(0.1, 9.2)));
  EXPECT_FLOAT_EQ(level.floorAt(0.1, 9.2), static_cast<float>(0.93 - c.clearance_m));
  EXPECT_FLOAT_EQ(level.topAt(0.1, 9.2), 0.93f);
  EXPECT_TRUE(level.allows(Vec3(0.1, 9.2, 0.95)));          // level, behind the pillar
  EXPECT_TRUE(level.allows(Vec3(0.1, 9.2, 1.2)));           // the body's bottom at the pose's height
  EXPECT_FALSE(level.allows(Vec3(0.1, 9.2, 0.85)));         // descending behind it: no
  EXPECT_FALSE(level.allows(Vec3(0.1, 9.2, 1.3)));          // above the level: not swept either
  EXPECT_FALSE(dflt.allows(Vec3(0.1, 9.2, 0.95)));
  // Everywhere else the two sweeps agree.
  int compared = 0;
  for (double x = -12; x <= 12; x += 0.5)
    for (double y = -12; y <= 12; y += 0.5) {
      const float a = dflt.floorAt(x + 0.25, y + 0.25), b = level.floorAt(x + 0.25, y + 0.25);
      if (std::isinf(a)) continue;
      if (x > -2.0 && x < 2.0 && y > 4.0) continue;  // columns some ray behind the pillar crossed
      EXPECT_FLOAT_EQ(a, b) << x << " " << y;
      EXPECT_FLOAT_EQ(dflt.topAt(x + 0.25, y + 0.25), level.topAt(x + 0.25, y + 0.25)) << x << " " << y;
      ++compared;
    }
  EXPECT_GT(compared, 1000);
}

// The occluded sweep gives the same spans with any thread count: each thread sweeps its share
// of the rays and the shares merge by max / min / or (the planner runs 2).
TEST(SeenFloor, TheSweepIsTheSameWithAnyThreadCount) {
  TestGrid g(Vec3(-20, -20, -1), Vec3(20, 20, 6), 0.1);
  g.addBox(Vec3(-20, -20, 0.0), Vec3(20, 20, 0.05));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-14.0, 14.0), h(0.2, 4.0);
  for (int k = 0; k < 60; ++k) {  // posts, boxes, a few overhangs
    const Vec3 c(u(rng), u(rng), 0.0);
    const double top = h(rng);
    if (k % 5 == 0) g.addBox(c + Vec3(-1.0, -0.6, top), c + Vec3(1.0, 0.6, top + 0.3));
    else g.addBox(c + Vec3(-0.2, -0.2, 0.0), c + Vec3(0.2, 0.2, top));
  }
  core::SeenFloorConfig one;
  core::SeenFloorConfig three = one;
  three.threads = 3;
  core::SeenFloor a(one), b(three);
  for (const Vec3& q : {Vec3(0.05, 0.05, 0.93), Vec3(3.2, -1.7, 2.4), Vec3(-4.1, 5.5, 1.2)}) {
    a.addSensorPose(q, &g);
    b.addSensorPose(q, &g);
  }
  int claimed = 0;
  for (double x = -19.75; x < 20; x += 0.5)
    for (double y = -19.75; y < 20; y += 0.5) {
      ASSERT_EQ(a.floorAt(x, y), b.floorAt(x, y)) << x << " " << y;
      ASSERT_EQ(a.topAt(x, y), b.topAt(x, y)) << x << " " << y;
      claimed += std::isfinite(a.floorAt(x, y)) ? 1 : 0;
    }
  EXPECT_GT(claimed, 1000);
  EXPECT_LT(claimed, 80 * 80);  // the obstacles shadow some columns
  // A map query that throws on a worker thread reaches the caller, as with one thread.
  struct Throwing final : core::OccupancyQuery {
    double resolution() const override { return 0.1; }
    bool inWindow(const Vec3&) const override { return true; }
    bool isOccupied(const Vec3&) const override { return false; }
    bool isInflated(const Vec3&) const override { return false; }
    bool lineFree(const Vec3&, const Vec3&, bool) const override { return true; }
    core::Aabb windowBounds() const override { return {Vec3::Constant(-50), Vec3::Constant(50)}; }
    std::optional<int> firstOccupiedInColumn(double x, double, int, int) const override {
      if (x < -5.0) throw std::runtime_error("map gone");  // only the rays towards -x (the second share)
      return std::nullopt;
    }
  } throwing;
  core::SeenFloor c(three);
  EXPECT_THROW(c.addSensorPose(Vec3(0.05, 0.05, 1.0), &throwing), std::runtime_error);
  three.threads = 9;
  EXPECT_THROW(core::SeenFloor{three}, std::invalid_argument);
}

// A roof the map does not hold behind a wall it does (campus seed 1, 1364 s): the -7 deg beam
// meets a flat roof at grazing incidence and seldom makes a cell, the wall face below it at a
// steep one. A sensor 1.1 m over the roof's height passes over the wall's top edge and descends
// across the roof: the claims behind the wall stay occluder_margin_m over its top; with
// floor_behind_occluders off (the forest scenario) or no margin they reach into the roof.
TEST(SeenFloor, NoClaimUnderARoofTheMapMissedBehindItsWall) {
  TestGrid g(Vec3(-20, -20, 0), Vec3(20, 20, 12), 0.1);
  g.addBox(Vec3(6.0, -10, 0.0), Vec3(6.05, 10, 8.85));  // the wall face, cells up to 8.9 m; the roof (9.0 m) not in the map
  const Vec3 q(0.05, 0.05, 10.1);
  for (const auto& [behind, margin] : {std::pair{true, 0.2}, std::pair{true, 0.0}, std::pair{false, 0.2}}) {
    SCOPED_TRACE(::testing::Message() << "behind " << behind << " margin " << margin);
    core::SeenFloorConfig c;
    c.floor_behind_occluders = behind;
    c.occluder_margin_m = margin;
    core::SeenFloor f(c);
    f.addSensorPose(q, &g);
    // 10 m out the beam is at 10.1 - tan(7 deg) * 10 = 8.87 m, under the roof's top.
    const float over_roof = f.floorAt(10.2, 0.2);
    if (behind && margin > 0) EXPECT_NEAR(over_roof, 9.1f, 0.02f);
    else if (behind) EXPECT_NEAR(over_roof, 8.9f, 0.02f);  // the wall's top, a cell under the roof's
    else EXPECT_NEAR(over_roof, 10.1 - std::tan(7.0 * M_PI / 180.0) * 10.0, 0.05);  // the beam
    EXPECT_NEAR(f.floorAt(3.2, 0.2), 10.1 - std::tan(7.0 * M_PI / 180.0) * 3.0, 0.05);  // before the wall: the cone
  }
  core::SeenFloorConfig bad;
  bad.occluder_margin_m = -0.1;
  EXPECT_THROW(core::SeenFloor{bad}, std::invalid_argument);
}

TEST(SeenFloor, TheMapOccludesTheUpwardBeams) {
  // Campus seed 1, 53.9 s: poses at 5.5-7.2 m under a tree crown claimed its unseen side up
  // to 15 m (the upward beams passed through the crown) and the robot, descending beside it
  // from 12.8 m, hit it. A crown (a box, z in [4, 7]) over x in [3, 6] and a sensor at 2 m:
  // the beams pass a cell under its bottom (3.9 m) and, beyond it, rise from its far edge.
  TestGrid g(Vec3(-20, -20, 0), Vec3(20, 20, 10), 0.1);
  g.addBox(Vec3(3.0, -2, 4.0), Vec3(5.95, 2, 6.95));
  core::SeenFloor cone{core::SeenFloorConfig{}}, occ{core::SeenFloorConfig{}};
  const Vec3 q(0.05, 0.05, 2.0);
  cone.addSensorPose(q);
  occ.addSensorPose(q, &g);
  EXPECT_GT(cone.topAt(3.2, 0.25), 5.5f);   // the bare beams: 2 + 1.28 * 2.95
  EXPECT_LT(occ.topAt(3.2, 0.25), 3.9f);    // under the crown's bottom, a cell below it
  EXPECT_GT(occ.topAt(3.2, 0.25), 3.0f);
  EXPECT_LT(occ.topAt(5.7, 0.25), 3.9f);
  const float behind = occ.topAt(8.2, 0.25);  // beyond: the beam under the far edge, 2 + 1.9 * 8.2 / 6
  EXPECT_LT(behind, 4.7f);
  EXPECT_GT(behind, 4.0f);
  EXPECT_GT(cone.topAt(8.2, 0.25), 10.0f);
  EXPECT_NEAR(occ.floorAt(8.2, 0.25), cone.floorAt(8.2, 0.25), 0.02);  // the floor is not the crown's business
  EXPECT_TRUE(cone.allows(Vec3(8.25, 0.25, 6.0)));
  EXPECT_FALSE(occ.allows(Vec3(8.25, 0.25, 6.0)));  // beside the crown's far side: never in view
  EXPECT_TRUE(occ.allows(Vec3(8.25, 0.25, 3.5)));
  EXPECT_NEAR(occ.topAt(-8.2, 0.25), cone.topAt(-8.2, 0.25), 0.12);  // the other side is open
  // A ceiling from a cell over the sensor's cell (its bottom 2.1 m): only the beams at or
  // below the horizontal pass a cell under it, so beyond its edge the span tops out at 2 m.
  TestGrid low(Vec3(-20, -20, 0), Vec3(20, 20, 10), 0.1);
  low.addBox(Vec3(1.0, -20, 2.1), Vec3(20, 20, 2.5));
  core::SeenFloor under{core::SeenFloorConfig{}};
  under.addSensorPose(q, &low);
  EXPECT_NEAR(under.topAt(4.2, 0.25), 2.0f, 1e-4);
  EXPECT_NEAR(under.floorAt(4.2, 0.25), cone.floorAt(4.2, 0.25), 0.02);
  EXPECT_GT(under.topAt(-4.2, 0.25), 6.0f);
}

TEST(SeenFloor, TheBodyMustNotReachIntoAWallsColumn) {
  // Campus seed 1, 31.7 s: the robot descended beside a building, its centre's column swept
  // to the ground, the wall's column (0.3 m away) never swept below the roof; the body hit
  // the wall. A wall taller than the sensor from x = 3.15: the ray ends at its face, so its
  // column [3.0, 3.5) is never claimed, while the column [2.5, 3.0) beside it is the cone.
  TestGrid g(Vec3(-10, -10, 0), Vec3(10, 10, 4), 0.1);
  g.addBox(Vec3(-10, -10, 0.0), Vec3(10, 10, 0.05));
  g.addBox(Vec3(3.15, -5, 0.0), Vec3(4.0, 5, 3.5));
  core::SeenFloor f{core::SeenFloorConfig{}};
  f.addSensorPose(Vec3(0.2, 0.2, 2.5), &g);
  ASSERT_TRUE(std::isinf(f.floorAt(3.2, 0.25)));
  ASSERT_LT(f.floorAt(2.9, 0.25), 2.25f);
  EXPECT_FALSE(f.allows(Vec3(2.9, 0.25, 2.6)));  // its column allows it, but the body reaches x = 3.2: into the wall
  EXPECT_TRUE(f.allows(Vec3(2.69, 0.25, 2.6)));  // the disc ends before the wall's column
  EXPECT_FALSE(f.allows(Vec3(2.69, 0.25, 2.5)));  // ... and 0.3 above the touched floors
}

TEST(SeenFloor, AClaimHoldsOnlyUpToTheHighestBeam) {
  // Campus seed 1, 330 s: a pose at 1.1 m under a tree crown claimed the crown's columns down
  // to 0.75 m; at 8 m those columns had never been in view (the highest beam, +52 deg, reaches
  // 4.8 m 2.9 m away) and the robot descended onto the crown's shoulder at 8.1 m.
  core::SeenFloor f{core::SeenFloorConfig{}};
  f.addSensorPose(Vec3(0.1, 0.1, 1.0));
  const double up = std::tan(52.0 * M_PI / 180.0);
  EXPECT_NEAR(f.topAt(3.2, 0.2), 1.0 + up * 2.9, 1e-5);  // nearest point (3, 0.1)
  EXPECT_TRUE(f.allows(Vec3(3.25, 0.25, 3.0)));
  EXPECT_FALSE(f.allows(Vec3(3.25, 0.25, 8.3)));  // above the span: never in view
  EXPECT_TRUE(f.allows(Vec3(0.1, 0.1, 1.55)));    // on the spot: up to the body's top
  EXPECT_FALSE(f.allows(Vec3(0.1, 0.1, 1.65)));
  // A pose at 9 m: its span over those columns lies above the first: it replaces it.
  f.addSensorPose(Vec3(0.1, 0.1, 9.0));
  EXPECT_NEAR(f.floorAt(3.2, 0.2), 9.0 - std::tan(7.0 * M_PI / 180.0) * 2.9, 1e-5);
  EXPECT_FALSE(f.allows(Vec3(3.25, 0.25, 3.0)));
  EXPECT_FALSE(f.allows(Vec3(3.25, 0.25, 8.3)));
  EXPECT_TRUE(f.allows(Vec3(3.25, 0.25, 9.2)));
  // A pose in between whose span overlaps: the union.
  f.addSensorPose(Vec3(0.1, 0.1, 5.0));
  EXPECT_NEAR(f.floorAt(3.2, 0.2), 5.0 - std::tan(7.0 * M_PI / 180.0) * 2.9, 1e-5);
  EXPECT_NEAR(f.topAt(3.2, 0.2), 9.0 + up * 2.9, 1e-5);
  core::SeenFloorConfig bad;
  bad.max_elevation_deg = 0.0;
  EXPECT_THROW(core::SeenFloor{bad}, std::invalid_argument);
}

TEST(SeenFloor, AddPoseSweepsTheBeamsLateAndTheBodyAtOnce) {
  core::SeenFloor f{core::SeenFloorConfig{}};  // sweep_delay_s 1
  f.addPose(0, Vec3(0.2, 0.2, 2.5));
  EXPECT_FLOAT_EQ(f.floorAt(0.1, 0.3), 2.2f);        // the body at once
  EXPECT_TRUE(std::isinf(f.floorAt(5.2, 0.2)));       // the beams not yet
  f.addPose(core::fromSec(0.5), Vec3(0.2, 0.2, 2.5));
  EXPECT_TRUE(std::isinf(f.floorAt(5.2, 0.2)));
  EXPECT_EQ(f.pendingPoses(), 2u);
  f.addPose(core::fromSec(1.0), Vec3(0.2, 0.2, 2.5));  // the first pose is 1 s old now
  EXPECT_NEAR(f.floorAt(5.2, 0.2), 2.5 - std::tan(7.0 * M_PI / 180.0) * 4.8, 1e-5);
  EXPECT_EQ(f.pendingPoses(), 2u);
  f.addPose(core::fromSec(0.2), Vec3(0.2, 0.2, 2.5));  // a restarted clock: the waiting poses are dropped
  EXPECT_EQ(f.pendingPoses(), 1u);
  EXPECT_THROW(f.addPose(0, Vec3(std::nan(""), 0, 1)), std::invalid_argument);
  core::SeenFloorConfig bad;
  bad.sweep_delay_s = -1.0;
  EXPECT_THROW(core::SeenFloor{bad}, std::invalid_argument);
}

TEST(SeenFloor, ForgetsTheColumnsTheMapWindowLeft) {
  core::SeenFloorConfig cfg;
  cfg.enabled = true;
  core::SeenFloor f(cfg);
  f.addSensorPose(Vec3(0.2, -0.3, 2.0));
  f.addSensorPose(Vec3(-20.0, 5.0, 2.0));   // a pose far away, swept long ago
  const std::size_t tiles_before = f.tiles();
  const float inside = f.floorAt(3.1, 2.2), edge = f.floorAt(-4.9, 0.0);
  ASSERT_TRUE(std::isfinite(inside));
  ASSERT_TRUE(std::isfinite(edge));
  ASSERT_TRUE(std::isfinite(f.floorAt(-20.0, 5.0)));
  core::Aabb window;
  window.extend(Vec3(-5.05, -10.0, -2.0));   // x from -5.05: the column [-5.5, -5.0) is only partly inside
  window.extend(Vec3(10.0, 10.0, 6.0));
  f.forgetOutside(window);
  EXPECT_EQ(f.floorAt(3.1, 2.2), inside);                        // inside: unchanged
  EXPECT_EQ(f.floorAt(-4.9, 0.0), edge);                         // column [-5.0, -4.5): inside
  EXPECT_TRUE(std::isinf(f.floorAt(-5.2, 0.0)));                 // column [-5.5, -5.0): partly outside
  EXPECT_TRUE(std::isinf(f.floorAt(10.2, 0.0)));                 // outside
  EXPECT_TRUE(std::isinf(f.floorAt(-20.0, 5.0)));                // the far area is forgotten ...
  EXPECT_LT(f.tiles(), tiles_before);                            // ... and its tiles freed
  EXPECT_FALSE(f.allows(Vec3(-20.0, 5.0, 0.5)));
  f.forgetOutside(core::Aabb{});                                 // an empty window forgets everything
  EXPECT_EQ(f.tiles(), 0u);
}

TEST(SeenFloor, RejectsBadConfigAndNonFinitePoses) {
  core::SeenFloorConfig c;
  c.column_m = 0.0;
  try {
    core::SeenFloor bad(c);
    FAIL() << "column_m = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("column_m"), std::string::npos) << e.what();
  }
  c = {};
  c.min_elevation_deg = 5.0;
  EXPECT_THROW(core::SeenFloor{c}, std::invalid_argument);
  core::SeenFloor f{core::SeenFloorConfig{}};
  EXPECT_THROW(f.addSensorPose(Vec3(0, std::nan(""), 1)), std::invalid_argument);
  EXPECT_EQ(f.tiles(), 0u);
}

TEST(FlightEnvelopeQuery, SpaceBelowTheSeenFloorIsInflatedButVisible) {
  TestGrid g = openGrid();
  core::SeenFloor f{core::SeenFloorConfig{}};
  f.addSensorPose(Vec3(0, 0, 2.5));
  const core::FlightEnvelopeQuery env(g, -1e4, 1e4, &f);
  EXPECT_FALSE(env.isInflated(Vec3(0, 0, 2.5)));
  EXPECT_TRUE(env.isInflated(Vec3(1, 0, 1.5)));    // 1 m under the robot: never in the FoV
  // 10 m away the body's disc touches the column [9.5, 10), the cone 1.33 m there.
  EXPECT_FALSE(env.isInflated(Vec3(10, 0, 1.65)));  // 0.32 above
  EXPECT_TRUE(env.isInflated(Vec3(10, 0, 1.6)));    // 0.27 above: the body's bottom in unswept space
  EXPECT_FALSE(env.isOccupied(Vec3(1, 0, 1.5)));
  EXPECT_TRUE(env.lineFree(Vec3(0, 0, 2.5), Vec3(1, 0, 1.5), false));
  EXPECT_FALSE(env.lineFree(Vec3(0, 0, 2.5), Vec3(1, 0, 1.5), true));
  // A segment whose ends are both allowed but which dips under the floor in between.
  EXPECT_FALSE(env.lineFree(Vec3(10, 0, 1.5), Vec3(-10, 0, 1.5), true));
  // Level through the pose's neighbourhood: only 0.3 m above (the columns beside the pose
  // were seen from 0.5 m away, their floor is just under 2.5 m).
  EXPECT_FALSE(env.lineFree(Vec3(10, 0, 2.5), Vec3(-10, 0, 2.5), true));
  EXPECT_TRUE(env.lineFree(Vec3(10, 0, 2.8), Vec3(-10, 0, 2.8), true));
}

TEST(FlightEnvelopeQuery, BoxQueryAgreesWithTheLatticeDefault) {
  // The envelope's box test checks the band at the box's bottom and top and the seen floor
  // over the union of the lattice points' discs (SeenFloor::allowsBox), then the base map's
  // box test; the interface's default asks isInflated (band, floor, map) at every lattice point.
  TestGrid g = openGrid();
  for (int i = -8; i <= 8; ++i) g.setOccupied(Vec3(1.0, 0.1 * i, 1.2));
  g.inflate(0.3);
  core::SeenFloor f{core::SeenFloorConfig{}};
  f.addSensorPose(Vec3(0, 0, 2.5));
  f.addSensorPose(Vec3(4, 1, 1.6));
  const core::FlightEnvelopeQuery env(g, 0.5, 3.5, &f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> px(-3.0, 7.0), py(-3.0, 3.0), pz(0.2, 3.8), ext(0.0, 1.2);
  int free = 0, blocked = 0;
  for (int n = 0; n < 4000; ++n) {
    core::Aabb b;
    b.min = Vec3(px(rng), py(rng), pz(rng));
    b.max = b.min + Vec3(ext(rng), ext(rng), ext(rng));
    const bool want = env.core::OccupancyQuery::boxFree(b);
    ASSERT_EQ(env.boxFree(b), want) << b.min.transpose() << " / " << b.max.transpose();
    (want ? free : blocked)++;
    bool every = true;  // allowsBox = allows at every lattice point
    const core::BoxLattice l(b, 0.1);
    for (int i = 0; i <= l.n[0] && every; ++i)
      for (int j = 0; j <= l.n[1] && every; ++j)
        for (int k = 0; k <= l.n[2] && every; ++k) every = f.allows(Vec3(l.at(0, i), l.at(1, j), l.at(2, k)));
    ASSERT_EQ(f.allowsBox(b, 0.1), every) << b.min.transpose() << " / " << b.max.transpose();
  }
  EXPECT_GT(free, 200);
  EXPECT_GT(blocked, 200);
}

TEST(LocalPlanner, DescendsOnlyIntoSpaceTheFovHasSwept) {
  // A goal 1.5 m below and 3 m ahead. Swept only from the start, the goal column's floor is
  // 2.13 m: the local goal moves back toward the start to allowed space and the trajectory
  // stays above the floor. Once a pose 12 m beyond has swept the area lower, the goal is
  // reached.
  TestGrid g = openGrid();
  core::SeenFloor f{core::SeenFloorConfig{}};
  f.addSensorPose(Vec3(0, 0, 2.5));
  const core::FlightEnvelopeQuery env(g, -1e4, 1e4, &f);
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 2.5);
  const std::vector<Vec3> ref{Vec3(0, 0, 2.5), Vec3(3, 0, 1.0)};
  const auto r = lp.plan(s, ref, 0.0, env, 0);
  EXPECT_FALSE(denseCheck(r.trajectory, env).collision);
  for (double t = 0; t <= r.trajectory.duration(); t += 0.01) {
    const Vec3 p = r.trajectory.evaluateLocal(t).position;
    EXPECT_GE(p.z() - 0.3, static_cast<double>(f.floorAt(p.x(), p.y())) - 1e-6) << "t " << t;
  }
  EXPECT_GT(r.trajectory.evaluateLocal(r.trajectory.duration()).position.z(), 1.9);
  // Without the seen floor the same plan descends to the goal (what the envelope changes).
  const auto blind = lp.plan(s, ref, 0.0, g, 0);
  ASSERT_TRUE(blind.success);
  EXPECT_NEAR(blind.trajectory.evaluateLocal(blind.trajectory.duration()).position.z(), 1.0, 1e-3);
  f.addSensorPose(Vec3(15, 0, 2.0));  // 12 m beyond the goal: its cone reaches 0.59 m there
  ASSERT_LE(f.floorAt(3, 0), 0.7f);
  const auto ok = lp.plan(s, ref, 0.0, env, 0);
  ASSERT_TRUE(ok.success) << ok.stats.detail;
  EXPECT_NEAR(ok.trajectory.evaluateLocal(ok.trajectory.duration()).position.z(), 1.0, 1e-3);
  EXPECT_FALSE(denseCheck(ok.trajectory, env).collision);
}

namespace {
// Closest approach of a trajectory to p (10 ms samples): distance and speed there.
std::pair<double, double> closestApproach(const core::Trajectory& t, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity(), speed = 0.0;
  for (double s = 0.0; s <= t.duration(); s += 0.01) {
    const auto st = t.evaluateLocal(s);
    const double d = (st.position - p).norm();
    if (d < best) { best = d; speed = st.velocity.norm(); }
  }
  return {best, speed};
}
}  // namespace

// A via on the reference before the local goal is a waypoint: the trajectory passes through
// it at speed and goes on; without it the guide path cuts straight to the local goal.
TEST(LocalPlanner, PassesThroughTheViaAtSpeedOnItsWayToTheLocalGoal) {
  TestGrid g = openGrid();
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  s.velocity_w = Vec3(2, 0, 0);
  const Vec3 via(5, 2, 1);
  const std::vector<Vec3> ref{s.position_w, via, Vec3(10, 0, 1)};
  const auto with = lp.plan(s, ref, 0.0, g, 0, nullptr, &via);
  ASSERT_TRUE(with.success) << with.stats.detail;
  const auto [d_with, v_with] = closestApproach(with.trajectory, via);
  EXPECT_LT(d_with, 0.05) << "the via is a waypoint";
  EXPECT_GT(v_with, 1.5) << "passed at speed, not stopped at";
  EXPECT_LT((with.trajectory.evaluateLocal(with.trajectory.duration()).position - Vec3(10, 0, 1)).norm(), 0.05);
  EXPECT_FALSE(denseCheck(with.trajectory, g).collision);
  const auto without = lp.plan(s, ref, 0.0, g, 0);
  ASSERT_TRUE(without.success);
  EXPECT_GT(closestApproach(without.trajectory, via).first, 0.5) << "A* alone cuts the corner";
}

// A via inside the inflated layer ends the trajectory short of it, at rest; a via beyond the
// horizon leaves the plan as without it; a non-finite via is an error.
TEST(LocalPlanner, AnUnusableViaEndsThePlanThereOrIsIgnored) {
  TestGrid g(Vec3(-20, -20, -2), Vec3(20, 20, 6), 0.1);
  g.addBox(Vec3(4.9, 1.9, 0.0), Vec3(5.1, 2.1, 3.0));  // a pole on the via
  g.inflate(0.3);
  g.setWindow(Vec3(0, 0, 1), Vec3(15, 15, 3));
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  const Vec3 via(5, 2, 1);
  const auto r = lp.plan(s, {s.position_w, via, Vec3(10, 0, 1)}, 0.0, g, 0, nullptr, &via);
  ASSERT_TRUE(r.success) << r.stats.detail;
  const auto end = r.trajectory.evaluateLocal(r.trajectory.duration());
  EXPECT_LT((end.position - via).norm(), 1.0) << "stops at the via's edge of the layer";
  EXPECT_LT(end.velocity.norm(), 1e-6);
  EXPECT_FALSE(denseCheck(r.trajectory, g).collision);

  TestGrid open = openGrid();
  const Vec3 far(0, 30, 1);
  const std::vector<Vec3> ref{s.position_w, Vec3(9, 0, 1), far};
  const auto a = lp.plan(s, ref, 0.0, open, 0, nullptr, &far), b = lp.plan(s, ref, 0.0, open, 0);
  ASSERT_TRUE(a.success && b.success);
  EXPECT_NEAR(a.trajectory.duration(), b.trajectory.duration(), 1e-9) << "a via past the horizon changes nothing";
  const Vec3 bad(std::nan(""), 0, 1);
  EXPECT_THROW(lp.plan(s, ref, 0.0, open, 0, nullptr, &bad), std::invalid_argument);
}

namespace {
core::Aabb box(const Vec3& lo, const Vec3& hi) { return core::Aabb{lo, hi}; }
}  // namespace

TEST(LocalPlanner, AGoalWalkedBackToTheStartIsNoProgressNotASuccessfulHold) {
  // The goal lies inside a block that starts just ahead of the robot: walking the local goal
  // back toward the start finds no free cell before the start itself.
  TestGrid g = openGrid();
  g.addBox(Vec3(0.55, -2, 0), Vec3(6, 2, 3));
  g.inflate(0.3);
  g.setWindow(Vec3(0, 0, 1), Vec3(15, 15, 3));
  LocalPlanner lp;
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  ASSERT_FALSE(g.isInflated(s.position_w));
  const LocalPlanResult r = lp.plan(s, {s.position_w, Vec3(3.03, 0, 1)}, 0.0, g, 0);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.stats.failure, LocalFailure::kNoGuidePath) << r.stats.detail;
  EXPECT_LT(denseCheck(r.trajectory, g).vmax, 1e-9);  // it holds where it is
  // At the goal itself the hold is a success.
  const LocalPlanResult at = lp.plan(s, {s.position_w, s.position_w + Vec3(0.01, 0, 0)}, 0.0, g, 0);
  EXPECT_TRUE(at.success) << at.stats.detail;
}

TEST(CorridorOpt, GradientMatchesFiniteDifferences) {
  // An L through two boxes, fast start: box, speed and acceleration penalties are all active.
  const std::vector<core::Aabb> boxes{box(Vec3(-0.5, -0.5, 0.5), Vec3(4.5, 0.5, 1.5)),
                                      box(Vec3(3.5, -0.5, 0.5), Vec3(4.5, 5.0, 1.5)),
                                      box(Vec3(3.0, 3.0, 0.5), Vec3(4.5, 6.0, 1.5))};
  std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(4.2, 0.3, 1.1), Vec3(4.0, 3.5, 0.9), Vec3(3.8, 5.5, 1.0)};
  std::vector<double> T{0.9, 0.8, 0.6};
  const Vec3 v0(4.8, 0.5, 0), a0(0, 2, 0);
  CorridorOptConfig cfg;
  cfg.penalty_weight = 1e3;
  std::vector<Vec3> gw, gw2;
  std::vector<double> gT, gT2;
  const double J = corridorCost(boxes, w, T, v0, a0, cfg, gw, gT);
  ASSERT_TRUE(std::isfinite(J));
  const double h = 1e-6;
  for (std::size_t m = 1; m + 1 < w.size(); ++m)
    for (int ax = 0; ax < 3; ++ax) {
      auto wp = w, wm = w;
      wp[m][ax] += h;
      wm[m][ax] -= h;
      const double fd = (corridorCost(boxes, wp, T, v0, a0, cfg, gw2, gT2) - corridorCost(boxes, wm, T, v0, a0, cfg, gw2, gT2)) / (2 * h);
      EXPECT_NEAR(gw[m][ax], fd, 1e-4 * std::max(1.0, std::abs(fd))) << "waypoint " << m << " axis " << ax;
    }
  for (std::size_t i = 0; i < T.size(); ++i) {
    auto Tp = T, Tm = T;
    Tp[i] += h;
    Tm[i] -= h;
    const double fd = (corridorCost(boxes, w, Tp, v0, a0, cfg, gw2, gT2) - corridorCost(boxes, w, Tm, v0, a0, cfg, gw2, gT2)) / (2 * h);
    EXPECT_NEAR(gT[i], fd, 1e-4 * std::max(1.0, std::abs(fd))) << "duration " << i;
  }
  EXPECT_THROW(corridorCost(boxes, w, {1.0}, v0, a0, cfg, gw, gT), std::invalid_argument);
}

TEST(CorridorOpt, FreeWaypointsCutTheCornerFasterThanFixedOnes) {
  // Around a wall: the fixed-waypoint refinement and the optimiser plan the same problem.
  TestGrid g(Vec3(-10, -10, -2), Vec3(20, 20, 6), 0.1);
  for (double x = -1.0; x <= 5.0; x += 0.1)
    for (double z = -2.0; z <= 6.0; z += 0.1) g.setOccupied(Vec3(x, 2.0, z));
  g.inflate(0.3);
  g.setWindow(Vec3(2, 2, 1), Vec3(15, 15, 3));
  PlanStart s;
  s.position_w = Vec3(0, 0, 1);
  s.velocity_w = Vec3(2, 0, 0);
  const std::vector<Vec3> ref{s.position_w, Vec3(7, 0, 1), Vec3(7, 5, 1), Vec3(1, 5, 1)};
  LocalPlannerConfig fixed_cfg;
  fixed_cfg.optimize = false;
  const LocalPlanResult fixed = LocalPlanner(fixed_cfg).plan(s, ref, 0.0, g, 0);
  const LocalPlanResult opt = LocalPlanner().plan(s, ref, 0.0, g, 0);
  ASSERT_TRUE(fixed.success) << fixed.stats.detail;
  ASSERT_TRUE(opt.success) << opt.stats.detail;
  EXPECT_FALSE(fixed.stats.optimized);
  EXPECT_TRUE(opt.stats.optimized);
  EXPECT_GT(opt.stats.opt_iterations, 0);
  const DenseResult d = denseCheck(opt.trajectory, g);
  EXPECT_FALSE(d.collision);
  EXPECT_LE(d.vmax, 5.0 * (1 + 1e-3));
  EXPECT_LE(d.amax, 5.0 * (1 + 1e-3));
  const auto end = opt.trajectory.evaluateLocal(opt.trajectory.duration());
  EXPECT_LT((end.position - opt.local_goal_w).norm(), 1e-6);
  EXPECT_LT(end.velocity.norm(), 1e-6);
  std::cout << "fixed " << fixed.trajectory.duration() << " s, optimised " << opt.trajectory.duration() << " s ("
            << opt.stats.opt_iterations << " iterations)\n";
  EXPECT_LT(opt.trajectory.duration(), 0.9 * fixed.trajectory.duration());
}

TEST(CorridorOpt, KeepsFixedWaypointsAndRejectsBadInput) {
  const std::vector<core::Aabb> boxes{box(Vec3(-1, -1, 0), Vec3(3, 1, 2)), box(Vec3(1, -1, 0), Vec3(3, 4, 2))};
  std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(2, 3, 1)};
  std::vector<double> T{1.5, 1.5};
  std::vector<Vec3> w_free = w;
  std::vector<double> T_free = T;
  ASSERT_TRUE(optimizeInCorridor(boxes, w, T, Vec3::Zero(), Vec3::Zero(), {false, true, false}, CorridorOptConfig{}));
  EXPECT_EQ(w[1], Vec3(2, 0, 1));
  ASSERT_TRUE(optimizeInCorridor(boxes, w_free, T_free, Vec3::Zero(), Vec3::Zero(), {false, false, false}, CorridorOptConfig{}));
  EXPECT_GT((w_free[1] - Vec3(2, 0, 1)).norm(), 0.05);  // the corner waypoint moved
  EXPECT_LT(T_free[0] + T_free[1], 3.0);                 // and the flight got shorter
  EXPECT_THROW(optimizeInCorridor(boxes, w, T, Vec3::Zero(), Vec3::Zero(), {false, false}, CorridorOptConfig{}),
               std::invalid_argument);
}

// A ground the map holds only here and there (grazing returns, 2 hits per cell): a cell every
// 1.5 m. From 0.75 m the -7 deg beam would meet the ground 6.1 m out, but where the map has no
// cell the sweep lets it go on under the ground (forest seed 1, 466.9 s: claims at -0.68 m 11 m
// out; the robot then flew into the ground). With floor_at_lowest_surface no claim goes under
// the top of the lowest cell the sweep met (the ground's, 0.1 m); floor_behind_occluders is
// off here, as in the forest scenario.
TEST(SeenFloor, NoClaimUnderTheLowestSurfaceTheSweepMet) {
  TestGrid g(Vec3(-20, -20, -2), Vec3(20, 20, 4), 0.1);
  for (double x = -15.0; x <= 15.0; x += 1.5)
    for (double y = -15.0; y <= 15.0; y += 1.5) g.addBox(Vec3(x, y, 0.0), Vec3(x + 0.05, y + 0.05, 0.05));
  const Vec3 q(0.02, 0.02, 0.75);
  core::SeenFloorConfig c;
  c.floor_behind_occluders = false;
  c.floor_at_lowest_surface = false;
  core::SeenFloor through(c);
  through.addSensorPose(q, &g);
  c.floor_at_lowest_surface = true;
  core::SeenFloor held(c);
  held.addSensorPose(q, &g);
  float lowest_through = std::numeric_limits<float>::infinity(), lowest_held = lowest_through;
  int columns = 0;
  for (double x = -12.5; x <= 12.5; x += 0.5)
    for (double y = -12.5; y <= 12.5; y += 0.5) {
      const float a = through.floorAt(x + 0.25, y + 0.25), b = held.floorAt(x + 0.25, y + 0.25);
      if (!std::isfinite(a)) continue;
      ASSERT_TRUE(std::isfinite(b)) << "the same columns are claimed: " << x << " " << y;
      lowest_through = std::min(lowest_through, a);
      lowest_held = std::min(lowest_held, b);
      EXPECT_GE(b, std::min(a, 0.75f) - 1e-6f) << "it only raises the claims";
      ++columns;
    }
  EXPECT_GT(columns, 1000);
  EXPECT_LT(lowest_through, -0.3f) << "the beams went on under the ground where the map had no cell";
  EXPECT_GE(lowest_held, 0.1f - 1e-5f) << "no claim under the ground's top";
  // A wall at the sensor's height ends its rays: it is no surface under the sensor (the
  // claims beside it stay the cone's, SeenFloor.TheBodyMustNotReachIntoAWallsColumn).
}
