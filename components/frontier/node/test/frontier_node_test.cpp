// The real slider_frontier process on a private DDS domain: fed a map keyframe and a LiDAR
// scan of a wall 8 m away, it publishes a frontier/clusters delta of camera frontiers and a
// full state on frontier/clusters_state; SIGINT ends it with exit code 0.
#include <gtest/gtest.h>

#include <csignal>

#include "bus.h"
#include "process.h"
#include "synthetic_world.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;
using core::Vec3;

TEST(FrontierNode, WallAt8mGivesCameraFrontierClusters) {
  const std::string dir = tempDir("slider_frontier");
  const std::uint32_t domain = randomDomain();
  Process node = Process::spawn({"slider_frontier", "--set", "frontier.full_state_period_s=0.5"}, ddsEnv(domain),
                                dir + "/frontier.log");
  Bus bus(domain);
  auto& map_w = bus.writer<msg::topics::MapUpdates>();
  auto& scan_w = bus.writer<msg::topics::LidarPoints>();
  auto& deltas = bus.collect<msg::topics::FrontierClusters>();
  auto& states = bus.collect<msg::topics::FrontierClustersState>();
  ASSERT_TRUE(bus.spinUntil([&] { return scan_w.matchedReaders() > 0 && map_w.matchedReaders() > 0; }, 10s))
      << readFile(dir + "/frontier.log");
  bus.spinFor(300ms);

  // World: a wall at x = 8 m. Map keyframe: its cells, window 30 x 30 x 8 m around the origin.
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
  ASSERT_GT(scan.size(), 100u);
  bus.spinFor(100ms);
  scan_w.write(scan);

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

}  // namespace
}  // namespace slider::test
