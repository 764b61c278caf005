#include <gtest/gtest.h>

#include "slider/sim/vehicle.h"
#include "test_worlds.h"

using namespace slider::sim;
using slider::core::fromSec;
using slider::core::PolyPiece;
using slider::core::Pose;
using slider::core::Trajectory;

namespace {

// Straight line from p0 with velocity v (constant), duration T, starting at t0.
Trajectory line(const Vec3& p0, const Vec3& v, double T, double t0 = 0.0) {
  Trajectory tr;
  tr.start_time_ns = fromSec(t0);
  PolyPiece pc;
  pc.duration_s = T;
  pc.coeffs.col(0) = p0;
  pc.coeffs.col(1) = v;
  tr.pieces.push_back(pc);
  return tr;
}

}  // namespace

TEST(Vehicle, TracksPolynomialExactlyAndHovers) {
  const World w = test::boxWorld(20, 20, 4);
  Vehicle v(VehicleConfig{}, Pose::fromYaw(Vec3(1, 2, 1.5), 0.0));
  // Hover with no trajectory.
  v.advanceTo(fromSec(0.5), w);
  EXPECT_TRUE(v.pose().position.isApprox(Vec3(1, 2, 1.5)));
  EXPECT_TRUE(v.velocity().isZero());
  Trajectory tr;
  tr.start_time_ns = fromSec(1.0);
  PolyPiece a, b;
  a.duration_s = 2.0;
  a.coeffs.col(0) = Vec3(1, 2, 1.5);
  a.coeffs.col(1) = Vec3(0.5, 0, 0);
  a.coeffs.col(2) = Vec3(0.1, 0.2, 0);
  a.coeffs.col(3) = Vec3(0, 0, 0.05);
  a.yaw_coeffs = Eigen::Vector4d(0.0, 0.3, 0.0, 0.0);
  b.duration_s = 1.5;
  b.coeffs.col(0) = Vec3(1 + 1 + 0.4, 2 + 0.8, 1.5 + 0.4);
  b.coeffs.col(1) = Vec3(0.9, 0.8, 0.6);
  b.yaw_coeffs = Eigen::Vector4d(0.6, 0.3, 0, 0);
  tr.pieces = {a, b};
  ASSERT_TRUE(v.setTrajectory(tr));
  // Before the start: still hovering.
  v.advanceTo(fromSec(0.9), w);
  EXPECT_TRUE(v.pose().position.isApprox(Vec3(1, 2, 1.5)));
  for (int k = 100; k <= 500; ++k) {
    const auto t = fromSec(k * 0.01);
    v.advanceTo(t, w);
    const auto s = tr.evaluate(t);
    ASSERT_NEAR((v.pose().position - s.position).norm(), 0.0, 1e-12) << "t=" << k * 0.01;
    ASSERT_NEAR((v.velocity() - s.velocity).norm(), 0.0, 1e-12);
    ASSERT_NEAR(slider::core::wrapAngle(v.pose().yaw() - s.yaw), 0.0, 1e-9);
  }
  // Past the end (t = 4.5 s): holds the end pose with zero velocity.
  const Vec3 end = tr.evaluate(fromSec(4.5)).position;
  EXPECT_TRUE(v.pose().position.isApprox(end, 1e-12));
  EXPECT_TRUE(v.velocity().isZero());
  const auto odo = v.odometry(9);
  EXPECT_EQ(odo.stamp_ns, fromSec(5.0));
  EXPECT_EQ(odo.seq, 9u);
  EXPECT_EQ(v.stats().collisions, 0u);
  EXPECT_EQ(v.stats().velocity_violations, 0u);
  EXPECT_EQ(v.stats().acceleration_violations, 0u);
}

TEST(Vehicle, CountsOneCollisionEventPerEntry) {
  World w = test::boxWorld(20, 20, 4);
  w.grid.fillBox(Vec3(5.0, 0, 0), Vec3(5.3, 20, 4));
  Vehicle v(VehicleConfig{}, Pose::fromYaw(Vec3(2, 10, 1.5), 0.0));
  ASSERT_TRUE(v.setTrajectory(line(Vec3(2, 10, 1.5), Vec3(1, 0, 0), 6.0)));
  bool was_in = false;
  for (int k = 1; k <= 700; ++k) {
    v.advanceTo(fromSec(k * 0.01), w);
    was_in = was_in || v.stats().in_collision;
  }
  EXPECT_TRUE(was_in);
  EXPECT_EQ(v.stats().collisions, 1u) << "one event for one pass through the wall";
  EXPECT_FALSE(v.stats().in_collision);  // out again at x = 8
  EXPECT_NEAR(v.stats().distance_m, 6.0, 1e-9);
  // A large step that jumps over the wall is still caught (swept check).
  Vehicle j(VehicleConfig{}, Pose::fromYaw(Vec3(2, 10, 1.5), 0.0));
  ASSERT_TRUE(j.setTrajectory(line(Vec3(2, 10, 1.5), Vec3(4, 0, 0), 1.5)));
  j.advanceTo(fromSec(1.5), w);
  EXPECT_EQ(j.stats().collisions, 1u);
}

TEST(Vehicle, FlagsLimitViolations) {
  const World w = test::boxWorld(60, 20, 4);
  Vehicle v(VehicleConfig{}, Pose::fromYaw(Vec3(2, 10, 1.5), 0.0));
  ASSERT_TRUE(v.setTrajectory(line(Vec3(2, 10, 1.5), Vec3(8, 0, 0), 3.0)));  // 8 m/s > 5
  for (int k = 1; k <= 400; ++k) v.advanceTo(fromSec(k * 0.01), w);
  EXPECT_EQ(v.stats().velocity_violations, 1u);
  EXPECT_EQ(v.stats().acceleration_violations, 0u);
  EXPECT_NEAR(v.stats().max_speed_mps, 8.0, 1e-9);
  // Acceleration 10 m/s^2 for 0.4 s (reaches 4 m/s: speed stays legal).
  Vehicle a(VehicleConfig{}, Pose::fromYaw(Vec3(2, 10, 1.5), 0.0));
  Trajectory tr = line(Vec3(2, 10, 1.5), Vec3::Zero(), 0.4);
  tr.pieces[0].coeffs.col(2) = Vec3(5, 0, 0);
  ASSERT_TRUE(a.setTrajectory(tr));
  for (int k = 1; k <= 100; ++k) a.advanceTo(fromSec(k * 0.01), w);
  EXPECT_EQ(a.stats().acceleration_violations, 1u);
  EXPECT_EQ(a.stats().velocity_violations, 0u);
  // Within tolerance (5.2 m/s with 5 % slack): no violation.
  Vehicle ok(VehicleConfig{}, Pose::fromYaw(Vec3(2, 10, 1.5), 0.0));
  ASSERT_TRUE(ok.setTrajectory(line(Vec3(2, 10, 1.5), Vec3(5.2, 0, 0), 2.0)));
  for (int k = 1; k <= 200; ++k) ok.advanceTo(fromSec(k * 0.01), w);
  EXPECT_EQ(ok.stats().velocity_violations, 0u);
  // A trajectory starting far away makes the vehicle jump: flagged as a velocity violation.
  Vehicle jump(VehicleConfig{}, Pose::fromYaw(Vec3(2, 10, 1.5), 0.0));
  ASSERT_TRUE(jump.setTrajectory(line(Vec3(20, 10, 1.5), Vec3::Zero(), 1.0)));
  jump.advanceTo(fromSec(0.01), w);
  EXPECT_EQ(jump.stats().velocity_violations, 1u);
}

TEST(Vehicle, RejectsBadTrajectoriesAndConfig) {
  Vehicle v(VehicleConfig{}, Pose::fromYaw(Vec3(2, 10, 1.5), 0.0));
  EXPECT_FALSE(v.setTrajectory(Trajectory{}));
  Trajectory bad = line(Vec3(2, 10, 1.5), Vec3(1, 0, 0), 1.0);
  bad.pieces[0].coeffs(0, 1) = NAN;
  EXPECT_FALSE(v.setTrajectory(bad));
  EXPECT_FALSE(v.hasTrajectory());
  EXPECT_EQ(v.stats().trajectories_rejected, 2u);
  VehicleConfig c;
  c.v_max_mps = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = VehicleConfig{};
  c.robot_radius_m = -1;
  EXPECT_THROW((Vehicle{c, Pose{}}), std::invalid_argument);
}
