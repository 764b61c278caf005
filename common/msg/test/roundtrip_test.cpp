// fromIdl(toIdl(x)) == x for every topic type, with empty and large sequences, through a
// real CDR serialisation (dds_stream) would need a participant; here we check the
// conversion layer itself, and the DDS component test checks the wire.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "slider/msg/convert.h"

namespace slider::msg {
namespace {

template <class Core, class Idl>
Core roundTrip(const Core& in) {
  Arena arena;
  Idl idl{};
  toIdl(in, idl, arena);
  Core out;
  const std::string err = fromIdl(idl, out);
  EXPECT_EQ(err, "");
  return out;
}

core::Pose somePose(double k) {
  return core::Pose{core::Vec3(1.5 * k, -2.0, 0.25), core::Quat(Eigen::AngleAxisd(0.3 * k, core::Vec3(0.2, 0.3, 1).normalized()))};
}

std::vector<float> floats(std::size_t n) {
  std::vector<float> v(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> d(-50, 50);
  for (auto& f : v) f = d(rng);
  return v;
}

TEST(MsgRoundTrip, ClockAndLockstep) {
  core::ClockTick c{123456789, 42, core::ClockMode::kLockstep, 1.0, {{"map/update", 4}, {"odom", 90}}};
  EXPECT_EQ((roundTrip<core::ClockTick, slider_clock_ClockTick>(c)), c);
  core::LockstepAck a{"frontier", 9, {{"map/update", 4}, {"frontier/clusters", 7}}, {}};
  EXPECT_EQ((roundTrip<core::LockstepAck, slider_clock_LockstepAck>(a)), a);
}

TEST(MsgRoundTrip, OdometryPoseIsPreserved) {
  core::Odometry o{55, 3, somePose(1), core::Vec3(1, 2, 3), core::Vec3(0.1, 0.2, 0.3)};
  auto r = roundTrip<core::Odometry, slider_sensor_Odometry>(o);
  EXPECT_EQ(r.stamp_ns, o.stamp_ns);
  EXPECT_TRUE(r.pose_w.position.isApprox(o.pose_w.position));
  EXPECT_TRUE(r.pose_w.orientation.isApprox(o.pose_w.orientation));
  EXPECT_EQ(r.velocity_w, o.velocity_w);
}

TEST(MsgRoundTrip, LidarScanEmptyAndLarge) {
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{200000}}) {
    core::LidarScan s;
    s.stamp_ns = 77;
    s.sensor_pose_w = core::Pose::fromYaw(core::Vec3(1, 2, 3), 0.5);
    s.max_range_m = 13.0f;
    s.xyz_w = floats(3 * n);
    auto r = roundTrip<core::LidarScan, slider_sensor_LidarScan>(s);
    EXPECT_EQ(r.xyz_w, s.xyz_w);
    EXPECT_EQ(r.max_range_m, s.max_range_m);
  }
}

TEST(MsgRoundTrip, CameraImage) {
  core::CameraImage im;
  im.camera_id = 2; im.width = 64; im.height = 48;
  im.intrinsics = {50, 51, 32, 24};
  im.extrinsic_b = core::Pose::fromYaw(core::Vec3(0.1, 0, 0.05), 1.57);
  im.body_pose_w = core::Pose::fromYaw(core::Vec3(3, 4, 1), -0.4);
  im.data.resize(64 * 48);
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>(i * 7);
  auto r = roundTrip<core::CameraImage, slider_sensor_CameraImage>(im);
  EXPECT_EQ(r.data, im.data);
  EXPECT_EQ(r.intrinsics, im.intrinsics);
  EXPECT_EQ(r.width, 64u);
}

TEST(MsgRoundTrip, MapUpdate) {
  core::MapUpdate m;
  m.keyframe = true; m.window_size_i = {301, 301, 81}; m.window_center_i = {-12, 40, 5};
  m.inflation_radius_m = 0.3;
  for (int i = 0; i < 30000; ++i) { m.occupied_added.insert(m.occupied_added.end(), {i, -i, i % 7}); }
  m.occupied_removed = {1, 2, 3};
  EXPECT_EQ((roundTrip<core::MapUpdate, slider_grid_MapUpdate>(m)), m);
  core::MapUpdate empty;
  empty.window_size_i = {3, 3, 3};
  EXPECT_EQ((roundTrip<core::MapUpdate, slider_grid_MapUpdate>(empty)), empty);
}

TEST(MsgRoundTrip, FrontierDelta) {
  core::FrontierClusterDelta d;
  d.version = 5; d.total_clusters = 2; d.removed = {4, 9};
  for (std::uint32_t k = 0; k < 2; ++k) {
    core::FrontierCluster c;
    c.id = 10 + k; c.type = k ? core::FrontierType::kCamera : core::FrontierType::kLidar;
    c.centroid_w = core::Vec3(k, 2, 3); c.normal_w = core::Vec3::UnitY();
    c.voxels_w = floats(3 * 500); c.normals_w = floats(3 * 500);
    c.box_w.extend(core::Vec3(0, 0, 0)); c.box_w.extend(core::Vec3(1, 2, 3));
    d.changed.push_back(c);
  }
  EXPECT_EQ((roundTrip<core::FrontierClusterDelta, slider_frontier_FrontierClusterDelta>(d)), d);
  EXPECT_EQ((roundTrip<core::FrontierClusterDelta, slider_frontier_FrontierClusterDelta>({})), core::FrontierClusterDelta{});
}

TEST(MsgRoundTrip, ViewpointsTopologyPlanning) {
  core::ViewpointClusterSet v;
  v.version = 3; v.frontier_version = 8;
  v.clusters.push_back({1, core::Vec3(1, 2, 3), {5, 6}, {{core::Vec3(1, 1, 1), 0.5, 5, 20}, {core::Vec3(2, 2, 2), -1.0, 6, 3}}});
  v.clusters.push_back({2, core::Vec3(0, 0, 0), {}, {}});
  EXPECT_EQ((roundTrip<core::ViewpointClusterSet, slider_viewpoints_ViewpointClusterSet>(v)), v);

  core::TopoGraph g;
  g.version = 2;
  for (std::uint32_t i = 0; i < 1000; ++i) g.nodes.push_back({i, core::Vec3(i, 0, 1), core::TopoNodeKind::kOdometry});
  for (std::uint32_t i = 0; i + 1 < 1000; ++i) g.edges.push_back({i, i + 1, 1.0});
  EXPECT_EQ((roundTrip<core::TopoGraph, slider_topology_TopoGraph>(g)), g);

  core::Trajectory t;
  t.id = 7; t.start_time_ns = 1000;
  core::PolyPiece p; p.duration_s = 0.5; p.coeffs.setRandom(); p.yaw_coeffs.setRandom();
  t.pieces = {p, p};
  EXPECT_EQ((roundTrip<core::Trajectory, slider_planning_Trajectory>(t)), t);

  core::PlannerStatus s;
  s.state = core::PlannerState::kStuck; s.has_goal = true; s.goal_w = core::Vec3(1, 2, 3); s.tour = {3, 1, 2};
  s.detail = "no corridor";
  EXPECT_EQ((roundTrip<core::PlannerStatus, slider_planning_PlannerStatus>(s)), s);
}

TEST(MsgRoundTrip, TargetsMissionTruthDiag) {
  core::TargetList tl;
  tl.targets.push_back({17, "tag36h11", core::Vec3(1, 2, 3), core::Vec3::UnitX(), 4, 10, 20, 0.05, 80.0});
  EXPECT_EQ((roundTrip<core::TargetList, slider_target_TargetList>(tl)), tl);

  core::MissionCommand mc{5, 0, core::MissionCommandKind::kReturnHome, "operator", "battery"};
  EXPECT_EQ((roundTrip<core::MissionCommand, slider_mission_MissionCommand>(mc)), mc);
  core::MissionStatus ms{5, 0, core::MissionState::kFinished, 1, 2, "no frontier left"};
  EXPECT_EQ((roundTrip<core::MissionStatus, slider_mission_MissionStatus>(ms)), ms);

  core::GroundTruth gt;
  gt.targets.push_back({3, core::Vec3(1, 1, 1), core::Vec3::UnitZ(), true, 99});
  gt.coverage = 0.4; gt.collisions = 1; gt.distance_m = 12.5;
  gt.world_bounds_w.extend(core::Vec3(0, 0, 0)); gt.world_bounds_w.extend(core::Vec3(90, 70, 4));
  EXPECT_EQ((roundTrip<core::GroundTruth, slider_truth_GroundTruth>(gt)), gt);

  core::ComponentStats cs;
  cs.component = "frontier"; cs.host = "drone"; cs.pid = 1234; cs.state = core::ComponentState::kRunning;
  cs.cpu_percent = 12.5; cs.rss_bytes = 1 << 20;
  cs.stages.push_back({"frontier.detect", 10, 1, 2, 3, 4, 5, 0.75});
  cs.memory_bytes.push_back({"frontier.m_obs", 4096});
  cs.counters.push_back({"dropped.lidar/points", 2});
  EXPECT_EQ((roundTrip<core::ComponentStats, slider_diag_ComponentStats>(cs)), cs);
}

// ---- rejection of bad samples -----------------------------------------------------------

TEST(MsgValidation, NaNPoseIsRejectedWithReason) {
  core::Odometry o;
  o.pose_w.position.x() = std::numeric_limits<double>::quiet_NaN();
  Arena arena;
  slider_sensor_Odometry idl{};
  toIdl(o, idl, arena);
  core::Odometry out;
  EXPECT_NE(fromIdl(idl, out).find("pose"), std::string::npos);
}

TEST(MsgValidation, InconsistentOrOverlongSequencesAreRejected) {
  core::LidarScan s;
  s.xyz_w = floats(9);
  Arena arena;
  slider_sensor_LidarScan idl{};
  toIdl(s, idl, arena);
  idl.num_points = 4;  // claims more points than the buffer holds
  core::LidarScan out;
  EXPECT_NE(fromIdl(idl, out), "");
  idl.num_points = slider_sensor_MAX_SCAN_POINTS + 1;
  EXPECT_NE(fromIdl(idl, out).find("exceeds"), std::string::npos);

  core::FrontierClusterDelta d;
  d.changed.resize(1);
  d.changed[0].voxels_w = floats(6);
  d.changed[0].normals_w = floats(3);  // not one normal per voxel
  slider_frontier_FrontierClusterDelta fd{};
  toIdl(d, fd, arena);
  core::FrontierClusterDelta fout;
  EXPECT_NE(fromIdl(fd, fout), "");
}

TEST(MsgValidation, NaNInsideNestedSequenceIsRejected) {
  core::Trajectory t;
  core::PolyPiece p; p.duration_s = 1.0;
  p.coeffs(1, 3) = std::nan("");
  t.pieces = {p};
  Arena arena;
  slider_planning_Trajectory idl{};
  toIdl(t, idl, arena);
  core::Trajectory out;
  EXPECT_NE(fromIdl(idl, out).find("pieces[0]"), std::string::npos);

  core::ComponentStats cs;
  cs.component = "planner";
  cs.stages.push_back({"planner.select", 3, 1, 1, 1, 1, 1, std::nan("")});
  slider_diag_ComponentStats si{};
  toIdl(cs, si, arena);
  core::ComponentStats sout;
  EXPECT_NE(fromIdl(si, sout).find("stages[0]"), std::string::npos) << "a NaN stage CPU time is rejected";
}

TEST(MsgValidation, BadEnumAndEvenWindowRejected) {
  core::MapUpdate m;
  m.window_size_i = {300, 301, 81};
  Arena arena;
  slider_grid_MapUpdate idl{};
  toIdl(m, idl, arena);
  core::MapUpdate out;
  EXPECT_NE(fromIdl(idl, out).find("odd"), std::string::npos);

  core::MissionCommand c;
  slider_mission_MissionCommand ci{};
  toIdl(c, ci, arena);
  ci.command = 99;
  core::MissionCommand cout_;
  EXPECT_NE(fromIdl(ci, cout_), "");
}

}  // namespace
}  // namespace slider::msg
