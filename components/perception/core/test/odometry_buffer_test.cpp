#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "slider/perception/odometry_buffer.h"

namespace slider::perception {
namespace {

constexpr core::TimeNs kMs = 1'000'000;

// Constant-velocity translation and constant-rate rotation about a fixed axis: linear
// interpolation and slerp are exact for it.
core::Pose truthAt(core::TimeNs t) {
  const double s = core::toSec(t);
  const core::Vec3 p = core::Vec3(1.0, -2.0, 0.5) + s * core::Vec3(1.5, 0.7, -0.2);
  const core::Quat q0(Eigen::AngleAxisd(0.3, core::Vec3(1, 2, 3).normalized()));
  const core::Quat q = q0 * core::Quat(Eigen::AngleAxisd(0.8 * s, core::Vec3(0.2, -0.3, 1.0).normalized()));
  return core::Pose{p, q.normalized()};
}

TEST(OdometryBufferConfig, Validation) {
  EXPECT_NO_THROW(OdometryBufferConfig{}.validate());
  OdometryBufferConfig c;
  c.capacity = 1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.max_gap_ns = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.end_tolerance_ns = -1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  try {
    OdometryBuffer b(OdometryBufferConfig{.capacity = 0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("capacity"), std::string::npos);
  }
}

TEST(OdometryBuffer, EmptyHasNoPose) {
  OdometryBuffer b;
  const PoseLookup r = b.poseAt(0);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, PoseLookupStatus::kEmpty);
  EXPECT_NE(std::string(toString(r.status)).find("no pose for stamp"), std::string::npos);
}

TEST(OdometryBuffer, InterpolationIsExactOnLinearMotion) {
  OdometryBuffer b;
  for (int i = 0; i <= 100; ++i) ASSERT_TRUE(b.insert(i * 10 * kMs, truthAt(i * 10 * kMs)));  // 100 Hz, 1 s
  std::mt19937 rng(3);
  std::uniform_int_distribution<core::TimeNs> t(0, 1000 * kMs);
  for (int i = 0; i < 500; ++i) {
    const core::TimeNs stamp = t(rng);
    const PoseLookup r = b.poseAt(stamp);
    ASSERT_TRUE(r.ok()) << stamp;
    const core::Pose truth = truthAt(stamp);
    EXPECT_LT((r.pose_w.position - truth.position).norm(), 1e-9) << stamp;
    EXPECT_LT(r.pose_w.orientation.angularDistance(truth.orientation), 1e-9) << stamp;
  }
  // Sample stamps return the sample itself.
  const PoseLookup at = b.poseAt(370 * kMs);
  ASSERT_TRUE(at.ok());
  EXPECT_LT((at.pose_w.position - truthAt(370 * kMs).position).norm(), 1e-12);
  // Ends of the span are inside it.
  EXPECT_TRUE(b.poseAt(0).ok());
  EXPECT_TRUE(b.poseAt(1000 * kMs).ok());
}

TEST(OdometryBuffer, HalfwayIsTheMidpointAndSlerp) {
  OdometryBuffer b;
  const core::Pose a{core::Vec3(0, 0, 0), core::Quat::Identity()};
  const core::Pose c{core::Vec3(2, 4, -6), core::Quat(Eigen::AngleAxisd(M_PI / 2, core::Vec3::UnitZ()))};
  b.insert(0, a);
  b.insert(100 * kMs, c);
  const PoseLookup r = b.poseAt(50 * kMs);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.pose_w.position.isApprox(core::Vec3(1, 2, -3), 1e-12));
  EXPECT_NEAR(r.pose_w.yaw(), M_PI / 4, 1e-12);
  const PoseLookup q = b.poseAt(25 * kMs);
  EXPECT_NEAR(q.pose_w.yaw(), M_PI / 8, 1e-12);
}

TEST(OdometryBuffer, OutsideSpanAndGapsHaveNoPose) {
  OdometryBufferConfig cfg;
  cfg.max_gap_ns = 200 * kMs;
  OdometryBuffer b(cfg);
  b.insert(1000 * kMs, truthAt(0));
  b.insert(1100 * kMs, truthAt(0));
  b.insert(1500 * kMs, truthAt(0));  // 400 ms gap
  EXPECT_EQ(b.poseAt(999 * kMs).status, PoseLookupStatus::kBeforeSpan);
  EXPECT_EQ(b.poseAt(1501 * kMs).status, PoseLookupStatus::kAfterSpan);
  EXPECT_EQ(b.poseAt(1300 * kMs).status, PoseLookupStatus::kGap);
  EXPECT_TRUE(b.poseAt(1050 * kMs).ok());
  EXPECT_TRUE(b.poseAt(1500 * kMs).ok());  // a sample stamp after a gap is exact, not interpolated

  cfg.end_tolerance_ns = 20 * kMs;
  OdometryBuffer tol(cfg);
  tol.insert(1000 * kMs, truthAt(0));
  tol.insert(1100 * kMs, truthAt(100 * kMs));
  const PoseLookup late = tol.poseAt(1115 * kMs);
  ASSERT_TRUE(late.ok());
  EXPECT_TRUE(late.pose_w.position.isApprox(truthAt(100 * kMs).position));  // held, not extrapolated
  EXPECT_EQ(tol.poseAt(1121 * kMs).status, PoseLookupStatus::kAfterSpan);
  EXPECT_TRUE(tol.poseAt(985 * kMs).ok());
  EXPECT_EQ(tol.poseAt(979 * kMs).status, PoseLookupStatus::kBeforeSpan);
}

TEST(OdometryBuffer, OutOfOrderDuplicatesInvalidAndCapacity) {
  OdometryBufferConfig cfg;
  cfg.capacity = 5;
  OdometryBuffer b(cfg);
  b.insert(30 * kMs, truthAt(30 * kMs));
  b.insert(10 * kMs, truthAt(10 * kMs));  // out of order: still sorted in
  b.insert(20 * kMs, truthAt(20 * kMs));
  EXPECT_EQ(b.stats().out_of_order, 2u);
  EXPECT_EQ(b.oldestStamp(), 10 * kMs);
  EXPECT_EQ(b.newestStamp(), 30 * kMs);
  const PoseLookup mid = b.poseAt(15 * kMs);
  ASSERT_TRUE(mid.ok());
  EXPECT_LT((mid.pose_w.position - truthAt(15 * kMs).position).norm(), 1e-9);

  core::Pose moved = truthAt(20 * kMs);
  moved.position.x() += 1.0;
  EXPECT_TRUE(b.insert(20 * kMs, moved));  // same stamp: replaced
  EXPECT_EQ(b.stats().replaced, 1u);
  EXPECT_EQ(b.size(), 3u);
  EXPECT_NEAR(b.poseAt(20 * kMs).pose_w.position.x(), moved.position.x(), 1e-12);

  core::Pose bad = truthAt(0);
  bad.position.y() = std::nan("");
  EXPECT_FALSE(b.insert(40 * kMs, bad));
  core::Pose zero_q = truthAt(0);
  zero_q.orientation.coeffs().setZero();
  EXPECT_FALSE(b.insert(41 * kMs, zero_q));
  EXPECT_EQ(b.stats().rejected_invalid, 2u);
  EXPECT_EQ(b.size(), 3u);

  for (int i = 4; i <= 8; ++i) b.insert(i * 10 * kMs, truthAt(i * 10 * kMs));
  EXPECT_EQ(b.size(), 5u);
  EXPECT_EQ(b.stats().dropped_capacity, 3u);
  EXPECT_EQ(b.oldestStamp(), 40 * kMs);
  EXPECT_FALSE(b.insert(5 * kMs, truthAt(0)));  // older than everything in a full buffer
  EXPECT_EQ(b.stats().rejected_too_old, 1u);
  EXPECT_EQ(b.poseAt(35 * kMs).status, PoseLookupStatus::kBeforeSpan);

  // Non-normalised quaternions are normalised on insert.
  OdometryBuffer n;
  core::Pose scaled = truthAt(0);
  scaled.orientation.coeffs() *= 3.0;
  n.insert(0, scaled);
  EXPECT_NEAR(n.poseAt(0).pose_w.orientation.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace slider::perception
