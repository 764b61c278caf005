#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "slider/perception/target_fuser.h"
#include "tag_renderer.h"

namespace slider::perception {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr core::TimeNs kMs = 1'000'000;
const core::PinholeIntrinsics kVga{320.0, 320.0, 319.5, 239.5};

// A detection whose pose puts the tag at `p_w` (identity camera pose makes world = camera).
TagDetection detectionAt(int id, const core::Vec3& p_c, double margin = 80.0) {
  TagDetection d;
  d.id = id;
  d.decision_margin = margin;
  d.pose = TagPose{core::Pose{p_c, core::Quat::Identity()}, 1e-6};
  return d;
}

TEST(TargetFuserConfig, Validation) {
  EXPECT_NO_THROW(TargetFuserConfig{}.validate());
  auto expect_field = [](TargetFuserConfig c, const std::string& field) {
    try {
      c.validate();
      FAIL() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TargetFuserConfig c;
  c.confirm_sightings = 0;
  expect_field(c, "confirm_sightings");
  c = {};
  c.outlier_distance_m = 0.0;
  expect_field(c, "outlier_distance_m");
  c = {};
  c.max_range_m = std::nan("");
  expect_field(c, "max_range_m");
  c = {};
  c.max_hypotheses_per_id = 0;
  expect_field(c, "max_hypotheses_per_id");
  c = {};
  c.family = "";
  expect_field(c, "family");
}

TEST(TargetFuser, ToWorldUsesCameraPoseAndOutwardNormal) {
  // Camera at (1, 2, 3) looking along world +x (forward extrinsic on an identity body).
  const core::Pose world_camera = core::Pose{core::Vec3(1, 2, 3), core::Quat::Identity()} *
                                  testing::forwardCameraExtrinsic();
  TagDetection d = detectionAt(5, core::Vec3(0.0, 0.0, 4.0));  // 4 m ahead, facing the camera
  const auto s = TargetFuser::toWorld(d, 7, world_camera);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->position_w.isApprox(core::Vec3(5, 2, 3), 1e-12));
  EXPECT_TRUE(s->normal_w.isApprox(core::Vec3(-1, 0, 0), 1e-12));  // back towards the camera
  EXPECT_NEAR(s->range_m, 4.0, 1e-12);
  EXPECT_EQ(s->stamp_ns, 7);
  d.pose.reset();
  EXPECT_FALSE(TargetFuser::toWorld(d, 7, world_camera));
}

TEST(TargetFuser, MergesSightingsWithRunningMeanAndSpread) {
  TargetFuserConfig cfg;
  cfg.confirm_sightings = 3;
  TargetFuser f(cfg);
  const core::Vec3 pts[] = {{1.0, 0.0, 4.0}, {1.2, 0.0, 4.0}, {1.1, 0.3, 4.0}, {1.1, -0.3, 4.0}};
  const double margins[] = {50.0, 90.0, 70.0, 60.0};
  for (int i = 0; i < 4; ++i) {
    const FuseStats s = f.addFrame({detectionAt(8, pts[i], margins[i])}, (i + 1) * 100 * kMs, core::Pose{});
    EXPECT_EQ(s.fused, 1u);
    EXPECT_EQ(s.newly_confirmed, i == 2 ? 1u : 0u) << i;
    EXPECT_EQ(f.confirmedTargets(0, 0).targets.size(), i >= 2 ? 1u : 0u) << i;
  }
  const core::TargetList list = f.confirmedTargets(123, 9);
  EXPECT_EQ(list.stamp_ns, 123);
  EXPECT_EQ(list.seq, 9u);
  ASSERT_EQ(list.targets.size(), 1u);
  const core::TargetDetection& t = list.targets[0];
  EXPECT_EQ(t.tag_id, 8);
  EXPECT_EQ(t.family, "tag36h11");
  EXPECT_EQ(t.sightings, 4u);
  const core::Vec3 mean(1.1, 0.0, 4.0);
  EXPECT_TRUE(t.position_w.isApprox(mean, 1e-12));
  double ss = 0.0;
  for (const auto& p : pts) ss += (p - mean).squaredNorm();
  EXPECT_NEAR(t.spread_m, std::sqrt(ss / 4.0), 1e-12);
  EXPECT_EQ(t.first_seen_ns, 100 * kMs);
  EXPECT_EQ(t.last_seen_ns, 400 * kMs);
  EXPECT_DOUBLE_EQ(t.best_margin, 90.0);
  EXPECT_TRUE(t.normal_w.isApprox(core::Vec3(0, 0, -1), 1e-12));
  EXPECT_EQ(f.totals().fused, 4u);
}

TEST(TargetFuser, ConfirmedAfterKSightingsAndSeparateIds) {
  TargetFuser f;  // K = 2
  f.addFrame({detectionAt(1, {0, 0, 3}), detectionAt(2, {1, 0, 3})}, 1, core::Pose{});
  EXPECT_EQ(f.confirmedCount(), 0u);
  EXPECT_EQ(f.tracks().size(), 2u);
  EXPECT_FALSE(f.tracks()[0].confirmed);
  f.addFrame({detectionAt(2, {1.05, 0, 3})}, 2, core::Pose{});
  const auto list = f.confirmedTargets(0, 0);
  ASSERT_EQ(list.targets.size(), 1u);
  EXPECT_EQ(list.targets[0].tag_id, 2);
  f.addFrame({detectionAt(1, {0, 0.02, 3})}, 3, core::Pose{});
  ASSERT_EQ(f.confirmedTargets(0, 0).targets.size(), 2u);
  EXPECT_EQ(f.confirmedTargets(0, 0).targets[0].tag_id, 1);  // sorted by id
}

TEST(TargetFuser, RejectsAndCountsFarOutliers) {
  TargetFuser f;
  for (int i = 0; i < 3; ++i) f.addFrame({detectionAt(4, {2.0, 0.0, 4.0 + 0.01 * i})}, i, core::Pose{});
  const FuseStats s = f.addFrame({detectionAt(4, {6.0, 0.0, 4.0})}, 10, core::Pose{});  // 4 m off
  EXPECT_EQ(s.outliers, 1u);
  EXPECT_EQ(s.fused, 0u);
  const auto tracks = f.tracks();
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].outliers, 1u);
  EXPECT_EQ(tracks[0].target.sightings, 3u);
  EXPECT_NEAR(tracks[0].target.position_w.x(), 2.0, 1e-12);  // mean untouched
  EXPECT_EQ(tracks[0].target.last_seen_ns, 2);
  EXPECT_EQ(f.totals().outliers, 1u);
}

TEST(TargetFuser, AWrongFirstSightingIsOutvoted) {
  TargetFuser f;
  f.addFrame({detectionAt(6, {5.0, 0.0, 1.0})}, 1, core::Pose{});  // bogus first sighting
  for (int i = 0; i < 3; ++i) f.addFrame({detectionAt(6, {0.0, 0.0, 3.0})}, 2 + i, core::Pose{});
  const auto list = f.confirmedTargets(0, 0);
  ASSERT_EQ(list.targets.size(), 1u);
  EXPECT_TRUE(list.targets[0].position_w.isApprox(core::Vec3(0, 0, 3)));
  EXPECT_EQ(list.targets[0].sightings, 3u);
  EXPECT_EQ(list.targets[0].first_seen_ns, 2);
  EXPECT_EQ(f.tracks()[0].outliers, 1u);
  EXPECT_EQ(f.tracks()[0].hypotheses, 2u);
}

TEST(TargetFuser, HypothesisLimitDropsUnmatchedSightings) {
  TargetFuserConfig cfg;
  cfg.max_hypotheses_per_id = 2;
  TargetFuser f(cfg);
  f.addFrame({detectionAt(3, {0, 0, 1})}, 1, core::Pose{});
  f.addFrame({detectionAt(3, {0, 0, 1})}, 2, core::Pose{});
  f.addFrame({detectionAt(3, {0, 3, 1})}, 3, core::Pose{});
  const FuseStats s = f.addFrame({detectionAt(3, {0, 6, 1})}, 4, core::Pose{});
  EXPECT_EQ(s.outliers, 1u);
  EXPECT_EQ(f.tracks()[0].hypotheses, 2u);
  EXPECT_EQ(f.tracks()[0].outliers, 2u);
}

TEST(TargetFuser, DropsAndCountsUnusableDetections) {
  TargetFuser f;
  TagDetection no_pose;
  no_pose.id = 1;
  TagDetection far = detectionAt(2, {0, 0, 20.0});
  TagDetection nan_pose = detectionAt(3, {0, std::nan(""), 2.0});
  TagDetection neg = detectionAt(-1, {0, 0, 2.0});
  const FuseStats s = f.addFrame({no_pose, far, nan_pose, neg, detectionAt(4, {0, 0, 2})}, 1, core::Pose{});
  EXPECT_EQ(s.detections, 5u);
  EXPECT_EQ(s.no_tag_pose, 1u);
  EXPECT_EQ(s.out_of_range, 1u);
  EXPECT_EQ(s.invalid, 2u);
  EXPECT_EQ(s.fused, 1u);
  core::Pose bad_camera;
  bad_camera.position.x() = std::nan("");
  EXPECT_EQ(f.addFrame({detectionAt(4, {0, 0, 2})}, 2, bad_camera).invalid, 1u);
  EXPECT_EQ(f.tracks().size(), 1u);
}

TEST(TargetFuser, NoOdometryForStampDropsTheFrame) {
  TargetFuser f;
  OdometryBuffer odom;
  FuseStats s = f.addFrame({detectionAt(1, {0, 0, 2})}, 5, core::Pose{}, odom);
  EXPECT_EQ(s.no_odometry, 1u);
  EXPECT_EQ(s.odometry_status, PoseLookupStatus::kEmpty);
  odom.insert(100, core::Pose{});
  odom.insert(200, core::Pose{});
  s = f.addFrame({detectionAt(1, {0, 0, 2})}, 300, core::Pose{}, odom);
  EXPECT_EQ(s.odometry_status, PoseLookupStatus::kAfterSpan);
  EXPECT_EQ(s.no_odometry, 1u);
  s = f.addFrame({detectionAt(1, {0, 0, 2})}, 150, core::Pose{}, odom);
  EXPECT_EQ(s.fused, 1u);
  EXPECT_TRUE(f.tracks().size() == 1u);
  EXPECT_EQ(f.totals().no_odometry, 2u);
}

// The whole path: render -> detect -> odometry at the stamp -> fuse, with a moving,
// yawed vehicle and a camera offset from the body origin.
TEST(PerceptionPipeline, WorldPositionWithinTwentyCentimetresUpToFiveMetres) {
  TagDetector detector;
  TargetFuser fuser;
  OdometryBuffer odom;
  const core::Pose body_camera = testing::forwardCameraExtrinsic(core::Vec3(0.1, 0.0, -0.05));
  // Vehicle: moves along world y at 1 m/s with a yaw rate of 0.1 rad/s; odometry at 50 Hz.
  auto body_at = [](core::TimeNs t) {
    const double s = core::toSec(t);
    return core::Pose{core::Vec3(3.0, -1.0 + s, 1.2), core::Quat(Eigen::AngleAxisd(0.4 + 0.1 * s, core::Vec3::UnitZ()))};
  };
  for (int i = 0; i <= 300; ++i) odom.insert(i * 20 * kMs, body_at(i * 20 * kMs));

  int id = 0;
  double worst = 0.0;
  for (int dist = 1; dist <= 5; ++dist) {
    for (double angle_deg : {0.0, 30.0, 60.0}) {
      const core::TimeNs stamp = (id * 230 + 7) * kMs;  // between odometry samples
      const core::Pose world_camera = body_at(stamp) * body_camera;
      // A tag in front of the camera, turned about its vertical axis, placed in the world.
      const core::Pose camera_tag = testing::tagInFrontOfCamera(dist, angle_deg * kDeg, 0.0, core::Vec3(0.2, 0.1, 0.0));
      const core::Pose world_tag = world_camera * camera_tag;
      testing::TagPlacement tag;
      tag.id = 50 + id;
      tag.camera_tag = camera_tag;
      cv::Mat img = testing::makeBackground(640, 480, testing::Background::kTextured, static_cast<std::uint32_t>(id));
      testing::renderTag(img, kVga, tag);
      testing::addNoise(img, 3.0, static_cast<std::uint32_t>(id + 1000));
      const core::CameraImage frame = testing::toCameraImage(img, kVga, stamp, body_camera, body_at(stamp));

      const DetectionResult det = detector.detect(frame);
      ASSERT_EQ(det.tags.size(), 1u) << dist << " m " << angle_deg << " deg";
      ASSERT_EQ(det.tags[0].id, tag.id);
      const FuseStats s = fuser.addFrame(det.tags, frame.stamp_ns, frame.extrinsic_b, odom);
      ASSERT_EQ(s.fused, 1u);

      const TargetTrack track = fuser.tracks().back();
      ASSERT_EQ(track.target.tag_id, tag.id);
      const double err = (track.target.position_w - world_tag.position).norm();
      worst = std::max(worst, err);
      EXPECT_LE(err, 0.2) << dist << " m " << angle_deg << " deg";
      const core::Vec3 normal_truth = world_tag.orientation * core::Vec3(0, 0, -1);
      EXPECT_LT(std::acos(std::min(1.0, track.target.normal_w.dot(normal_truth))), 10.0 * kDeg)
          << dist << " m " << angle_deg << " deg";
      ++id;
    }
  }
  RecordProperty("worst_world_error_mm", static_cast<int>(worst * 1000.0));
  std::printf("worst world position error over 1-5 m, 0-60 deg: %.1f mm\n", worst * 1000.0);
}

}  // namespace
}  // namespace slider::perception
