// slider_record as a real process on a private DDS domain: fed odom, map/update, lidar/points,
// frontier/clusters and planning/status samples, stopped by a mission END, its four files must
// hold exactly what was published (read back with the benches' readers); a bad output path must end it at
// start with one line and exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <variant>

#include "bus.h"
#include "map_odom_log.h"
#include "process.h"
#include "slider/frontier/scan_log.h"
#include "slider/viewpoint/delta_recording.h"

using namespace slider;
using namespace slider::test;
using namespace std::chrono_literals;
namespace topics = slider::msg::topics;

namespace {

core::FrontierCluster cluster(std::uint32_t id, float x) {
  core::FrontierCluster c;
  c.id = id;
  c.centroid_w = core::Vec3(x, 0.5, 1.0);
  c.normal_w = core::Vec3::UnitX();
  c.voxels_w = {x, 0.4f, 1.0f, x, 0.6f, 1.0f};
  c.normals_w = {1, 0, 0, 1, 0, 0};
  c.box_w.extend(core::Vec3(x, 0.4, 1.0));
  c.box_w.extend(core::Vec3(x, 0.6, 1.0));
  return c;
}

core::MapUpdate mapUpdate(std::uint32_t seq, bool keyframe, std::vector<std::int32_t> added) {
  core::MapUpdate u;
  u.stamp_ns = 100'000'000 * static_cast<core::TimeNs>(seq);
  u.seq = seq;
  u.keyframe = keyframe;
  u.resolution_m = 0.1;
  u.window_size_i = core::Vec3i(11, 11, 11);
  u.window_center_i = core::Vec3i(0, 0, 0);
  u.inflation_radius_m = 0.2;
  u.occupied_added = std::move(added);
  return u;
}

TEST(RecordNode, WritesWhatWasPublishedAndStopsOnMissionEnd) {
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  auto& odom_w = bus.writer<topics::Odom>();
  auto& map_w = bus.writer<topics::MapUpdates>();
  auto& scan_w = bus.writer<topics::LidarPoints>();
  auto& fc_w = bus.writer<topics::FrontierClusters>();
  auto& cmd_w = bus.writer<topics::MissionCommands>();
  auto& status_w = bus.writer<topics::PlanningStatus>();
  auto& stats = bus.collect<topics::DiagStats>();
  const std::string dir = tempDir("record_node_test");
  const std::string out = dir + "/flight";
  Process p = Process::spawn({"slider_record", "--domain", std::to_string(domain), "--out", out, "--scene", "unit"}, ddsEnv(domain),
                             dir + "/record.log");
  ASSERT_TRUE(bus.spinUntil([&] { return !stats.empty(); }, 10s)) << readFile(dir + "/record.log");
  bus.spinFor(500ms);  // readers matched

  for (int k = 0; k < 3; ++k) {
    core::Odometry o;
    o.stamp_ns = 100'000'000 * k;
    o.seq = static_cast<std::uint32_t>(k);
    o.pose_w.position = core::Vec3(1.0 + k, 2.0, 1.5);
    o.velocity_w = core::Vec3(1.0, 0.0, 0.0);
    odom_w.write(o);
    bus.spinFor(50ms);
  }
  map_w.write(mapUpdate(1, true, {1, 2, 3}));
  map_w.write(mapUpdate(2, false, {2, 2, 2, -1, 0, 4}));
  bus.spinFor(200ms);
  core::LidarScan s;
  s.stamp_ns = 250'000'000;
  s.seq = 7;
  s.max_range_m = 13.0f;
  s.sensor_pose_w.position = core::Vec3(3.0, 2.0, 1.6);
  s.xyz_w = {4.0f, 2.0f, 1.0f, 4.5f, 2.5f, 1.2f};
  scan_w.write(s);
  core::FrontierClusterDelta d1;
  d1.stamp_ns = 250'000'000;
  d1.seq = 1;
  d1.version = 1;
  d1.changed = {cluster(5, 4.0f), cluster(6, 5.0f)};
  d1.total_clusters = 2;
  fc_w.write(d1);
  core::FrontierClusterDelta d2 = d1;
  d2.seq = 2;
  d2.version = 2;
  d2.changed = {cluster(6, 5.5f)};
  d2.removed = {5};
  d2.total_clusters = 1;
  fc_w.write(d2);
  core::PlannerStatus st;
  st.stamp_ns = 300'000'000;
  st.state = core::PlannerState::kExploring;
  st.has_goal = true;
  st.goal_w = core::Vec3(7.25, -2.5, 1.75);
  st.goal_yaw_rad = 0.5;
  st.goal_cluster_id = 42;
  st.tour = {42, 43, 44};
  st.remaining_frontier_clusters = 17;
  st.replans = 3;
  st.failed_replans = 1;
  st.detail = "tour: new goal, \"quoted\"";
  status_w.write(st);
  bus.spinFor(50ms);
  st.stamp_ns = 400'000'000;
  st.state = core::PlannerState::kStuck;
  st.has_goal = false;
  st.detail = "no_guide_path";
  status_w.write(st);
  bus.spinFor(500ms);

  core::MissionCommand end;
  end.command = core::MissionCommandKind::kEnd;
  end.issuer = "record_node_test";
  end.reason = "test over";
  cmd_w.write(end);
  int rc = -1;
  ASSERT_TRUE(bus.spinUntil([&] { return (rc = p.wait(0ms)) != -1; }, 10s)) << readFile(dir + "/record.log");
  EXPECT_EQ(rc, 0) << readFile(dir + "/record.log");

  // scans.slscan: the scan with the odom pose received before it.
  frontier::ScanLogReader scans(out + "/scans.slscan");
  frontier::ScanRecord rec;
  ASSERT_TRUE(scans.next(rec));
  EXPECT_EQ(rec.scan.stamp_ns, s.stamp_ns);  // (seq is stamped by the DDS writer per topic)
  EXPECT_EQ(rec.scan.xyz_w, s.xyz_w);
  EXPECT_NEAR((rec.body_pose_w.position - core::Vec3(3.0, 2.0, 1.5)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(scans.next(rec));

  // map_odom.slmo: 3 odometry samples and both map updates, unchanged.
  bench::MapOdomLogReader log(out + "/map_odom.slmo");
  bench::MapOdomLogReader::Record r;
  std::vector<core::MapUpdate> maps;
  std::vector<core::Odometry> odoms;
  while (log.next(r)) {
    if (auto* u = std::get_if<core::MapUpdate>(&r)) maps.push_back(*u);
    else odoms.push_back(std::get<core::Odometry>(r));
  }
  ASSERT_EQ(odoms.size(), 3u);
  EXPECT_NEAR(odoms[2].pose_w.position.x(), 3.0, 1e-12);
  EXPECT_NEAR(odoms[2].velocity_w.x(), 1.0, 1e-12);
  ASSERT_EQ(maps.size(), 2u);
  EXPECT_TRUE(maps[0].keyframe);
  EXPECT_EQ(maps[1].occupied_added, (std::vector<std::int32_t>{2, 2, 2, -1, 0, 4}));
  EXPECT_EQ(maps[1].window_size_i, core::Vec3i(11, 11, 11));

  // clusters.fcrec: both deltas, with the odom position at each.
  const viewpoint::DeltaRecording fcs = viewpoint::loadRecording(out + "/clusters.fcrec");
  EXPECT_EQ(fcs.scene, "unit");
  ASSERT_EQ(fcs.steps.size(), 2u);
  d1.seq = fcs.steps[0].delta.seq;  // stamped by the DDS writer
  d2.seq = fcs.steps[1].delta.seq;
  EXPECT_TRUE(fcs.steps[0].delta == d1);
  EXPECT_TRUE(fcs.steps[1].delta == d2);
  EXPECT_EQ(fcs.steps[1].delta.removed, (std::vector<std::uint32_t>{5}));
  EXPECT_NEAR((fcs.steps[1].robot_w - core::Vec3(3.0, 2.0, 1.5)).norm(), 0.0, 1e-9);

  // planning_status.csv: the header and both statuses, the quote in the detail doubled.
  std::istringstream csv(readFile(out + "/planning_status.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u) << readFile(out + "/planning_status.csv");
  EXPECT_EQ(lines[0].rfind("stamp_s,seq,state,has_goal,goal_x_m,goal_y_m,goal_z_m,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].substr(0, 4), "0.3,");
  EXPECT_NE(lines[1].find(",exploring,1,7.25,-2.5,1.75,0.5,42,3,17,3,1,\"tour: new goal, \"\"quoted\"\"\""), std::string::npos)
      << lines[1];
  EXPECT_EQ(lines[2].substr(0, 4), "0.4,");
  EXPECT_NE(lines[2].find(",stuck,0,"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find(",\"no_guide_path\""), std::string::npos) << lines[2];
}

TEST(RecordNode, BadOutputPathExitsTwoWithOneLine) {
  const std::uint32_t domain = randomDomain();
  const std::string dir = tempDir("record_node_test_bad");
  const std::string file = dir + "/not_a_dir";
  { std::ofstream(file) << "x"; }
  Process p = Process::spawn({"slider_record", "--domain", std::to_string(domain), "--out", file + "/sub"}, ddsEnv(domain),
                             dir + "/record.log");
  EXPECT_EQ(p.wait(20s), 2);
  const std::string log = readFile(dir + "/record.log");
  EXPECT_NE(log.find("slider_record: error: cannot create output directory '" + file + "/sub'"), std::string::npos) << log;
}


// A recorder that joins late starts from the transient-local full state, then the deltas newer
// than it.
TEST(RecordNode, LateJoinStartsFromTheFullState) {
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  auto& state_w = bus.writer<topics::FrontierClustersState>();
  auto& odom_w = bus.writer<topics::Odom>();
  auto& fc_w = bus.writer<topics::FrontierClusters>();
  auto& cmd_w = bus.writer<topics::MissionCommands>();
  auto& stats = bus.collect<topics::DiagStats>();
  core::FrontierClusterDelta state;
  state.stamp_ns = 1'000'000'000;
  state.version = 3;
  state.full_state = true;
  state.changed = {cluster(1, 1.0f), cluster(2, 2.0f)};
  state.total_clusters = 2;
  state_w.write(state);
  const std::string dir = tempDir("record_node_test_late");
  Process p = Process::spawn({"slider_record", "--domain", std::to_string(domain), "--out", dir + "/f", "--no-scans"}, ddsEnv(domain),
                             dir + "/record.log");
  ASSERT_TRUE(bus.spinUntil([&] { return !stats.empty(); }, 10s)) << readFile(dir + "/record.log");
  bus.spinFor(500ms);
  core::FrontierClusterDelta old = state, next = state;
  old.full_state = false;
  old.changed = {cluster(1, 1.5f)};  // version 3: already in the full state, not recorded
  next.full_state = false;
  next.stamp_ns = 1'100'000'000;
  next.version = 4;
  next.changed = {cluster(2, 2.5f)};
  next.removed = {1};
  next.total_clusters = 1;
  fc_w.write(old);
  fc_w.write(next);
  bus.spinFor(300ms);
  core::Odometry o;  // the first odometry: the waiting steps take its position
  o.stamp_ns = 1'200'000'000;
  o.pose_w.position = core::Vec3(7.0, 8.0, 2.0);
  odom_w.write(o);
  bus.spinFor(500ms);
  core::MissionCommand end;
  end.command = core::MissionCommandKind::kEnd;
  end.issuer = "record_node_test";
  cmd_w.write(end);
  EXPECT_EQ(p.wait(10s), 0) << readFile(dir + "/record.log");
  EXPECT_FALSE(std::filesystem::exists(dir + "/f/scans.slscan"));
  const viewpoint::DeltaRecording fcs = viewpoint::loadRecording(dir + "/f/clusters.fcrec");
  ASSERT_EQ(fcs.steps.size(), 2u);
  EXPECT_TRUE(fcs.steps[0].delta.full_state);
  EXPECT_EQ(fcs.steps[0].delta.version, 3u);
  EXPECT_EQ(fcs.steps[0].delta.changed.size(), 2u);
  EXPECT_EQ(fcs.steps[1].delta.version, 4u);
  EXPECT_EQ(fcs.steps[1].delta.removed, (std::vector<std::uint32_t>{1}));
  EXPECT_NEAR((fcs.steps[0].robot_w - core::Vec3(7.0, 8.0, 2.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((fcs.steps[1].robot_w - core::Vec3(7.0, 8.0, 2.0)).norm(), 0.0, 1e-9);
}

}  // namespace
