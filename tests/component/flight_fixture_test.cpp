// Replays the head of a recorded simulator flight (tests/fixtures/forest_head, cut from a
// slider_record recording by tests/fixtures/make_flight_head.py) through the frontier core and
// the viewpoint / topology cores, on the grid replica rebuilt from the recorded map/update
// samples. No DDS: label unit. Checks:
//   * the recorded map stream applies cleanly and the replay is deterministic (F_local twice:
//     identical deltas; viewpoint + topology twice: identical cluster sets and graphs);
//   * F_local and F_global agree on which voxels are frontier for voxels both observe (the
//     robot has not left the window yet, so history inference must reproduce the global map);
//   * every viewpoint generated for a changed cluster is outside the inflated obstacles, in
//     the window, with line of sight to a voxel of its cluster; IVC and re-clustering cover
//     the same frontier clusters; the topological graph is connected and obstacle-free;
//   * corrupt or truncated recordings fail with a message naming the file and the place.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include "flight_replay.h"
#include "slider/frontier/frontier_detector.h"
#include "slider/frontier/scan_log.h"
#include "slider/topology/topology_core.h"
#include "slider/viewpoint/delta_recording.h"
#include "slider/viewpoint/viewpoint_core.h"

namespace sb = slider::bench;
namespace sc = slider::core;
namespace sf = slider::frontier;
namespace sv = slider::viewpoint;
namespace st = slider::topology;

namespace {

std::string fixtureDir() {
  const char* src = std::getenv("SLIDER_SOURCE_DIR");
  return (std::filesystem::path(src ? src : ".") / "tests" / "fixtures" / "forest_head").string();
}

std::vector<sf::ScanRecord> loadScans(const std::string& path) {
  sf::ScanLogReader r(path);
  std::vector<sf::ScanRecord> out;
  sf::ScanRecord rec;
  while (r.next(rec)) out.push_back(rec);
  return out;
}

struct FrontierRun {
  std::vector<sc::FrontierClusterDelta> deltas;  // one per scan (possibly empty)
  std::size_t rejected_updates = 0, scans_without_map = 0;
};

// Scans through a detector on the recorded replica, odometry offered between scans (as the
// frontier node does).
FrontierRun runFrontier(sf::FrontierDetector& det, const std::vector<sf::ScanRecord>& scans, const std::string& map_path) {
  FrontierRun run;
  sb::MapOdomFeed feed(map_path);
  slider::map::GridReplica grid;
  for (const auto& rec : scans) {
    const auto fed = feed.feedUntil(rec.scan.stamp_ns, grid, [&](const sc::Odometry& o) { det.addHistoryPose(o.pose_w); });
    run.rejected_updates += fed.rejected;
    if (!grid.hasMap()) ++run.scans_without_map;
    run.deltas.push_back(det.processScan(rec.scan, grid).delta);
  }
  return run;
}

sf::FrontierConfig modeConfig(sf::FrontierMode m) {
  sf::FrontierConfig c;
  c.mode = m;
  return c;
}

class FlightFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    files_ = sb::FlightFiles::fromDir(fixtureDir());
    scans_ = loadScans(files_.scans);
    ASSERT_GE(scans_.size(), 10u) << files_.scans;
  }
  sb::FlightFiles files_;
  std::vector<sf::ScanRecord> scans_;
};

TEST_F(FlightFixture, FrontierReplayIsDeterministicAndLocalAgreesWithGlobal) {
  sf::FrontierDetector a(modeConfig(sf::FrontierMode::kLocalHistory)), b(modeConfig(sf::FrontierMode::kLocalHistory));
  sf::FrontierDetector g(modeConfig(sf::FrontierMode::kGlobalMap));
  const FrontierRun ra = runFrontier(a, scans_, files_.map_odom);
  const FrontierRun rb = runFrontier(b, scans_, files_.map_odom);
  const FrontierRun rg = runFrontier(g, scans_, files_.map_odom);
  EXPECT_EQ(ra.rejected_updates, 0u) << "the recorded map/update stream must apply in sequence";
  EXPECT_LE(ra.scans_without_map, 1u);
  ASSERT_EQ(ra.deltas.size(), rb.deltas.size());
  for (std::size_t k = 0; k < ra.deltas.size(); ++k) EXPECT_TRUE(ra.deltas[k] == rb.deltas[k]) << "scan " << k << " differs between two runs";
  EXPECT_GT(a.clusterCount(), 0u) << "a forest flight's first seconds must leave frontier clusters";

  // Voxels both observation maps hold: same frontier tier (LiDAR / camera / none).
  std::size_t shared = 0, agree = 0, frontier_local = 0;
  a.observationMap().forEach([&](sf::VoxelKey key, const sf::ObsVoxel& v) {
    const auto* w = g.observationMap().find(key);
    if (!w) return;
    ++shared;
    agree += v.recorded == w->recorded ? 1 : 0;
    frontier_local += v.recorded != sf::FrontierTier::kNone ? 1 : 0;
  });
  ASSERT_GT(shared, 1000u);
  EXPECT_GT(frontier_local, 100u);
  const double ratio = static_cast<double>(agree) / static_cast<double>(shared);
  std::cout << "shared voxels " << shared << ", agreeing " << agree << " (" << ratio << "), F_local frontier " << frontier_local
            << ", clusters " << a.clusterCount() << " / " << g.clusterCount() << std::endl;
  EXPECT_GE(ratio, 0.98) << agree << " of " << shared << " shared voxels agree";
}

// Recorded deltas of the stack, then the deltas of our own F_local run: viewpoints valid.
TEST_F(FlightFixture, ViewpointsAndGraphOnRecordedDeltasAreValidAndDeterministic) {
  const sv::DeltaRecording rec = sv::loadRecording(files_.clusters);
  ASSERT_FALSE(rec.steps.empty());
  sf::FrontierDetector det(modeConfig(sf::FrontierMode::kLocalHistory));
  const FrontierRun own = runFrontier(det, scans_, files_.map_odom);
  std::vector<sv::RecordedStep> steps = rec.steps;
  // Then the full state of our own F_local run at the end of the scans (a full state resets
  // the cores to exactly these clusters).
  sv::RecordedStep last;
  last.robot_w = scans_.back().body_pose_w.position;
  last.delta = det.fullState(scans_.back().scan.stamp_ns);
  if (last.delta.stamp_ns > steps.back().delta.stamp_ns && !last.delta.changed.empty()) steps.push_back(last);
  ASSERT_GT(steps.size(), rec.steps.size()) << "F_local produced no delta after the recorded ones";

  auto replay = [&](sv::ClusteringMode mode, std::vector<sc::ViewpointClusterSet>& sets, std::vector<sc::TopoGraph>& graphs) {
    sv::ViewpointConfig vc;
    vc.mode = mode;
    sv::ViewpointCore core(vc);
    st::TopologyCore topo{st::TopologyConfig{}};
    sb::MapOdomFeed feed(files_.map_odom);
    slider::map::GridReplica grid;
    std::size_t checked = 0;
    for (const auto& s : steps) {
      (void)feed.feedUntil(s.delta.stamp_ns, grid);
      ASSERT_TRUE(grid.hasMap());
      (void)core.update(s.delta, s.robot_w, grid);
      for (const auto& fc : s.delta.changed) {
        for (const auto& vp : core.viewpointsOf(fc.id)) {
          ++checked;
          EXPECT_FALSE(grid.isInflated(vp.position_w)) << "viewpoint of FC " << fc.id << " inside an inflated obstacle at "
                                                       << vp.position_w.transpose();
          EXPECT_TRUE(grid.inWindow(vp.position_w)) << "viewpoint of FC " << fc.id << " outside the window";
          EXPECT_GT(vp.gain, 0u);
          bool sees = false;
          for (std::size_t i = 0; i < fc.size() && !sees; ++i) {
            const sc::Vec3 v(fc.voxels_w[3 * i], fc.voxels_w[3 * i + 1], fc.voxels_w[3 * i + 2]);
            const sc::Vec3 d = vp.position_w - v;
            if (d.norm() > 5.5) continue;
            sees = grid.lineFree(vp.position_w, v + 0.3 * d.normalized(), false);
          }
          EXPECT_TRUE(sees) << "viewpoint of FC " << fc.id << " at " << vp.position_w.transpose() << " sees no voxel of it";
        }
      }
      sets.push_back(core.clusterSet(s.delta.stamp_ns));
      st::TopologyInput in;
      in.robot_w = s.robot_w;
      in.clusters = &sets.back();
      (void)topo.update(in, grid);
      graphs.push_back(topo.graph(s.delta.stamp_ns));
      for (const auto& n : graphs.back().nodes) EXPECT_FALSE(grid.isOccupied(n.position_w)) << "graph node in an obstacle";
    }
    std::cout << "mode " << static_cast<int>(mode) << ": " << checked << " viewpoints checked over " << steps.size() << " steps, graph "
              << topo.nodeCount() << " nodes" << std::endl;
    EXPECT_GT(checked, 10u) << "too few viewpoints to check";
    EXPECT_EQ(topo.connectedComponents(), 1u);
    EXPECT_GT(topo.nodeCount(), 1u);
  };
  std::vector<sc::ViewpointClusterSet> ivc1, ivc2, re;
  std::vector<sc::TopoGraph> g1, g2, gre;
  replay(sv::ClusteringMode::kIncremental, ivc1, g1);
  replay(sv::ClusteringMode::kIncremental, ivc2, g2);
  replay(sv::ClusteringMode::kRecluster, re, gre);
  ASSERT_EQ(ivc1.size(), ivc2.size());
  for (std::size_t k = 0; k < ivc1.size(); ++k) {
    EXPECT_TRUE(ivc1[k] == ivc2[k]) << "viewpoint clusters differ between two runs at step " << k;
    EXPECT_TRUE(g1[k] == g2[k]) << "graph differs between two runs at step " << k;
  }
  // IVC and re-clustering group differently, but cover the same frontier clusters.
  auto covered = [](const sc::ViewpointClusterSet& s) {
    std::set<std::uint32_t> ids;
    for (const auto& c : s.clusters) ids.insert(c.frontier_ids.begin(), c.frontier_ids.end());
    return ids;
  };
  for (std::size_t k = 0; k < ivc1.size(); ++k) EXPECT_EQ(covered(ivc1[k]), covered(re[k])) << "step " << k;
  EXPECT_FALSE(covered(ivc1.back()).empty());
}

// ---- corrupt input ---------------------------------------------------------------------

std::string copyTruncated(const std::string& src, const std::string& name, std::uintmax_t keep) {
  const auto dst = (std::filesystem::temp_directory_path() / ("slider_fixture_" + std::to_string(::getpid()) + "_" + name)).string();
  std::filesystem::copy_file(src, dst, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(dst, keep);
  return dst;
}

TEST_F(FlightFixture, TruncatedMapOdomLogNamesFileAndByte) {
  const auto size = std::filesystem::file_size(files_.map_odom);
  const std::string p = copyTruncated(files_.map_odom, "trunc.slmo", size - 7);
  sb::MapOdomLogReader r(p);
  sb::MapOdomLogReader::Record rec;
  try {
    while (r.next(rec)) {
    }
    FAIL() << "a truncated log must throw";
  } catch (const sb::MapOdomLogError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p), std::string::npos) << what;
    EXPECT_NE(what.find("truncated"), std::string::npos) << what;
    EXPECT_NE(what.find("at byte"), std::string::npos) << what;
  }
  std::filesystem::remove(p);
}

TEST_F(FlightFixture, BadMagicAndUnknownRecordKindAreRejected) {
  const std::string p = copyTruncated(files_.map_odom, "bad.slmo", 64);
  {
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(16);
    const std::uint32_t junk = 0x12345678;
    f.write(reinterpret_cast<const char*>(&junk), 4);  // first record kind
  }
  sb::MapOdomLogReader r(p);
  sb::MapOdomLogReader::Record rec;
  EXPECT_THROW(
      {
        try {
          (void)r.next(rec);
        } catch (const sb::MapOdomLogError& e) {
          EXPECT_NE(std::string(e.what()).find("unknown record kind 0x12345678 at byte 16"), std::string::npos) << e.what();
          throw;
        }
      },
      sb::MapOdomLogError);
  {
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    f.write("NOTALOG!", 8);
  }
  EXPECT_THROW(sb::MapOdomLogReader{p}, sb::MapOdomLogError);
  EXPECT_THROW(sb::MapOdomLogReader{p + ".missing"}, sb::MapOdomLogError);
  std::filesystem::remove(p);
}

TEST_F(FlightFixture, TruncatedDeltaRecordingAndMissingFlightDirFail) {
  const auto size = std::filesystem::file_size(files_.clusters);
  const std::string p = copyTruncated(files_.clusters, "trunc.fcrec", size / 2);
  try {
    (void)sv::loadRecording(p);
    FAIL() << "a truncated recording must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":"), std::string::npos) << e.what();
  }
  std::filesystem::remove(p);
  EXPECT_THROW((void)sb::FlightFiles::fromDir(fixtureDir() + "/no_such_flight"), std::runtime_error);
}

}  // namespace
