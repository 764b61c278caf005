// The real slider_sliding_map process on a private DDS domain, fed LiDAR scans over DDS:
// every scan yields one map/update in sequence (keyframe first, then deltas, periodic
// keyframes), a GridReplica fed from the topic equals a local SlidingMap fed the same scans,
// a late joiner catches up from map/keyframe, a scan full of NaN is survived, and SIGINT ends
// it with exit code 0.
#include <gtest/gtest.h>

#include <csignal>
#include <limits>
#include <random>
#include <set>
#include <thread>

#include "bus.h"
#include "process.h"
#include "slider/map/grid_replica.h"
#include "slider/sliding_map/sliding_map.h"
#include "synthetic_scene.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;

TEST(SlidingMapNode, PublishesDeltasAndKeyframesThatRebuildTheGrid) {
  const std::string dir = tempDir("slider_sliding_map");
  const std::uint32_t domain = randomDomain();
  Process node = Process::spawn({"slider_sliding_map", "--set", "sliding_map.keyframe_period_s=0.5", "--set",
                                 "sliding_map.point_store.leaf_m=0.1"},
                                ddsEnv(domain), dir + "/sliding_map.log");
  Bus bus(domain);
  auto& scan_w = bus.writer<msg::topics::LidarPoints>();
  auto& updates = bus.collect<msg::topics::MapUpdates>();
  ASSERT_TRUE(bus.spinUntil([&] { return scan_w.matchedReaders() > 0; }, 10s)) << readFile(dir + "/sliding_map.log");
  bus.spinFor(300ms);

  const sliding_map::testing::SyntheticScene scene(30.0, 150, 30, 7);
  std::mt19937 rng(3);
  std::vector<core::LidarScan> sent;
  const int n_scans = 24;
  for (int k = 0; k < n_scans; ++k) {
    const core::TimeNs stamp = 1'000'000'000 + core::TimeNs{k} * 100'000'000;
    core::LidarScan s = scene.scan(core::Vec3(-10.0 + 0.6 * k, 2.0, 1.5), 3000, 13.0, rng, stamp, true);
    s.seq = static_cast<std::uint32_t>(k);
    if (k == 5) {  // a few NaN points: dropped and counted, the scan is still used
      const float nan = std::numeric_limits<float>::quiet_NaN();
      s.xyz_w.insert(s.xyz_w.end(), {nan, nan, nan, 1.0f, nan, 2.0f});
    }
    scan_w.write(s);
    sent.push_back(std::move(s));
    bus.spinFor(60ms);  // sensor topics are best-effort: pace them
  }
  ASSERT_TRUE(bus.spinUntil([&] { return updates.size() >= static_cast<std::size_t>(n_scans) - 2; }, 10s))
      << updates.size() << "\n" << readFile(dir + "/sliding_map.log");
  bus.spinFor(300ms);

  // One update per scan the node processed, stamped with the scan's stamp, seq consecutive.
  map::GridReplica replica;
  sliding_map::SlidingMap reference(sliding_map::SlidingMapConfig{});
  std::size_t keyframes = 0;
  std::size_t next_scan = 0;
  for (std::size_t i = 0; i < updates.size(); ++i) {
    const core::MapUpdate& u = updates[i];
    if (i == 0) {
      EXPECT_TRUE(u.keyframe);
    } else {
      EXPECT_EQ(u.seq, updates[i - 1].seq + 1);
    }
    keyframes += u.keyframe ? 1 : 0;
    while (next_scan < sent.size() && sent[next_scan].stamp_ns != u.stamp_ns) ++next_scan;  // skip dropped scans
    ASSERT_LT(next_scan, sent.size()) << "update with an unknown stamp";
    reference.insertScan(sent[next_scan++]);
    const auto r = replica.applyUpdate(u);
    ASSERT_TRUE(r.ok()) << r.reason;
  }
  EXPECT_GE(keyframes, 3U);  // first + one per 0.5 s of scan time
  EXPECT_GT(replica.occupiedCount(), 500U);
  EXPECT_EQ(replica.occupiedCells(), reference.grid().occupiedCells());
  EXPECT_EQ(replica.windowBounds(), reference.index().bounds());

  // A late joiner gets the last keyframe from map/keyframe (transient-local).
  auto& late = bus.collect<msg::topics::MapKeyframe>();
  ASSERT_TRUE(bus.spinUntil([&] { return !late.empty(); }, 5s));
  EXPECT_TRUE(late.back().keyframe);
  // (map/keyframe has its own seq numbering: the DDS writer stamps a per-topic seq, so the
  // late replica anchors its successor by stamp.)
  map::GridReplica late_replica;
  ASSERT_TRUE(late_replica.applyKeyframe(late.back()).ok());
  core::TimeNs last_kf_stamp = 0;
  for (const auto& u : updates)
    if (u.keyframe) last_kf_stamp = u.stamp_ns;
  EXPECT_EQ(late.back().stamp_ns, last_kf_stamp);
  for (const auto& u : updates) {
    if (u.stamp_ns <= last_kf_stamp) continue;
    const auto r = late_replica.applyUpdate(u);
    EXPECT_TRUE(r.ok()) << r.reason;
  }
  EXPECT_EQ(late_replica.occupiedCells(), replica.occupiedCells());

  node.signal(SIGINT);
  EXPECT_EQ(node.wait(3s), 0) << readFile(dir + "/sliding_map.log");
}

TEST(SlidingMapNode, BadConfigFailsAtStartWithOneLine) {
  const std::string dir = tempDir("slider_sliding_map_bad");
  Process node = Process::spawn({"slider_sliding_map", "--set", "sliding_map.hits_to_occupy=0"}, ddsEnv(randomDomain()),
                                dir + "/bad.log");
  EXPECT_EQ(node.wait(10s), 2);
  EXPECT_NE(readFile(dir + "/bad.log").find("hits_to_occupy"), std::string::npos) << readFile(dir + "/bad.log");
}

}  // namespace
}  // namespace slider::test
