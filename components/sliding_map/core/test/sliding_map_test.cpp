#include "slider/sliding_map/sliding_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "slider/map/grid_replica.h"
#include "synthetic_scene.h"

namespace slider::sliding_map {
namespace {

using map::GridReplica;
using map::UpdateStatus;

SlidingMapConfig smallConfig() {
  SlidingMapConfig c;
  c.window_size_m = Vec3(12, 12, 5);
  c.inflation_radius_m = 0.2;
  c.slide_threshold_m = 0.5;
  c.max_range_m = 8.0;
  return c;
}

core::LidarScan scanOf(const Vec3& origin, const std::vector<Vec3>& pts) {
  core::LidarScan s;
  s.sensor_pose_w.position = origin;
  for (const Vec3& p : pts)
    s.xyz_w.insert(s.xyz_w.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  return s;
}

// Same cells, same inflation counts, same window.
void expectSameGrid(const SlidingMap& src, const GridReplica& rep) {
  ASSERT_TRUE(rep.hasMap());
  const map::OccupancyGrid& a = src.grid();
  const map::OccupancyGrid& b = *rep.grid();
  ASSERT_EQ(a.index().center(), b.index().center());
  ASSERT_EQ(a.index().size(), b.index().size());
  EXPECT_EQ(a.occupiedCells(), b.occupiedCells());
  const map::IndexBox w = a.index().window();
  std::size_t diff = 0, inflated = 0;
  Vec3i i;
  for (i.x() = w.min.x(); i.x() <= w.max.x(); ++i.x())
    for (i.y() = w.min.y(); i.y() <= w.max.y(); ++i.y())
      for (i.z() = w.min.z(); i.z() <= w.max.z(); ++i.z()) {
        const auto ca = a.inflationCount(i);
        if (ca != b.inflationCount(i)) ++diff;
        if (ca != 0) ++inflated;
      }
  EXPECT_EQ(diff, 0U);
  EXPECT_GT(inflated, a.occupiedCount());
}

TEST(SlidingMapConfig, ValidateNamesTheField) {
  auto expectThrowNaming = [](SlidingMapConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SlidingMapConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.windowCells(), Vec3i(301, 301, 81));
  auto m = c; m.resolution_m = 0; expectThrowNaming(m, "resolution_m");
  m = c; m.window_size_m.z() = std::numeric_limits<double>::quiet_NaN(); expectThrowNaming(m, "window_size_m");
  m = c; m.inflation_radius_m = -1; expectThrowNaming(m, "inflation_radius_m");
  m = c; m.slide_threshold_m = 5.0; expectThrowNaming(m, "slide_threshold_m");
  m = c; m.hits_to_occupy = 0; expectThrowNaming(m, "hits_to_occupy");
  m = c; m.misses_to_clear = -1; expectThrowNaming(m, "misses_to_clear");
  m = c; m.min_range_m = 20; expectThrowNaming(m, "min_range_m");
  m = c; m.point_store.leaf_m = 0; expectThrowNaming(m, "point_store.leaf_m");
  EXPECT_THROW(SlidingMap{m}, std::invalid_argument);
}

TEST(SlidingMap, BadPointsAreDroppedAndCounted) {
  SlidingMap map(smallConfig());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  core::LidarScan s = scanOf(Vec3(0, 0, 1), {Vec3(2, 0, 1), Vec3(0.05, 0, 1), Vec3(7.9, 0.5, 1), Vec3(3, 3, 0.5)});
  s.xyz_w.insert(s.xyz_w.end(), {nan, 1.0f, 1.0f, 1.0f, std::numeric_limits<float>::infinity(), 1.0f});
  s.xyz_w.insert(s.xyz_w.end(), {1.0f, 1.0f, 3.2f});  // above the 5 m window (z in [-1.5, 3.5) ok)...
  s.xyz_w.insert(s.xyz_w.end(), {1.0f, 1.0f, 3.8f});  // ...this one is outside it
  s.max_range_m = 7.5f;                                // tighter than the config: 7.9 m dropped
  const ScanInsertStats st = map.insertScan(s);
  EXPECT_FALSE(st.rejected);
  EXPECT_EQ(st.points_in, 8U);
  EXPECT_EQ(st.dropped_nan, 2U);
  EXPECT_EQ(st.dropped_too_close, 1U);
  EXPECT_EQ(st.dropped_out_of_range, 1U);
  EXPECT_EQ(st.dropped_out_of_window, 1U);
  EXPECT_EQ(st.points_used, 3U);
  EXPECT_EQ(st.points_used + st.dropped_nan + st.dropped_too_close + st.dropped_out_of_range + st.dropped_out_of_window,
            st.points_in);
  // NaN pose: the whole scan is rejected, nothing changes
  core::LidarScan bad = scanOf(Vec3(nan, 0, 0), {Vec3(2, 0, 1)});
  const ScanInsertStats sb = map.insertScan(bad);
  EXPECT_TRUE(sb.rejected);
  EXPECT_FALSE(sb.reason.empty());
  core::LidarScan ragged = scanOf(Vec3(0, 0, 1), {Vec3(2, 0, 1)});
  ragged.xyz_w.pop_back();
  EXPECT_TRUE(map.insertScan(ragged).rejected);
  EXPECT_TRUE(map.insertScan(core::LidarScan{}).points_in == 0);  // empty scan: fine, nothing
}

TEST(SlidingMap, HitCountingNeedsNScans) {
  auto cfg = smallConfig();
  cfg.hits_to_occupy = 3;
  SlidingMap map(cfg);
  const Vec3 o(0, 0, 1), p(2.05, 0.05, 1.05);
  const Vec3i c = map.index().toGlobal(p);
  for (int k = 0; k < 2; ++k) {
    // many points in one cell within one scan count once
    const auto st = map.insertScan(scanOf(o, {p, p, p + Vec3(0.01, 0.01, 0.01)}));
    EXPECT_EQ(st.cells_hit, 1U);
    EXPECT_FALSE(map.grid().occupiedAt(c));
  }
  EXPECT_EQ(map.insertScan(scanOf(o, {p})).cells_occupied, 1U);
  EXPECT_TRUE(map.grid().occupiedAt(c));
  EXPECT_TRUE(map.grid().inflatedAt(c + Vec3i(2, 0, 0)));
}

TEST(SlidingMap, MissCountingClearsAfterMMisses) {
  auto cfg = smallConfig();
  cfg.hits_to_occupy = 1;
  cfg.misses_to_clear = 2;
  SlidingMap map(cfg);
  const Vec3 o(0.05, 0.05, 1.05), p(2.05, 0.05, 1.05), far(4.05, 0.05, 1.05);
  const Vec3i c = map.index().toGlobal(p);
  map.insertScan(scanOf(o, {p}));
  map.insertScan(scanOf(o, {p}));  // saturated: cap = 1 + 2 - 1 = 2
  ASSERT_TRUE(map.grid().occupiedAt(c));
  auto st = map.insertScan(scanOf(o, {far}));  // ray passes through c: 1 miss
  EXPECT_GT(st.cells_missed, 10U);
  EXPECT_TRUE(map.grid().occupiedAt(c));
  st = map.insertScan(scanOf(o, {far}));
  EXPECT_EQ(st.cells_cleared, 1U);
  EXPECT_FALSE(map.grid().occupiedAt(c));
  const auto u = map.takeUpdate(0, false);
  // c was added and removed since the last update: no net change for c; far is added
  EXPECT_EQ(u.occupied_removed.size(), 0U);
  EXPECT_EQ(u.occupied_added, (std::vector<std::int32_t>{40, 0, 10}));
}

TEST(SlidingMap, SlidesOnlyPastThresholdAndClearsLeavingCells) {
  SlidingMap map(smallConfig());
  EXPECT_TRUE(map.updatePosition(Vec3(-20.3, -7.1, -2.0)).slid);  // first position always centres
  EXPECT_EQ(map.index().center(), Vec3i(-203, -71, -20));
  EXPECT_FALSE(map.updatePosition(Vec3(-20.6, -7.1, -2.0)).slid);  // 0.3 m < threshold
  const Vec3 o(-20.3, -7.1, -2.0), wall(-25.5, -7.1, -2.0);   // 5.2 m behind in x
  map.insertScan(scanOf(o, {wall}));
  map.insertScan(scanOf(o, {wall}));
  const Vec3i c = map.index().toGlobal(wall);
  ASSERT_TRUE(map.grid().occupiedAt(c));
  EXPECT_EQ(map.pointStore().size(), 1U);
  const SlideStats s = map.updatePosition(Vec3(-19.0, -7.1, -2.0));  // window x now [-24.0, -13.9]
  EXPECT_TRUE(s.slid);
  EXPECT_EQ(s.cells_cleared, 1U);
  EXPECT_EQ(s.points_removed, 1U);
  EXPECT_FALSE(map.grid().occupiedAt(c));
  EXPECT_EQ(map.grid().occupiedCount(), 0U);
  EXPECT_EQ(map.pointStore().size(), 0U);
  // a non-finite position is ignored
  EXPECT_FALSE(map.updatePosition(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0)).slid);
}

TEST(SlidingMap, GlobalPointStoreKeepsPointsTheWindowLeftWithoutDuplicates) {
  SlidingMapConfig cfg = smallConfig();
  cfg.point_store_global = true;
  SlidingMap map(cfg);
  const Vec3 o(-20.3, -7.1, -2.0), wall(-25.5, -7.1, -2.0);
  map.updatePosition(o);
  map.insertScan(scanOf(o, {wall}));
  const SlideStats s = map.updatePosition(Vec3(-19.0, -7.1, -2.0));  // the wall leaves the window
  EXPECT_TRUE(s.slid);
  EXPECT_EQ(s.points_removed, 0U);
  EXPECT_EQ(map.grid().occupiedCount(), 0U);   // the grid still slides
  EXPECT_EQ(map.pointStore().size(), 1U);
  map.updatePosition(o);                       // back: the wall's cell is new to the grid
  map.insertScan(scanOf(o, {wall}));
  EXPECT_EQ(map.pointStore().size(), 1U);      // the same voxel is not stored twice
}

// Brute-force inflation count of every cell near the occupied ones.
void expectInflationBruteForce(const map::OccupancyGrid& g) {
  const auto occ = g.occupiedCells();
  const double r = g.inflationRadius() / g.index().resolution();
  const int k = static_cast<int>(std::floor(r + 1e-9)) + 1;
  const map::IndexBox w = g.index().window();
  std::size_t checked = 0, wrong = 0;
  for (const Vec3i& c : occ) {
    Vec3i d;
    for (d.x() = -k; d.x() <= k; ++d.x())
      for (d.y() = -k; d.y() <= k; ++d.y())
        for (d.z() = -k; d.z() <= k; ++d.z()) {
          const Vec3i n = c + d;
          std::uint32_t expect = 0;
          if (w.contains(n))
            for (const Vec3i& o : occ)
              if ((o - n).cast<double>().squaredNorm() <= r * r + 1e-9) ++expect;
          ++checked;
          if (g.inflationCount(n) != expect) ++wrong;
        }
  }
  EXPECT_EQ(wrong, 0U) << "of " << checked;
}

TEST(SlidingMap, InflationCorrectAtWindowEdges) {
  auto cfg = smallConfig();
  cfg.hits_to_occupy = 1;
  cfg.max_range_m = 13.0;
  cfg.inflation_radius_m = 0.3;
  SlidingMap map(cfg);
  const Vec3 o(-0.05, 0.05, -0.05);
  map.updatePosition(o);
  const map::IndexBox w = map.index().window();
  std::vector<Vec3> pts;
  for (const Vec3i& c : {w.min, w.max, Vec3i(w.min.x(), 0, 0), Vec3i(0, w.max.y(), w.min.z()),
                         Vec3i(w.max.x() - 1, 3, 0), Vec3i(w.max.x() - 2, 4, 1), Vec3i(w.max.x() - 4, -3, 0)})
    pts.push_back(map.index().cellCenter(c));
  const auto st = map.insertScan(scanOf(o, pts));
  ASSERT_EQ(st.points_used, pts.size());
  expectInflationBruteForce(map.grid());
  // the cell just inside the +x face inflates only inside the window
  EXPECT_EQ(map.grid().inflationCount(Vec3i(w.max.x() + 1, 3, 0)), 0U);
  // slide +x by 2 cells (threshold 0.5 m is not reached: force it with a bigger move and back)
  map.updatePosition(o + Vec3(0.6, 0.0, 0.0));
  ASSERT_EQ(map.index().center().x(), 5);
  // cells that entered at the +x face now count the occupied cells near the old face
  EXPECT_GT(map.grid().inflationCount(Vec3i(w.max.x() + 1, 3, 0)), 0U);
  expectInflationBruteForce(map.grid());
  map.updatePosition(o + Vec3(-1.2, 0.7, 0.8));
  expectInflationBruteForce(map.grid());
}

struct FlightCase {
  int hits_to_occupy;
  int misses_to_clear;
  int max_update_interval;  // scans between updates: random in [1, this]
  double noise_fraction;    // random points in free space (cleared again by misses)
};

void flyAndCompare(const FlightCase& fc, int scans, std::size_t rays) {
  auto cfg = smallConfig();
  cfg.hits_to_occupy = fc.hits_to_occupy;
  cfg.misses_to_clear = fc.misses_to_clear;
  SlidingMap map(cfg);
  GridReplica replica;
  const testing::SyntheticScene scene(40.0, 220, 60, 5);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-38.0, 38.0), uz(0.8, 2.5), unit(0.0, 1.0);
  Vec3 pos(-30.0, -30.0, 1.5), goal(u(rng), u(rng), uz(rng));
  core::MapUpdate first = map.takeUpdate(0, true);  // the only keyframe
  ASSERT_TRUE(replica.applyUpdate(first).ok());
  std::size_t slides = 0, removed_total = 0, added_total = 0;
  int since_update = 0, next_update = 1;
  for (int k = 0; k < scans; ++k) {
    if ((goal - pos).norm() < 0.5) goal = Vec3(u(rng), u(rng), uz(rng));
    pos += (goal - pos).normalized() * 0.2;
    core::LidarScan s = scene.scan(pos, rays, 8.0, rng, k);
    const auto n_noise = static_cast<std::size_t>(fc.noise_fraction * static_cast<double>(s.size()));
    for (std::size_t j = 0; j < n_noise; ++j) {
      const Vec3 q = pos + Vec3(unit(rng) * 8 - 4, unit(rng) * 8 - 4, unit(rng) * 2 - 1);
      s.xyz_w.insert(s.xyz_w.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
    }
    const auto st = map.insertScan(s);
    ASSERT_FALSE(st.rejected);
    slides += st.slid ? 1 : 0;
    if (++since_update >= next_update) {
      const core::MapUpdate d = map.takeUpdate(k, false);
      added_total += d.occupied_added.size() / 3;
      removed_total += d.occupied_removed.size() / 3;
      const auto r = replica.applyUpdate(d);
      ASSERT_TRUE(r.ok()) << r.reason;
      since_update = 0;
      next_update = 1 + static_cast<int>(rng() % static_cast<unsigned>(fc.max_update_interval));
    }
    if (since_update == 0 && k % 250 == 0) {
      EXPECT_EQ(map.grid().occupiedCells(), replica.occupiedCells()) << "scan " << k;
    }
  }
  const core::MapUpdate last = map.takeUpdate(scans, false);
  ASSERT_TRUE(replica.applyUpdate(last).ok());
  EXPECT_GT(slides, 100U);
  EXPECT_GT(added_total, 10000U);
  if (fc.misses_to_clear > 0) {
    EXPECT_GT(removed_total, 100U);
  }
  expectSameGrid(map, replica);
  expectInflationBruteForce(*replica.grid());
  // every stored point lies in the window
  const core::Aabb b = map.index().bounds();
  for (const auto& p : map.pointStore().points()) ASSERT_TRUE(b.contains(p.cast<double>()));
  EXPECT_GT(map.pointStore().size(), 300U);
}

TEST(SlidingMapReplica, EqualAfterLongRandomFlightHitsOnly) { flyAndCompare({2, 0, 1, 0.0}, 2500, 800); }
TEST(SlidingMapReplica, EqualAfterLongRandomFlightWithMissesAndSparseUpdates) {
  flyAndCompare({1, 2, 4, 0.02}, 1500, 600);
}

TEST(SlidingMapReplica, KeyframeRebuildsALateJoiner) {
  SlidingMap map(smallConfig());
  const testing::SyntheticScene scene(20.0, 60, 10, 3);
  std::mt19937 rng(1);
  GridReplica early, late;
  ASSERT_TRUE(early.applyUpdate(map.takeUpdate(0, true)).ok());
  for (int k = 0; k < 60; ++k) {
    map.insertScan(scene.scan(Vec3(-5.0 + 0.15 * k, 2.0, 1.2), 800, 8.0, rng, k));
    const auto d = map.takeUpdate(k, false);
    ASSERT_TRUE(early.applyUpdate(d).ok());
    EXPECT_EQ(late.applyUpdate(d).status, UpdateStatus::kNeedsKeyframe);
  }
  const auto kf = map.takeUpdate(100, true);
  ASSERT_TRUE(early.applyUpdate(kf).ok());
  ASSERT_TRUE(late.applyUpdate(kf).ok());
  expectSameGrid(map, late);
  EXPECT_EQ(early.occupiedCells(), late.occupiedCells());
  // a dropped delta is detected
  map.insertScan(scene.scan(Vec3(4.0, 2.0, 1.2), 800, 8.0, rng, 101));
  (void)map.takeUpdate(101, false);  // lost
  map.insertScan(scene.scan(Vec3(4.2, 2.0, 1.2), 800, 8.0, rng, 102));
  EXPECT_EQ(late.applyUpdate(map.takeUpdate(102, false)).status, UpdateStatus::kNeedsKeyframe);
  EXPECT_FALSE(late.synced());
}

TEST(SlidingMap, MemoryIsReportedPerStructure) {
  SlidingMap map(SlidingMapConfig{});
  const auto m = map.memoryBytes();
  EXPECT_EQ(m.occupancy_bytes, (301UL * 301 * 81 + 63) / 64 * 8);
  EXPECT_GE(m.inflation_bytes, 301UL * 301 * 81);
  EXPECT_GE(m.counters_bytes, 301UL * 301 * 81);
  EXPECT_EQ(m.total(), m.gridTotal() + m.point_store.total());
}

}  // namespace
}  // namespace slider::sliding_map
