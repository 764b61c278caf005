#include "slider/map/grid_replica.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <stdexcept>

namespace slider::map {
namespace {

core::MapUpdate base(std::uint32_t seq, bool keyframe) {
  core::MapUpdate u;
  u.seq = seq;
  u.keyframe = keyframe;
  u.resolution_m = 0.1;
  u.window_size_i = Vec3i(21, 21, 11);
  u.window_center_i = Vec3i(-3, 2, 0);
  u.inflation_radius_m = 0.2;
  return u;
}
void add(std::vector<std::int32_t>& v, const Vec3i& c) { v.insert(v.end(), {c.x(), c.y(), c.z()}); }

TEST(GridReplica, EmptyBeforeKeyframeAndDeltaNeedsKeyframe) {
  GridReplica r;
  EXPECT_FALSE(r.hasMap());
  EXPECT_FALSE(r.isOccupied(Vec3(0, 0, 0)));
  EXPECT_TRUE(r.windowBounds().empty());
  EXPECT_TRUE(r.lineFree(Vec3::Zero(), Vec3::Ones(), true));
  auto d = base(5, false);
  add(d.occupied_added, Vec3i(-3, 2, 0));
  EXPECT_EQ(r.applyUpdate(d).status, UpdateStatus::kNeedsKeyframe);
  EXPECT_FALSE(r.isOccupied(Vec3i(-3, 2, 0)));
}

TEST(GridReplica, KeyframeThenDeltasThenGap) {
  GridReplica r;
  auto k = base(10, true);
  add(k.occupied_added, Vec3i(-3, 2, 0));
  add(k.occupied_added, Vec3i(-13, 12, 5));  // corner of the window
  ASSERT_TRUE(r.applyUpdate(k).ok());
  EXPECT_TRUE(r.synced());
  EXPECT_EQ(r.occupiedCount(), 2U);
  EXPECT_TRUE(r.isOccupied(Vec3(-0.25, 0.25, 0.05)));
  EXPECT_TRUE(r.isInflated(Vec3(-0.05, 0.25, 0.05)));  // 2 cells away
  EXPECT_FALSE(r.isInflated(Vec3(0.05, 0.25, 0.05)));  // 3 cells away
  // delta: slide by +2 in x (the corner cell x=-13 leaves), remove one, add one
  auto d = base(11, false);
  d.window_center_i = Vec3i(-1, 2, 0);
  add(d.occupied_removed, Vec3i(-3, 2, 0));
  add(d.occupied_added, Vec3i(9, 2, 0));
  const auto res = r.applyUpdate(d);
  ASSERT_TRUE(res.ok()) << res.reason;
  EXPECT_TRUE(res.slid);
  EXPECT_EQ(res.cells_added, 1U);
  EXPECT_EQ(res.cells_removed, 1U);
  EXPECT_FALSE(r.isOccupied(Vec3i(-13, 12, 5)));
  EXPECT_FALSE(r.isOccupied(Vec3i(-3, 2, 0)));
  EXPECT_TRUE(r.isOccupied(Vec3i(9, 2, 0)));
  EXPECT_EQ(r.occupiedCount(), 1U);
  // stale (duplicate) delta is ignored
  EXPECT_EQ(r.applyUpdate(d).status, UpdateStatus::kStale);
  EXPECT_EQ(r.occupiedCount(), 1U);
  // gap: seq 13 after 11
  auto g = base(13, false);
  g.window_center_i = d.window_center_i;
  add(g.occupied_added, Vec3i(0, 0, 0));
  const auto gr = r.applyUpdate(g);
  EXPECT_EQ(gr.status, UpdateStatus::kNeedsKeyframe);
  EXPECT_FALSE(r.synced());
  EXPECT_FALSE(r.isOccupied(Vec3i(0, 0, 0)));
  // even the seq that would follow is refused until a keyframe arrives
  auto next = base(14, false);
  next.window_center_i = d.window_center_i;
  EXPECT_EQ(r.applyUpdate(next).status, UpdateStatus::kNeedsKeyframe);
  EXPECT_TRUE(r.isOccupied(Vec3i(9, 2, 0)));  // the last good state is still answered
  auto k2 = base(15, true);
  add(k2.occupied_added, Vec3i(1, 1, 1));
  ASSERT_TRUE(r.applyUpdate(k2).ok());
  EXPECT_TRUE(r.synced());
  EXPECT_EQ(r.occupiedCells(), std::vector<Vec3i>{Vec3i(1, 1, 1)});
  auto after = base(16, false);
  EXPECT_TRUE(r.applyUpdate(after).ok());
}

// An occupancy-only replica follows the same updates to the same occupied cells and raw
// raycasts as a full one, keeps no inflation counts, still refuses a delta whose inflation
// radius differs from the keyframe's, and throws on an inflated query.
TEST(GridReplica, OccupancyOnlyAgreesOnOccupancyAndRefusesInflatedQueries) {
  GridReplica full, bare(ReplicaLayers::kOccupancyOnly);
  auto k = base(1, true);
  for (int i = -8; i <= 2; ++i) add(k.occupied_added, Vec3i(i, 2, 3));
  ASSERT_TRUE(full.applyUpdate(k).ok());
  ASSERT_TRUE(bare.applyUpdate(k).ok());
  auto d = base(2, false);
  d.window_center_i = Vec3i(0, 2, 0);
  add(d.occupied_removed, Vec3i(-2, 2, 3));
  add(d.occupied_added, Vec3i(4, 4, 4));
  ASSERT_TRUE(full.applyUpdate(d).ok());
  ASSERT_TRUE(bare.applyUpdate(d).ok());
  EXPECT_EQ(bare.occupiedCells(), full.occupiedCells());
  for (double y = -0.6; y <= 1.0; y += 0.1) {
    const Vec3 a(-0.5, y, 0.35), b(0.5, 0.25, 0.35);
    EXPECT_EQ(bare.lineFree(a, b, false), full.lineFree(a, b, false)) << y;
  }
  EXPECT_FALSE(full.lineFree(Vec3(-0.5, 0.0, 0.35), Vec3(-0.5, 0.5, 0.35), false));  // the wall is hit
  EXPECT_EQ(bare.memoryBytes().occupancy_bytes, full.memoryBytes().occupancy_bytes);
  EXPECT_LT(bare.memoryBytes().inflation_bytes, full.memoryBytes().inflation_bytes);
  EXPECT_THROW((void)bare.isInflated(Vec3(0, 0, 0)), std::logic_error);
  EXPECT_THROW((void)bare.isInflated(Vec3i(0, 0, 0)), std::logic_error);
  EXPECT_THROW((void)bare.lineFree(Vec3::Zero(), Vec3::Ones(), true), std::logic_error);
  EXPECT_THROW((void)bare.raycast(Vec3::Zero(), Vec3::UnitX(), 1.0, true), std::logic_error);
  auto other = base(3, false);
  other.window_center_i = d.window_center_i;
  other.inflation_radius_m = 0.3;
  EXPECT_EQ(bare.applyUpdate(other).status, UpdateStatus::kNeedsKeyframe);
  EXPECT_EQ(full.applyUpdate(other).status, UpdateStatus::kNeedsKeyframe);
}

// A keyframe on a replica that already holds a map (in sync or not) changes only the cells
// that differ, and ends in the state of a replica that received nothing but that keyframe:
// the same occupied cells and the same inflation count in every cell of the window.
TEST(GridReplica, KeyframeOnAHeldMapChangesOnlyTheDifference) {
  std::mt19937 rng(3);
  auto randomKeyframe = [&](std::uint32_t seq, const Vec3i& centre) {
    auto k = base(seq, true);
    k.window_center_i = centre;
    const Vec3i half = (k.window_size_i - Vec3i::Ones()) / 2;
    for (int n = 0; n < 120; ++n) {
      const Vec3i c(centre.x() + static_cast<int>(rng() % 21) - half.x(), centre.y() + static_cast<int>(rng() % 21) - half.y(),
                    centre.z() + static_cast<int>(rng() % 11) - half.z());
      add(k.occupied_added, c);
    }
    return k;
  };
  GridReplica held;
  const auto k1 = randomKeyframe(1, Vec3i(-3, 2, 0));
  ASSERT_TRUE(held.applyUpdate(k1).ok());
  // The next keyframe: the window moved by (4, -3, 1); half of its cells are k1's.
  auto k2 = randomKeyframe(2, Vec3i(1, -1, 1));
  const IndexBox w2 = SlidingIndex(0.1, k2.window_size_i, k2.window_center_i).window();
  std::set<std::tuple<int, int, int>> want, had;
  for (std::size_t i = 0; i < k1.occupied_added.size(); i += 3) {
    const Vec3i c(k1.occupied_added[i], k1.occupied_added[i + 1], k1.occupied_added[i + 2]);
    had.insert({c.x(), c.y(), c.z()});
    if (i % 2 == 0 && w2.contains(c)) add(k2.occupied_added, c);
  }
  for (std::size_t i = 0; i < k2.occupied_added.size(); i += 3)
    want.insert({k2.occupied_added[i], k2.occupied_added[i + 1], k2.occupied_added[i + 2]});
  std::size_t added = 0, removed = 0;
  for (const auto& c : want) added += had.count(c) == 0 ? 1 : 0;
  for (const auto& c : had)
    removed += want.count(c) == 0 && w2.contains(Vec3i(std::get<0>(c), std::get<1>(c), std::get<2>(c))) ? 1 : 0;
  const auto res = held.applyUpdate(k2);
  ASSERT_TRUE(res.ok()) << res.reason;
  EXPECT_TRUE(res.slid);
  EXPECT_EQ(res.cells_added, added);      // not every cell of the keyframe
  EXPECT_EQ(res.cells_removed, removed);  // cells still in the window that k2 does not hold
  EXPECT_LT(res.cells_added, want.size());
  GridReplica fresh;
  ASSERT_TRUE(fresh.applyUpdate(k2).ok());
  EXPECT_EQ(held.occupiedCells(), fresh.occupiedCells());
  Vec3i i;
  std::size_t differ = 0;
  for (i.x() = w2.min.x(); i.x() <= w2.max.x(); ++i.x())
    for (i.y() = w2.min.y(); i.y() <= w2.max.y(); ++i.y())
      for (i.z() = w2.min.z(); i.z() <= w2.max.z(); ++i.z())
        differ += held.grid()->inflationCount(i) != fresh.grid()->inflationCount(i) ? 1 : 0;
  EXPECT_EQ(differ, 0U);
  // The same keyframe again (a lost sync resolved by it) changes nothing.
  auto k3 = k2;
  k3.seq = 3;
  const auto again = held.applyUpdate(k3);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.cells_added + again.cells_removed, 0U);
}

TEST(GridReplica, SequenceWrapsAround) {
  GridReplica r;
  ASSERT_TRUE(r.applyUpdate(base(0xFFFFFFFFU, true)).ok());
  EXPECT_TRUE(r.applyUpdate(base(0, false)).ok());
  EXPECT_EQ(r.applyUpdate(base(0xFFFFFFFFU, false)).status, UpdateStatus::kStale);
}

TEST(GridReplica, MalformedUpdatesAreRejected) {
  GridReplica r;
  ASSERT_TRUE(r.applyUpdate(base(1, true)).ok());
  auto nan_res = base(2, false);
  nan_res.resolution_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(r.applyUpdate(nan_res).status, UpdateStatus::kInvalid);
  auto nan_infl = base(2, true);
  nan_infl.inflation_radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(r.applyUpdate(nan_infl).status, UpdateStatus::kInvalid);
  auto even = base(2, true);
  even.window_size_i = Vec3i(20, 21, 11);
  EXPECT_EQ(r.applyUpdate(even).status, UpdateStatus::kInvalid);
  auto len = base(2, false);
  len.occupied_added = {1, 2};
  EXPECT_EQ(r.applyUpdate(len).status, UpdateStatus::kInvalid);
  auto outside = base(2, false);
  add(outside.occupied_added, Vec3i(100, 0, 0));
  EXPECT_EQ(r.applyUpdate(outside).status, UpdateStatus::kInvalid);
  auto huge = base(2, true);
  huge.window_size_i = Vec3i(4095, 4095, 4095);
  EXPECT_EQ(r.applyUpdate(huge).status, UpdateStatus::kInvalid);
  // nothing was applied; the next good delta still fits
  EXPECT_TRUE(r.synced());
  auto good = base(2, false);
  add(good.occupied_added, Vec3i(-3, 2, 0));
  EXPECT_TRUE(r.applyUpdate(good).ok());
  EXPECT_TRUE(r.isOccupied(Vec3i(-3, 2, 0)));
  // a delta that changes the layout means the source restarted: wait for a keyframe
  auto layout = base(3, false);
  layout.inflation_radius_m = 0.3;
  EXPECT_EQ(r.applyUpdate(layout).status, UpdateStatus::kNeedsKeyframe);
}

TEST(GridReplica, KeyframeFromTheStateTopicIsAnchoredByStamp) {
  GridReplica r;
  auto k = base(3, true);  // seq of the map/keyframe writer, unrelated to map/update's
  k.stamp_ns = 1000;
  add(k.occupied_added, Vec3i(-3, 2, 0));
  ASSERT_TRUE(r.applyKeyframe(k).ok());
  auto old = base(40, false);
  old.stamp_ns = 1000;  // the delta that came before the keyframe: stale
  EXPECT_EQ(r.applyUpdate(old).status, UpdateStatus::kStale);
  auto next = base(41, false);
  next.stamp_ns = 1100;
  add(next.occupied_added, Vec3i(0, 0, 0));
  ASSERT_TRUE(r.applyUpdate(next).ok());
  EXPECT_TRUE(r.isOccupied(Vec3i(0, 0, 0)));
  auto after = base(42, false);
  after.stamp_ns = 1200;
  EXPECT_TRUE(r.applyUpdate(after).ok());
  auto gap = base(44, false);  // from here on the numbering of map/update rules again
  gap.stamp_ns = 1400;
  EXPECT_EQ(r.applyUpdate(gap).status, UpdateStatus::kNeedsKeyframe);
  EXPECT_EQ(r.applyKeyframe(base(5, false)).status, UpdateStatus::kInvalid);  // not a keyframe
}

TEST(GridReplica, RaycastAndBoxQueryOnReplica) {
  GridReplica r;
  auto k = base(1, true);
  k.window_center_i = Vec3i::Zero();
  add(k.occupied_added, Vec3i(5, 0, 0));
  add(k.occupied_added, Vec3i(-4, -4, 2));
  ASSERT_TRUE(r.applyUpdate(k).ok());
  const auto hit = r.raycast(Vec3(0.05, 0.05, 0.05), Vec3(2, 0, 0), 3.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->idx_g, Vec3i(5, 0, 0));
  const auto hit_infl = r.raycast(Vec3(0.05, 0.05, 0.05), Vec3(2, 0, 0), 3.0, true);
  ASSERT_TRUE(hit_infl.has_value());
  EXPECT_EQ(hit_infl->idx_g, Vec3i(3, 0, 0));
  EXPECT_FALSE(r.lineFree(Vec3(0.05, 0.05, 0.05), Vec3(0.95, 0.05, 0.05), false));
  Aabb box;
  box.min = Vec3(-0.5, -0.5, 0.0);
  box.max = Vec3(-0.35, -0.35, 0.25);
  EXPECT_EQ(r.occupiedIn(box), std::vector<Vec3i>{Vec3i(-4, -4, 2)});
  EXPECT_GT(r.memoryBytes().total(), 0U);
}

TEST(GridReplica, ColumnQueryAgreesWithTheCellByCellDefault) {
  // The override scans the grid's words; the interface's default asks isOccupied per cell.
  GridReplica r;
  EXPECT_EQ(r.firstOccupiedInColumn(0.05, 0.05, 0, 5), std::nullopt);  // no map yet
  auto k = base(1, true);
  k.window_center_i = Vec3i(0, 0, 3);
  for (int z = -2; z <= 8; z += 3) add(k.occupied_added, Vec3i(1, -1, z));
  add(k.occupied_added, Vec3i(-2, 4, 7));
  ASSERT_TRUE(r.applyUpdate(k).ok());
  const core::OccupancyQuery& q = r;
  int hits = 0;
  for (double x = -1.2; x <= 1.2; x += 0.1)
    for (double y = -1.2; y <= 1.2; y += 0.1)
      for (int k0 = -4; k0 <= 10; k0 += 2)
        for (int k1 = -4; k1 <= 10; k1 += 3) {
          const auto want = q.core::OccupancyQuery::firstOccupiedInColumn(x, y, k0, k1);
          ASSERT_EQ(q.firstOccupiedInColumn(x, y, k0, k1), want) << x << " " << y << " " << k0 << " " << k1;
          hits += want.has_value();
        }
  EXPECT_GT(hits, 20);
  EXPECT_EQ(q.firstOccupiedInColumn(0.15, -0.05, 8, -3), 7);  // downwards: the highest first
  EXPECT_EQ(q.firstOccupiedInColumn(0.15, -0.05, -3, 8), -2);
  EXPECT_EQ(q.firstOccupiedInColumn(std::nan(""), 0.0, 0, 5), std::nullopt);
}

TEST(GridReplica, BoxQueryAgreesWithTheLatticeDefault) {
  // The override scans each column's z run of inflation counts (wrapping in the ring buffer)
  // over the cells of the lattice the interface's default asks isInflated at, exactly (also
  // boxes on cell faces, where a sample's cell is decided by rounding). Narrow (8-bit)
  // and wide (16-bit, kernel > 255 cells) counts, a window whose slots wrap on every axis.
  for (const double radius : {0.2, 0.5}) {
    GridReplica r;
    EXPECT_TRUE(r.boxFree(Aabb{Vec3::Zero(), Vec3::Ones()}));  // no map yet: unknown is free
    auto k = base(1, true);
    k.inflation_radius_m = radius;
    k.window_center_i = Vec3i(7, -5, 4);
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> ux(-3, 17), uy(-15, 5), uz(-1, 9);
    for (int n = 0; n < 12; ++n) add(k.occupied_added, Vec3i(ux(rng), uy(rng), uz(rng)));
    ASSERT_TRUE(r.applyUpdate(k).ok());
    const core::OccupancyQuery& q = r;
    std::uniform_real_distribution<double> px(-0.6, 2.0), py(-1.8, 0.8), pz(-0.4, 1.2), ext(0.0, 0.7);
    int free = 0, blocked = 0;
    for (int n = 0; n < 3000; ++n) {
      Aabb b;
      b.min = Vec3(px(rng), py(rng), pz(rng));
      b.max = b.min + Vec3(ext(rng), ext(rng), ext(rng));
      if (n % 3 == 0) b.max.z() = b.min.z();  // a slab, as the corridor grows
      if (n % 3 == 1) {  // on cell faces, a hair over whole cells: the lattice's own cells exactly
        for (int a = 0; a < 3; ++a) {
          b.min[a] = 0.1 * std::round(b.min[a] / 0.1);
          b.max[a] = b.min[a] + 0.1 * std::round((b.max[a] - b.min[a]) / 0.1) + (n % 2 ? 1e-10 : 0.0);
        }
      }
      const bool want = q.core::OccupancyQuery::boxFree(b);
      ASSERT_EQ(q.boxFree(b), want) << radius << " " << b.min.transpose() << " / " << b.max.transpose();
      (want ? free : blocked)++;
    }
    EXPECT_GT(free, 100) << radius;
    EXPECT_GT(blocked, 100) << radius;
    EXPECT_FALSE(q.boxFree(Aabb{Vec3(std::nan(""), 0, 0), Vec3::Ones()}));
  }
  GridReplica bare(ReplicaLayers::kOccupancyOnly);
  EXPECT_THROW((void)bare.boxFree(Aabb{Vec3::Zero(), Vec3::Ones()}), std::logic_error);
}

}  // namespace
}  // namespace slider::map
