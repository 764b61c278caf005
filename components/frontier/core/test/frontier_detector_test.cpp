// Unit tests of the history-aware frontier detector on synthetic scenes (no DDS).
#include <gtest/gtest.h>

#include <tuple>

#include <iostream>
#include <map>
#include <set>

#include "slider/frontier/frontier_detector.h"
#include "synthetic_world.h"

namespace slider::frontier {
namespace {

using testing::generateScan;
using testing::ScanPattern;
using testing::SyntheticWorld;
using core::Vec3;

core::Aabb box(const Vec3& lo, const Vec3& hi) { return core::Aabb{lo, hi}; }
core::Pose at(double x, double y, double yaw = 0.0) { return core::Pose::fromYaw(Vec3(x, y, 1.5), yaw); }

// Frontier voxels (centre key -> tier) over every live cluster.
std::map<VoxelKey, core::FrontierType> clusterVoxels(const FrontierDetector& det) {
  std::map<VoxelKey, core::FrontierType> out;
  VoxelGridSpec spec{det.config().voxel_size_m};
  for (const auto id : det.clusterIds()) {
    const auto* c = det.cluster(id);
    for (std::size_t i = 0; i < c->size(); ++i) {
      const Vec3 p(c->voxels_w[3 * i], c->voxels_w[3 * i + 1], c->voxels_w[3 * i + 2]);
      out[VoxelGridSpec::pack(spec.index(p))] = c->type;
    }
  }
  return out;
}

std::size_t countType(const FrontierDetector& det, core::FrontierType t) {
  std::size_t n = 0;
  for (const auto& [k, ty] : clusterVoxels(det)) n += ty == t;
  return n;
}

// A single wall facing -x at distance `dist` from a robot at the origin.
struct WallScene {
  SyntheticWorld world{box(Vec3(-5, -5, 0), Vec3(16, 5, 4))};
  explicit WallScene(double dist) { world.addBox(Vec3(dist, -2, 0.5), Vec3(dist + 0.2, 2, 3.0)); }
};

TEST(FrontierConfig, ValidateNamesTheField) {
  FrontierConfig c;
  EXPECT_NO_THROW(c.validate());
  c.voxel_size_m = -1;
  try {
    c.validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_size_m"), std::string::npos);
  }
  c = FrontierConfig{};
  c.camera.min_elevation_deg = 60;  // above max
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = FrontierConfig{};
  c.min_cluster_voxels = 0;
  EXPECT_THROW(FrontierDetector{c}, std::invalid_argument);
}

TEST(FrontierDetector, WallAt3mIsNotAFrontier) {
  WallScene s(3.0);
  FrontierDetector det(FrontierConfig{});
  const auto up = det.processScan(generateScan(s.world, at(0, 0), ScanPattern{}), s.world);
  EXPECT_GT(up.stats.scan_voxels, 150u);
  EXPECT_EQ(up.stats.remaining_after_current, 0u);
  EXPECT_EQ(det.clusterCount(), 0u);
  EXPECT_TRUE(up.delta.changed.empty());
  det.observationMap().forEach([](VoxelKey, const ObsVoxel& v) { EXPECT_TRUE(v.wellObserved()); });
}

TEST(FrontierDetector, WallAt8mIsACameraFrontier) {
  WallScene s(8.0);
  FrontierDetector det(FrontierConfig{});
  const auto up = det.processScan(generateScan(s.world, at(0, 0), ScanPattern{}), s.world);
  ASSERT_GT(det.clusterCount(), 0u);
  EXPECT_EQ(countType(det, core::FrontierType::kLidar), 0u);
  // Nearly every observed wall voxel is in a camera frontier cluster.
  EXPECT_GE(countType(det, core::FrontierType::kCamera), up.stats.scan_voxels * 9 / 10);
  for (const auto& fc : up.delta.changed) {
    EXPECT_EQ(fc.type, core::FrontierType::kCamera);
    EXPECT_LT(fc.normal_w.dot(Vec3(-1, 0, 0)), -0.0 + 1.01);
    EXPECT_GT(fc.normal_w.dot(Vec3(-1, 0, 0)), 0.9);  // faces the robot
    EXPECT_EQ(fc.voxels_w.size(), fc.normals_w.size());
  }
  EXPECT_EQ(up.delta.total_clusters, det.clusterCount());
  EXPECT_EQ(up.delta.version, 1u);
}

// The search band's top (FrontierConfig::surface_max_z_m; the garage's 3.6 m under its 3.8 m
// ceiling slab): no wall voxel centred above it is a frontier, those under it still are.
TEST(FrontierDetector, NoFrontierAboveTheSearchBandsTop) {
  WallScene s(8.0);  // wall from 0.5 to 3.0 m
  auto heights = [](const FrontierDetector& det) {
    std::pair<std::size_t, std::size_t> below_above{0, 0};
    for (const auto id : det.clusterIds()) {
      const auto* c = det.cluster(id);
      for (std::size_t i = 0; i < c->size(); ++i) (c->voxels_w[3 * i + 2] > 2.0f ? below_above.second : below_above.first)++;
    }
    return below_above;
  };
  FrontierDetector open(FrontierConfig{});
  open.processScan(generateScan(s.world, at(0, 0), ScanPattern{}), s.world);
  const auto [open_below, open_above] = heights(open);
  ASSERT_GT(open_above, 20u);  // the wall's upper part is a camera frontier without the limit
  FrontierConfig c;
  c.surface_max_z_m = 2.0;
  FrontierDetector capped(c);
  capped.processScan(generateScan(s.world, at(0, 0), ScanPattern{}), s.world);
  const auto [below, above] = heights(capped);
  EXPECT_EQ(above, 0u);
  EXPECT_GT(below, open_below * 9 / 10);  // under the top nothing changes (clusters regroup)
}

TEST(FrontierDetector, WallAt12_5mIsALidarFrontier) {
  WallScene s(12.5);
  FrontierDetector det(FrontierConfig{});
  const auto up = det.processScan(generateScan(s.world, at(0, 0), ScanPattern{}), s.world);
  EXPECT_EQ(up.stats.dropped_out_of_range, 0u);  // all within the 13 m update range
  ASSERT_GT(det.clusterCount(), 0u);
  EXPECT_EQ(countType(det, core::FrontierType::kCamera), 0u);
  EXPECT_GE(countType(det, core::FrontierType::kLidar), up.stats.scan_voxels * 9 / 10);
}

TEST(FrontierDetector, WallBeyond13mIsDroppedAndCounted) {
  WallScene s(13.5);
  FrontierDetector det(FrontierConfig{});
  ScanPattern pat;
  pat.max_range_m = 20.0;  // the sensor reports farther than the processed range
  const auto up = det.processScan(generateScan(s.world, at(0, 0), pat), s.world);
  EXPECT_GT(up.stats.dropped_out_of_range, 0u);
  EXPECT_EQ(up.stats.scan_voxels, 0u);
  EXPECT_EQ(det.clusterCount(), 0u);
}

TEST(FrontierDetector, ObliquelySeenSurfaceIsACameraFrontier) {
  // A long wall along x at y = 1 (faces -y); from the origin its voxels at |x| > ~3.9 m are
  // seen at more than 75 deg incidence although closer than r_camera.
  SyntheticWorld w(box(Vec3(-8, -3, 0), Vec3(8, 3, 4)));
  w.addBox(Vec3(-7, 1.0, 0.5), Vec3(7, 1.2, 3.0));
  FrontierDetector det(FrontierConfig{});
  det.processScan(generateScan(w, at(0, 0), ScanPattern{}), w);
  EXPECT_EQ(det.frontierTierAt(Vec3(0.5, 1.05, 1.5)), FrontierTier::kNone);   // head-on, 1 m
  EXPECT_EQ(det.frontierTierAt(Vec3(2.1, 1.05, 1.5)), FrontierTier::kNone);   // 64 deg, 2.3 m
  EXPECT_EQ(det.frontierTierAt(Vec3(4.3, 1.05, 1.5)), FrontierTier::kCamera); // 77 deg, 4.4 m
  // Without the facing constraint the same voxel is good.
  FrontierConfig c;
  c.camera_max_incidence_deg = 90.0;
  FrontierDetector det2(c);
  det2.processScan(generateScan(w, at(0, 0), ScanPattern{}), w);
  EXPECT_EQ(det2.frontierTierAt(Vec3(4.3, 1.05, 1.5)), FrontierTier::kNone);
}

// Surface S (faces -x) at x = 5; occluder O at x = 3 between S and pose A = (1, 0). From
// pose B = (-1, 5.5) S is visible at ~8 m. A is within r_camera of S, but only through O.
struct OcclusionScene {
  SyntheticWorld with_o{box(Vec3(-4, -4, 0), Vec3(8, 8, 4))};
  SyntheticWorld without_o{box(Vec3(-4, -4, 0), Vec3(8, 8, 4))};
  OcclusionScene() {
    for (auto* w : {&with_o, &without_o}) w->addBox(Vec3(5.0, -1, 0.5), Vec3(5.2, 1, 2.5));
    with_o.addBox(Vec3(3.0, -1.5, 0.0), Vec3(3.2, 1.5, 3.5));
  }
};

TEST(FrontierDetector, HistoryOcclusionRaycastRejectsPoseBehindWall) {
  OcclusionScene s;
  const Vec3 s_voxel(5.1, 0.9, 1.5);  // S voxel visible from B
  for (const bool grid_has_occluder : {true, false}) {
    FrontierDetector det(FrontierConfig{});
    const SyntheticWorld& grid = grid_has_occluder ? s.with_o : s.without_o;
    // Scans always come from the real world (with O): A does not see S at all.
    det.processScan(generateScan(s.with_o, at(1, 0), ScanPattern{}), grid);
    EXPECT_EQ(det.observationMap().find(VoxelGridSpec::pack(VoxelGridSpec{0.2}.index(s_voxel))), nullptr);
    const auto up = det.processScan(generateScan(s.with_o, at(-1, 5.5), ScanPattern{}), grid);
    ASSERT_NE(det.observationMap().find(VoxelGridSpec::pack(VoxelGridSpec{0.2}.index(s_voxel))), nullptr);
    EXPECT_GT(up.stats.history_raycasts, 0u);
    if (grid_has_occluder) {
      EXPECT_EQ(det.frontierTierAt(s_voxel), FrontierTier::kCamera) << "A saw S only through O";
    } else {
      EXPECT_EQ(det.frontierTierAt(s_voxel), FrontierTier::kNone) << "without O, A's history counts";
      EXPECT_GT(up.stats.inferred_by_history, 0u);
    }
  }
}

TEST(FrontierDetector, SurfaceSeenThenLeftBehindIsNotAFrontierOnReturn) {
  // Wall W at x = 3 (faces -x), seen from the origin at 3 m. The robot flies away until the
  // 20 m window has slid past W (M_obs pruned), then comes back to (-5, 0): W at 8 m.
  SyntheticWorld w(box(Vec3(-10, -5, 0), Vec3(10, 45, 4)));
  w.addBox(Vec3(3.0, -1, 0.5), Vec3(3.2, 1, 2.5));
  const Vec3 window_size(20, 20, 8);
  const Vec3 w_voxel(3.1, 0.1, 1.5);
  const VoxelKey w_key = VoxelGridSpec::pack(VoxelGridSpec{0.2}.index(w_voxel));
  auto fly = [&](FrontierDetector& det, const std::vector<Vec3>& waypoints) {
    Vec3 p = waypoints.front();
    FrontierUpdate last;
    for (std::size_t i = 1; i < waypoints.size(); ++i) {
      const Vec3 d = waypoints[i] - p;
      const int steps = std::max(1, static_cast<int>(std::ceil(d.norm() / 0.5)));
      const Vec3 from = p;
      for (int k = 1; k <= steps; ++k) {
        p = from + d * (static_cast<double>(k) / steps);
        w.centerWindow(p, window_size);
        last = det.processScan(generateScan(w, at(p.x(), p.y()), ScanPattern{240, 60}), w);
      }
    }
    return last;
  };
  FrontierDetector det(FrontierConfig{});
  w.centerWindow(Vec3(0, 0, 1.5), window_size);
  det.processScan(generateScan(w, at(0, 0), ScanPattern{}), w);
  const ObsVoxel* seen = det.observationMap().find(w_key);
  ASSERT_NE(seen, nullptr);
  EXPECT_TRUE(seen->wellObserved());
  fly(det, {Vec3(0, 0, 1.5), Vec3(0, 30, 1.5)});
  EXPECT_EQ(det.observationMap().find(w_key), nullptr) << "pruned when the window slid past";
  fly(det, {Vec3(0, 30, 1.5), Vec3(-5, 30, 1.5), Vec3(-5, 0, 1.5)});
  const ObsVoxel* back = det.observationMap().find(w_key);
  ASSERT_NE(back, nullptr) << "re-observed on return";
  EXPECT_TRUE(back->wellObserved()) << "inferred from history";
  EXPECT_EQ(det.frontierTierAt(w_voxel), FrontierTier::kNone);

  // Control: without the early history, the same return view leaves W a camera frontier.
  FrontierDetector fresh(FrontierConfig{});
  w.centerWindow(Vec3(-5, 0, 1.5), window_size);
  fresh.processScan(generateScan(w, at(-5, 0), ScanPattern{}), w);
  EXPECT_EQ(fresh.frontierTierAt(w_voxel), FrontierTier::kCamera);
}

TEST(FrontierDetector, NormalAwareMetricSplitsBoxCorner) {
  // Box corner at (5, 1): faces x = 5 (normal -x) and y = 1 (normal -y), seen at 6-8 m.
  SyntheticWorld w(box(Vec3(-3, -6, 0), Vec3(10, 6, 4)));
  w.addBox(Vec3(5, 1, 0.5), Vec3(7, 3, 2.5));
  FrontierDetector det(FrontierConfig{});
  det.processScan(generateScan(w, at(0, -4), ScanPattern{}), w);
  ASSERT_GE(det.clusterCount(), 2u);
  int facing_x = 0, facing_y = 0;
  for (const auto id : det.clusterIds()) {
    const auto* c = det.cluster(id);
    const bool fx = c->normal_w.dot(Vec3(-1, 0, 0)) > 0.9, fy = c->normal_w.dot(Vec3(0, -1, 0)) > 0.9;
    EXPECT_TRUE(fx || fy) << "cluster " << id << " mixes faces, normal " << c->normal_w.transpose();
    facing_x += fx;
    facing_y += fy;
  }
  EXPECT_GE(facing_x, 1);
  EXPECT_GE(facing_y, 1);

  // Distance-only clustering (lambda2 = 0) merges the two faces into one cluster.
  FrontierConfig c;
  c.cluster_lambda2 = 0.0;
  c.cluster_threshold = 0.35;
  c.cluster_max_normal_dev_deg = 180.0;
  FrontierDetector plain(c);
  plain.processScan(generateScan(w, at(0, -4), ScanPattern{}), w);
  bool merged = false;
  for (const auto id : plain.clusterIds()) {
    const auto* cl = plain.cluster(id);
    bool has_x = false, has_y = false;
    for (std::size_t i = 0; i < cl->size(); ++i) {
      has_x |= cl->normals_w[3 * i] < -0.9f;
      has_y |= cl->normals_w[3 * i + 1] < -0.9f;
    }
    merged |= has_x && has_y;
  }
  EXPECT_TRUE(merged);
}

// Two walls at 8 m, one in +x and one in -x.
struct TwoWalls {
  SyntheticWorld world{box(Vec3(-10, -5, 0), Vec3(10, 5, 4))};
  TwoWalls() {
    world.addBox(Vec3(8.0, -2, 0.5), Vec3(8.2, 2, 3.0));
    world.addBox(Vec3(-8.2, -2, 0.5), Vec3(-8.0, 2, 3.0));
  }
};

class ClusterModes : public ::testing::TestWithParam<int> {
 protected:
  static FrontierConfig config(int mode) {
    FrontierConfig c;
    c.single_update_box = mode == 1;
    c.grow_clusters_in_place = mode == 2;
    return c;
  }
};

TEST_P(ClusterModes, ClusterIdsStableAcrossScansThatDoNotTouchThem) {
  TwoWalls s;
  FrontierDetector det(config(GetParam()));
  const auto full = generateScan(s.world, at(0, 0), ScanPattern{});
  const auto first = det.processScan(full, s.world);
  ASSERT_GE(det.clusterCount(), 2u);
  std::set<std::uint32_t> plus_x;
  for (const auto& fc : first.delta.changed) if (fc.centroid_w.x() > 0) plus_x.insert(fc.id);
  ASSERT_FALSE(plus_x.empty());

  // The identical scan again: nothing changes, the version stays.
  const auto again = det.processScan(full, s.world);
  EXPECT_TRUE(again.delta.changed.empty());
  EXPECT_TRUE(again.delta.removed.empty());
  EXPECT_EQ(again.delta.version, first.delta.version);

  // Move closer to the -x wall (it becomes good), scanning only the -x half: the +x
  // clusters keep their ids and are not in the delta; the -x clusters are removed.
  auto partial = generateScan(s.world, at(-5, 0), ScanPattern{});
  std::vector<float> kept;
  for (std::size_t i = 0; i < partial.size(); ++i)
    if (partial.xyz_w[3 * i] < 0) kept.insert(kept.end(), partial.xyz_w.begin() + 3 * i, partial.xyz_w.begin() + 3 * i + 3);
  partial.xyz_w = kept;
  const auto third = det.processScan(partial, s.world);
  EXPECT_FALSE(third.delta.removed.empty());
  EXPECT_GT(third.delta.version, first.delta.version);
  for (const auto& fc : third.delta.changed) EXPECT_EQ(plus_x.count(fc.id), 0u);
  for (const auto id : third.delta.removed) EXPECT_EQ(plus_x.count(id), 0u);
  for (const auto id : plus_x) EXPECT_NE(det.cluster(id), nullptr);
  for (const auto id : det.clusterIds()) EXPECT_GT(det.cluster(id)->centroid_w.x(), 0.0);
  // fullState holds exactly the live clusters.
  const auto fs = det.fullState(42);
  EXPECT_TRUE(fs.full_state);
  EXPECT_EQ(fs.changed.size(), det.clusterCount());
  EXPECT_EQ(fs.version, det.version());
}

TEST_P(ClusterModes, ClusterDisappearsWhenObservedWell) {
  WallScene s(8.0);
  FrontierDetector det(config(GetParam()));
  const auto a = det.processScan(generateScan(s.world, at(0, 0), ScanPattern{}), s.world);
  ASSERT_GT(det.clusterCount(), 0u);
  const auto b = det.processScan(generateScan(s.world, at(5, 0), ScanPattern{}), s.world);  // 3 m away
  EXPECT_EQ(det.clusterCount(), 0u);
  EXPECT_EQ(b.delta.removed.size(), a.delta.changed.size());
  EXPECT_GT(b.stats.resolved_frontiers, 0u);
  // Ids are never reused.
  const auto c = det.processScan(generateScan(s.world, at(-3, 0), ScanPattern{}), s.world);  // 11 m
  EXPECT_TRUE(c.delta.changed.empty()) << "already good from the close view";
}

// A wall revealed in strips (new frontiers next to existing clusters every scan) ends up
// fully covered by clusters of the right tier in every reset mode.
TEST_P(ClusterModes, GrowingFrontierStaysCovered) {
  WallScene s(8.0);
  FrontierDetector det(config(GetParam()));
  const auto full = generateScan(s.world, at(0, 0), ScanPattern{});
  std::size_t voxels = 0;
  for (double ymax : {-1.0, 0.0, 1.0, 2.1}) {
    core::LidarScan part = full;
    part.xyz_w.clear();
    for (std::size_t i = 0; i < full.size(); ++i)
      if (static_cast<double>(full.xyz_w[3 * i + 1]) < ymax) part.xyz_w.insert(part.xyz_w.end(), full.xyz_w.begin() + 3 * i, full.xyz_w.begin() + 3 * i + 3);
    voxels = det.processScan(part, s.world).stats.scan_voxels;
  }
  EXPECT_EQ(countType(det, core::FrontierType::kLidar), 0u);
  EXPECT_GE(countType(det, core::FrontierType::kCamera), voxels * 9 / 10);
  const auto fs = det.fullState(0);
  std::set<std::uint32_t> ids;
  for (const auto& fc : fs.changed) EXPECT_TRUE(ids.insert(fc.id).second);
}

INSTANTIATE_TEST_SUITE_P(ResetModes, ClusterModes, ::testing::Values(0, 1, 2));

// A wall's foot with lowest_view_height_m: from a sensor at 2.5 m or higher the LiDAR
// observes nothing under 2.5 - 12 sin 7 deg = 1.04 m within its good range, so the voxels under
// it are camera frontiers from the first view (from 12.6 m, 1.5 m up: the whole wall is in the
// LiDAR's view, none of it within its good range; above 1.04 m it stays LiDAR) and the camera
// clears them from 3 m at 2.5 m; with the default (0.7 m, everything reachable) they stay
// LiDAR frontiers.
// Under this height a wall at 12 m is below the -7 deg beam of a LiDAR at 2.5 m: its foot.
const double kFootZ = 2.5 - 12.0 * std::sin(7.0 * M_PI / 180.0);
core::Pose high(double x, double z) { return core::Pose::fromYaw(Vec3(x, 0, z), 0.0); }
// Frontier voxels (any tier) of the foot.
std::size_t footVoxels(const FrontierDetector& det) {
  std::size_t n = 0;
  const VoxelGridSpec spec{det.config().voxel_size_m};
  for (const auto& [k, ty] : clusterVoxels(det)) n += spec.center(VoxelGridSpec::unpack(k)).z() < kFootZ;
  return n;
}

TEST(FrontierDetector, AWallFootTheLidarCannotReachFromTheViewpointsIsTheCamerasAlone) {
  WallScene s(14.0);
  auto count = [&](const FrontierDetector& det, core::FrontierType t, bool below) {
    std::size_t n = 0;
    const VoxelGridSpec spec{det.config().voxel_size_m};
    for (const auto& [k, ty] : clusterVoxels(det)) n += ty == t && (spec.center(VoxelGridSpec::unpack(k)).z() < kFootZ) == below;
    return n;
  };
  FrontierConfig lowest;
  lowest.lowest_view_height_m = 2.5;
  FrontierDetector def(FrontierConfig{}), low(lowest);
  for (auto* det : {&def, &low}) det->processScan(generateScan(s.world, high(1.4, 1.5), ScanPattern{}), s.world);
  const std::size_t foot = count(def, core::FrontierType::kLidar, true);
  EXPECT_GT(foot, 30u) << "the far view leaves the whole wall LiDAR-poor";
  EXPECT_EQ(count(def, core::FrontierType::kCamera, true), 0u);
  EXPECT_EQ(count(low, core::FrontierType::kLidar, true), 0u) << "no LiDAR frontier where the LiDAR cannot be good";
  EXPECT_EQ(count(low, core::FrontierType::kCamera, true), foot) << "the same voxels, the camera's";
  const auto above = static_cast<double>(count(def, core::FrontierType::kLidar, false));
  EXPECT_GT(above, 100.0);
  EXPECT_NEAR(static_cast<double>(count(low, core::FrontierType::kLidar, false)), above, 0.05 * above)
      << "above the floor the LiDAR tier is unchanged (but for clusters cut at the floor)";
  for (auto* det : {&def, &low}) det->processScan(generateScan(s.world, high(11.0, 2.5), ScanPattern{}), s.world);
  EXPECT_GT(count(def, core::FrontierType::kLidar, true), foot / 2) << "without it the foot stays a LiDAR frontier";
  EXPECT_LT(count(low, core::FrontierType::kCamera, true) + count(low, core::FrontierType::kLidar, true), foot / 10)
      << "the camera saw the foot from 3 m";
  FrontierConfig bad;
  bad.lowest_view_height_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FrontierDetector{bad}, std::invalid_argument);
}

// lidar_reach_m: the LiDAR counted on from 6 m instead of its 12 m good range, so from 2.5 m
// every surface under 2.5 - 6 sin 7 deg = 1.77 m is the camera's: the same voxels as the
// default's LiDAR frontiers there, now camera frontiers; above it the LiDAR tier as before.
TEST(FrontierDetector, TheLidarReachSetsWhereTheCamerasTierBegins) {
  WallScene s(14.0);
  const double floor_z = 2.5 - 6.0 * std::sin(7.0 * M_PI / 180.0);
  FrontierConfig reach;
  reach.lowest_view_height_m = 2.5;
  reach.lidar_reach_m = 6.0;
  FrontierDetector def(FrontierConfig{}), near(reach);
  for (auto* det : {&def, &near}) det->processScan(generateScan(s.world, high(1.4, 1.5), ScanPattern{}), s.world);
  auto count = [&](const FrontierDetector& det, core::FrontierType t, bool below) {
    std::size_t n = 0;
    const VoxelGridSpec spec{det.config().voxel_size_m};
    for (const auto& [k, ty] : clusterVoxels(det)) n += ty == t && (spec.center(VoxelGridSpec::unpack(k)).z() < floor_z) == below;
    return n;
  };
  const std::size_t low = count(def, core::FrontierType::kLidar, true);
  EXPECT_GT(low, 100u) << "the far view leaves the wall under 1.77 m LiDAR-poor";
  EXPECT_EQ(count(near, core::FrontierType::kLidar, true), 0u);
  EXPECT_EQ(count(near, core::FrontierType::kCamera, true), low);
  const auto above = static_cast<double>(count(def, core::FrontierType::kLidar, false));
  EXPECT_GT(above, 30.0);
  EXPECT_NEAR(static_cast<double>(count(near, core::FrontierType::kLidar, false)), above, 0.1 * above);
  FrontierConfig bad;
  bad.lidar_reach_m = -1.0;
  EXPECT_THROW(FrontierDetector{bad}, std::invalid_argument);
}

// The sliding map often holds no cell of a low surface the LiDAR met only a few times from far
// (2 hits per cell to occupy): the camera's re-check still sees it when its line is free in the
// map, and does not when the map blocks that line.
TEST(FrontierDetector, TheCameraResolvesALowSurfaceTheMapDoesNotHold) {
  WallScene s(14.0);
  // The map: the wall above the foot only; `blocked` adds a slab between the robot and the foot.
  auto map = [&](bool blocked) {
    SyntheticWorld m{box(Vec3(-5, -5, 0), Vec3(16, 5, 4))};
    m.addBox(Vec3(14.0, -2, kFootZ + 0.4), Vec3(14.2, 2, 3.0));
    if (blocked) m.addBox(Vec3(13.2, -2.5, 0.0), Vec3(13.4, 2.5, kFootZ + 0.3));
    return m;
  };
  FrontierConfig cfg;
  cfg.lowest_view_height_m = 2.5;
  for (const bool blocked : {false, true}) {
    SCOPED_TRACE(blocked ? "map blocks the line" : "map lacks the surface");
    const SyntheticWorld grid = map(blocked);
    FrontierDetector det(cfg);
    det.processScan(generateScan(s.world, high(1.4, 1.5), ScanPattern{}), grid);
    const std::size_t foot = footVoxels(det);
    EXPECT_GT(foot, 30u) << "the far view leaves the foot to the camera";
    const auto up = det.processScan(generateScan(s.world, high(11.0, 2.5), ScanPattern{}), grid);
    if (blocked) {
      EXPECT_GT(footVoxels(det), foot / 2) << "the map's slab hides the foot";
      EXPECT_GT(up.stats.nearby_occluded, 0u);
    } else {
      EXPECT_LT(footVoxels(det), foot / 10) << "the camera saw the foot from 3 m";
      EXPECT_GT(up.stats.nearby_resolved, 0u);
    }
    EXPECT_EQ(up.stats.nearby_not_in_grid, 0u) << "camera clusters need no LiDAR re-check";
  }
}

// A camera frontier the window dropped from M_obs while the robot was away (its cluster stays in
// L_clu) is re-checked when the robot comes back within r_camera, though no return hits it again.
TEST(FrontierDetector, ACameraFrontierLeftBehindIsReCheckedOnReturn) {
  WallScene s(14.0);
  FrontierConfig cfg;
  cfg.lowest_view_height_m = 2.5;
  for (const bool recheck : {true, false}) {
    SCOPED_TRACE(recheck ? "re-check on" : "re-check off");
    cfg.recheck_nearby_clusters = recheck;
    FrontierDetector det(cfg);
    det.processScan(generateScan(s.world, high(1.4, 1.5), ScanPattern{}), s.world);
    const std::size_t foot = footVoxels(det);
    ASSERT_GT(foot, 30u);
    // Away: the window no longer holds the wall, M_obs forgets it, L_clu keeps it.
    s.world.setWindow(box(Vec3(-5, -5, 0), Vec3(5, 5, 4)));
    const auto away = det.processScan(generateScan(s.world, high(0.0, 2.5), ScanPattern{}), s.world);
    EXPECT_GT(away.stats.pruned_voxels, foot);
    EXPECT_EQ(footVoxels(det), foot) << "the clusters outlive the window";
    // Back, 3 m from the foot, which the -7 deg beam does not hit from here.
    s.world.setWindow(box(Vec3(-5, -5, 0), Vec3(16, 5, 4)));
    const auto back = det.processScan(generateScan(s.world, high(11.0, 2.5), ScanPattern{}), s.world);
    if (recheck) {
      EXPECT_GT(back.stats.nearby_readmitted, foot / 2);
      EXPECT_LT(footVoxels(det), foot / 10) << "the camera saw the foot from 3 m";
    } else {
      EXPECT_EQ(back.stats.nearby_readmitted, 0u);
      EXPECT_GT(footVoxels(det), foot / 2) << "without the re-check nothing looks at it again";
    }
  }
}

// A re-entered voxel the history resolves (a pose of the history saw it well) is decided: the
// in-place re-check against the current pose does not look at it again (nor count it out of view).
TEST(FrontierDetector, AReEnteredVoxelTheHistoryResolvedIsNotReCheckedAgain) {
  WallScene s(14.0);
  FrontierConfig cfg;
  cfg.lowest_view_height_m = 2.5;
  FrontierDetector det(cfg);
  det.processScan(generateScan(s.world, high(1.4, 1.5), ScanPattern{}), s.world);
  const std::size_t foot = footVoxels(det);
  ASSERT_GT(foot, 30u);
  s.world.setWindow(box(Vec3(-5, -5, 0), Vec3(5, 5, 4)));
  det.processScan(generateScan(s.world, high(0.0, 2.5), ScanPattern{}), s.world);
  s.world.setWindow(box(Vec3(-5, -5, 0), Vec3(16, 5, 4)));
  ASSERT_TRUE(det.addHistoryPose(high(11.0, 2.5)));  // the history holds the return pose
  const auto back = det.processScan(generateScan(s.world, high(11.0, 2.5), ScanPattern{}), s.world);
  EXPECT_GT(back.stats.nearby_readmitted, foot / 2);
  EXPECT_EQ(back.stats.readmitted_by_history, back.stats.nearby_readmitted) << "the history pose saw them all";
  EXPECT_EQ(back.stats.nearby_rechecked, 0u);
  EXPECT_EQ(back.stats.nearby_out_of_view, 0u);
  EXPECT_LT(footVoxels(det), foot / 10);
}

TEST(FrontierDetector, NaNPointsDroppedAndCounted) {
  WallScene s(8.0);
  const auto clean = generateScan(s.world, at(0, 0), ScanPattern{});
  auto dirty = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (float v : {nan, inf}) dirty.xyz_w.insert(dirty.xyz_w.end(), {v, 0.0f, 1.0f});
  dirty.xyz_w.insert(dirty.xyz_w.end(), {1.0f, nan, 1.0f});
  FrontierDetector a(FrontierConfig{}), b(FrontierConfig{});
  const auto ua = a.processScan(clean, s.world);
  const auto ub = b.processScan(dirty, s.world);
  EXPECT_EQ(ub.stats.dropped_nonfinite, 3u);
  EXPECT_EQ(ua.stats.dropped_nonfinite, 0u);
  EXPECT_EQ(ub.stats.input_points, ua.stats.input_points + 3);
  EXPECT_EQ(clusterVoxels(a), clusterVoxels(b));
}

TEST(FrontierDetector, BadPoseAndEmptyScanAreHandled) {
  WallScene s(8.0);
  FrontierDetector det(FrontierConfig{});
  auto scan = generateScan(s.world, at(0, 0), ScanPattern{});
  scan.sensor_pose_w.position.x() = std::numeric_limits<double>::quiet_NaN();
  const auto r = det.processScan(scan, s.world);
  EXPECT_TRUE(r.stats.rejected);
  EXPECT_EQ(det.clusterCount(), 0u);
  EXPECT_EQ(det.history().size(), 0u);
  core::LidarScan empty;
  empty.sensor_pose_w = at(0, 0);
  const auto e = det.processScan(empty, s.world);
  EXPECT_FALSE(e.stats.rejected);
  EXPECT_EQ(e.stats.scan_voxels, 0u);
  EXPECT_TRUE(e.delta.changed.empty());
  EXPECT_EQ(det.history().size(), 1u);  // the pose is still history
  core::LidarScan ragged;
  ragged.sensor_pose_w = at(0, 0);
  ragged.xyz_w = {1.0f, 2.0f};
  EXPECT_TRUE(det.processScan(ragged, s.world).stats.rejected);
}

TEST(FrontierDetector, HistorySampling) {
  FrontierDetector det(FrontierConfig{});
  EXPECT_TRUE(det.addHistoryPose(at(0, 0)));
  EXPECT_FALSE(det.addHistoryPose(at(0.1, 0)));         // 0.1 m
  EXPECT_TRUE(det.addHistoryPose(at(0.25, 0)));         // 0.25 m
  EXPECT_FALSE(det.addHistoryPose(at(0.25, 0, 0.1)));   // 5.7 deg
  EXPECT_TRUE(det.addHistoryPose(at(0.25, 0, 0.2)));    // 11.5 deg
  core::Pose bad = at(0, 0);
  bad.position.z() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(det.addHistoryPose(bad));
  EXPECT_EQ(det.history().size(), 3u);
  const auto m = det.memory();
  EXPECT_GT(m.hist_tree_bytes, 3 * sizeof(float) * 3);
  EXPECT_GE(m.hist_orientation_bytes, 3 * 16u);
}

TEST(FrontierDetector, GlobalVariantMatchesLocalOnSmallStaticScene) {
  SyntheticWorld w(box(Vec3(-10, -10, 0), Vec3(10, 10, 4)));
  w.addBox(Vec3(4, -3, 0.0), Vec3(4.4, 3, 2.5));
  w.addBox(Vec3(-6, 2, 0.0), Vec3(-4, 4, 3.0));
  w.addCylinder(2, 5, 0.3, 0.0, 4.0);
  w.addCylinder(-3, -5, 0.4, 0.0, 4.0);
  w.addBox(Vec3(-10, -10, -0.2), Vec3(10, 10, 0.0));  // floor
  FrontierConfig lc, gc;
  gc.mode = FrontierMode::kGlobalMap;
  FrontierDetector local(lc), global(gc);
  const std::vector<core::Pose> path = {at(0, 0), at(0.3, 0.2, 0.3), at(0.6, 0.4, 0.6), at(1.0, 0.4, 0.9)};
  std::uint32_t seed = 1;
  for (const auto& p : path) {
    ScanPattern pat;
    pat.seed = seed++;
    const auto scan = generateScan(w, p, pat);
    local.processScan(scan, w);
    global.processScan(scan, w);
  }
  const auto lv = clusterVoxels(local), gv = clusterVoxels(global);
  ASSERT_GT(lv.size(), 50u);
  EXPECT_EQ(lv, gv);
  EXPECT_EQ(local.clusterCount(), global.clusterCount());
}

TEST(PoseHistory, MemoryCountsEachPoseOnce) {
  // 13k poses (a 2.6 km flight at 0.2 m): positions (12 B), the tree's index array (4 B) and
  // its nodes (32-pose leaves), each array grown by a quarter: at least 16 B per pose, at most
  // 24 (the dynamic index this replaced held 38; counting the whole dataset once per sub-tree
  // said 117).
  PoseHistory h(0.2, 10.0);
  for (int i = 0; i < 13000; ++i) h.maybeAppend(at(0.25 * i * std::cos(i * 1e-3), 0.25 * i * std::sin(i * 1e-3)));
  ASSERT_EQ(h.size(), 13000u);
  const double per_pose = static_cast<double>(h.treeMemoryBytes()) / 13000.0;
  std::cout << "T_hist bytes per pose: " << per_pose << std::endl;
  EXPECT_GE(per_pose, 16.0);
  EXPECT_LE(per_pose, 24.0);
  EXPECT_LE(static_cast<double>(h.orientationMemoryBytes()) / 13000.0, 5.0);  // 4 B per pose, a quarter spare at most
  std::vector<std::uint32_t> near;
  h.radiusSearch(h.position(6000), 1.0, near);
  EXPECT_FALSE(near.empty());
  EXPECT_EQ(near.front(), 6000u);
}

TEST(PoseHistory, RadiusSearchFindsTreeAndTailPosesNearestFirst) {
  // The tree holds the poses up to its last rebuild, the newest (< kTail) are scanned: a
  // search must return the same set as brute force at every size, nearest first.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  PoseHistory h(0.2, 10.0);
  std::vector<Vec3> pts;
  std::vector<std::uint32_t> got;
  for (int i = 0; i < 700; ++i) {
    const Vec3 p(u(rng), u(rng), 0.5 * u(rng));
    ASSERT_TRUE(h.append(core::Pose{p, core::Quat::Identity()}));
    pts.push_back(p.cast<float>().cast<double>());
    if (i % 37 != 0 && i != 699) continue;
    for (int k = 0; k < 20; ++k) {
      const Vec3 q(u(rng), u(rng), u(rng) * 0.5);
      h.radiusSearch(q, 2.5, got);
      std::vector<std::uint32_t> want;
      for (std::size_t j = 0; j < pts.size(); ++j)
        if ((pts[j] - q).squaredNorm() <= 2.5 * 2.5 * (1 + 1e-6)) want.push_back(static_cast<std::uint32_t>(j));
      std::vector<std::uint32_t> sorted = got;
      std::sort(sorted.begin(), sorted.end());
      ASSERT_EQ(sorted, want) << "after " << i + 1 << " poses";
      for (std::size_t j = 1; j < got.size(); ++j)
        ASSERT_LE((pts[got[j - 1]] - q).squaredNorm(), (pts[got[j]] - q).squaredNorm() + 1e-6);
    }
  }
}

TEST(PoseHistory, OrientationsKeepTheirRotationWithinAFifthOfADegree) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  PoseHistory h(0.2, 10.0);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    core::Quat q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    if (i == 0) q = core::Quat::Identity();
    if (i == 1) q = core::Quat(0.0, 0.0, 0.0, -1.0);  // -identity: the same rotation
    ASSERT_TRUE(h.append(core::Pose{Vec3(i, 0, 0), q}));
    worst = std::max(worst, h.orientation(static_cast<std::uint32_t>(i)).angularDistance(q));
    EXPECT_NEAR(h.orientation(static_cast<std::uint32_t>(i)).norm(), 1.0, 1e-12);
  }
  std::cout << "M_hist worst rotation error: " << worst * 180.0 / M_PI << " deg" << std::endl;
  EXPECT_LT(worst, 0.2 * M_PI / 180.0);
}

TEST(FrontierDetector, RestoreStateKeepsClustersAndContinuesIds) {
  // A wall at 12.5 m leaves LiDAR frontier clusters; a restarted detector restored from the
  // full state holds the same clusters, and clusters it creates later get fresh ids.
  WallScene s(12.5);
  FrontierDetector det(FrontierConfig{});
  det.processScan(generateScan(s.world, at(0, 0), ScanPattern{}), s.world);
  ASSERT_GT(det.clusterCount(), 0u);
  const core::FrontierClusterDelta state = det.fullState(1);
  FrontierDetector restarted(FrontierConfig{});
  restarted.restoreState(state);
  EXPECT_EQ(restarted.clusterIds(), det.clusterIds());
  EXPECT_EQ(clusterVoxels(restarted), clusterVoxels(det));
  EXPECT_EQ(restarted.version(), det.version());
  const auto ids = det.clusterIds();
  const std::uint32_t max_id = *std::max_element(ids.begin(), ids.end());
  // A second wall seen from a new pose: new clusters, all with ids above the restored ones.
  SyntheticWorld w2{box(Vec3(-20, -5, 0), Vec3(16, 5, 4))};
  w2.addBox(Vec3(-12.7, -2, 0.5), Vec3(-12.5, 2, 3.0));
  const auto up = restarted.processScan(generateScan(w2, at(0, 0, M_PI), ScanPattern{}), w2);
  std::size_t fresh = 0;
  for (const auto& c : up.delta.changed) {
    if (std::find(ids.begin(), ids.end(), c.id) == ids.end()) {
      EXPECT_GT(c.id, max_id);
      ++fresh;
    }
  }
  EXPECT_GT(fresh, 0u);
  // Only before the first scan; only a well-formed full state.
  EXPECT_THROW(restarted.restoreState(state), std::logic_error);
  FrontierDetector fresh_det(FrontierConfig{});
  core::FrontierClusterDelta bad = state;
  bad.full_state = false;
  EXPECT_THROW(fresh_det.restoreState(bad), std::invalid_argument);
  bad = state;
  bad.changed.front().normals_w.pop_back();
  EXPECT_THROW(fresh_det.restoreState(bad), std::invalid_argument);
  bad = state;
  bad.changed.push_back(bad.changed.front());
  EXPECT_THROW(fresh_det.restoreState(bad), std::invalid_argument);
  // History: saved poses are taken as they are (no spacing test), non-finite ones skipped;
  // only before the first scan.
  core::Pose nan_pose = at(1, 1);
  nan_pose.position.x() = std::nan("");
  EXPECT_EQ(fresh_det.restoreHistory({at(0, 0), at(0.05, 0), nan_pose}), 2u);
  EXPECT_EQ(fresh_det.history().size(), 2u);
  EXPECT_THROW(restarted.restoreHistory({at(0, 0)}), std::logic_error);
}

}  // namespace
}  // namespace slider::frontier
