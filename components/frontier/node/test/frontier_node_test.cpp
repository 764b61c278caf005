// The real slider_frontier process on a private DDS domain: fed a map keyframe and a LiDAR
// scan of a wall 8 m away, it publishes a frontier/clusters delta of camera frontiers and a
// full state on frontier/clusters_state; SIGINT ends it with exit code 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "bus.h"
#include "process.h"
#include "synthetic_world.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;
using core::Vec3;

// Feeds the node a map keyframe and one LiDAR scan of a wall at x = 8 m (camera frontiers).
core::TimeNs feedWall(Bus& bus) {
  auto& map_w = bus.writer<msg::topics::MapUpdates>();
  auto& scan_w = bus.writer<msg::topics::LidarPoints>();
  EXPECT_TRUE(bus.spinUntil([&] { return scan_w.matchedReaders() > 0 && map_w.matchedReaders() > 0; }, 10s));
  bus.spinFor(300ms);
  frontier::testing::SyntheticWorld world(core::Aabb{Vec3(-15, -15, -4), Vec3(15, 15, 4)});
  world.addBox(Vec3(8.0, -2, 0.5), Vec3(8.2, 2, 3.0));
  const core::TimeNs stamp = 2'000'000'000;
  core::MapUpdate kf;
  kf.stamp_ns = stamp;
  kf.seq = 0;
  kf.keyframe = true;
  kf.resolution_m = 0.1;
  kf.window_size_i = core::Vec3i(301, 301, 81);
  kf.window_center_i = core::Vec3i(0, 0, 15);
  for (int x = 80; x < 82; ++x)
    for (int y = -20; y < 20; ++y)
      for (int z = 5; z < 30; ++z) kf.occupied_added.insert(kf.occupied_added.end(), {x, y, z});
  map_w.write(kf);
  core::LidarScan scan = frontier::testing::generateScan(world, core::Pose::fromYaw(Vec3(0, 0, 1.5), 0.0),
                                                         frontier::testing::ScanPattern{}, stamp, 0);
  EXPECT_GT(scan.size(), 100u);
  bus.spinFor(100ms);
  scan_w.write(scan);
  return stamp;
}

std::vector<std::uint32_t> ids(const core::FrontierClusterDelta& d) {
  std::vector<std::uint32_t> out;
  for (const auto& c : d.changed) out.push_back(c.id);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FrontierNode, WallAt8mGivesCameraFrontierClusters) {
  const std::string dir = tempDir("slider_frontier");
  const std::uint32_t domain = randomDomain();
  Process node = Process::spawn({"slider_frontier", "--set", "frontier.full_state_period_s=0.5"}, ddsEnv(domain),
                                dir + "/frontier.log");
  Bus bus(domain);
  auto& deltas = bus.collect<msg::topics::FrontierClusters>();
  auto& states = bus.collect<msg::topics::FrontierClustersState>();
  const core::TimeNs stamp = feedWall(bus);

  ASSERT_TRUE(bus.spinUntil([&] { return !deltas.empty(); }, 10s)) << readFile(dir + "/frontier.log");
  const core::FrontierClusterDelta& d = deltas.front();
  EXPECT_EQ(d.stamp_ns, stamp);
  ASSERT_FALSE(d.changed.empty());
  for (const auto& fc : d.changed) {
    EXPECT_EQ(fc.type, core::FrontierType::kCamera);
    EXPECT_NEAR(fc.centroid_w.x(), 8.1, 0.2);
  }
  ASSERT_TRUE(bus.spinUntil([&] { return !states.empty() && !states.back().changed.empty(); }, 10s));
  EXPECT_TRUE(states.back().full_state);
  EXPECT_EQ(states.back().changed.size(), d.total_clusters);

  node.signal(SIGINT);
  EXPECT_EQ(node.wait(5s), 0) << readFile(dir + "/frontier.log");
}

// kill -9, then a new process with the same checkpoint file: its first full state holds the
// clusters of the killed one (same ids) before it has seen a single scan.
TEST(FrontierNode, RestartAfterKillRestoresClustersFromTheCheckpoint) {
  const std::string dir = tempDir("slider_frontier_ck");
  const std::string ck = dir + "/frontier.fcrec";
  const std::uint32_t domain = randomDomain();
  const std::vector<std::string> argv{"slider_frontier", "--set", "frontier.full_state_period_s=0.5", "--set",
                                      "frontier.checkpoint.file=" + ck, "--set", "frontier.checkpoint.period_s=0.2"};
  Process first = Process::spawn(argv, ddsEnv(domain), dir + "/first.log");
  Bus bus(domain);
  auto& deltas = bus.collect<msg::topics::FrontierClusters>();
  auto& states = bus.collect<msg::topics::FrontierClustersState>();
  feedWall(bus);
  ASSERT_TRUE(bus.spinUntil([&] { return !deltas.empty(); }, 10s)) << readFile(dir + "/first.log");
  const std::vector<std::uint32_t> before = ids(deltas.front());
  ASSERT_FALSE(before.empty());
  ASSERT_TRUE(waitFor([&] { return std::filesystem::exists(ck); }, 5s)) << readFile(dir + "/first.log");
  bus.spinFor(500ms);  // at least one checkpoint after the scan
  first.signal(SIGKILL);
  EXPECT_EQ(first.wait(5s), 128 + SIGKILL);

  states.clear();
  Process second = Process::spawn(argv, ddsEnv(domain), dir + "/second.log");
  ASSERT_TRUE(bus.spinUntil([&] { return !states.empty(); }, 10s)) << readFile(dir + "/second.log");
  EXPECT_EQ(ids(states.back()), before) << readFile(dir + "/second.log");
  EXPECT_NE(readFile(dir + "/second.log").find("restored " + std::to_string(before.size()) + " clusters"), std::string::npos)
      << readFile(dir + "/second.log");
  // The history (one pose: the scan's) is restored from the append-only .hist file.
  EXPECT_NE(readFile(dir + "/second.log").find("restored 1 history poses"), std::string::npos) << readFile(dir + "/second.log");
  second.signal(SIGINT);
  EXPECT_EQ(second.wait(5s), 0) << readFile(dir + "/second.log");
}

// A corrupt checkpoint is reported with its file and line, and the node starts empty; a
// history file cut mid-line keeps its complete lines and is truncated after them.
TEST(FrontierNode, CorruptCheckpointIsReportedAndIgnored) {
  const std::string dir = tempDir("slider_frontier_bad");
  const std::string ck = dir + "/frontier.fcrec";
  { std::ofstream(ck) << "SLIDER_FC_RECORDING 1\nstep 12 oops\n"; }
  const std::string good = "0 0 1.5 1 0 0 0\n1 0 1.5 1 0 0 0\n";
  { std::ofstream(ck + ".hist") << good << "2 0 1."; }
  const std::uint32_t domain = randomDomain();
  Process node = Process::spawn({"slider_frontier", "--set", "frontier.full_state_period_s=0.5", "--set",
                                 "frontier.checkpoint.file=" + ck}, ddsEnv(domain), dir + "/frontier.log");
  Bus bus(domain);
  auto& states = bus.collect<msg::topics::FrontierClustersState>();
  ASSERT_TRUE(bus.spinUntil([&] { return !states.empty(); }, 10s)) << readFile(dir + "/frontier.log");
  EXPECT_TRUE(states.back().changed.empty());
  const std::string log = readFile(dir + "/frontier.log");
  EXPECT_NE(log.find("checkpoint not used, starting empty: " + ck + ":2:"), std::string::npos) << log;
  EXPECT_NE(log.find(ck + ".hist:3: incomplete last line dropped"), std::string::npos) << log;
  EXPECT_NE(log.find("restored 2 history poses"), std::string::npos) << log;
  EXPECT_EQ(readFile(ck + ".hist"), good);
  node.signal(SIGINT);
  EXPECT_EQ(node.wait(5s), 0) << log;
}

}  // namespace
}  // namespace slider::test
