#include "slider/map/occupancy_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>

namespace slider::map {
namespace {

using Key = std::tuple<int, int, int>;
Key key(const Vec3i& i) { return {i.x(), i.y(), i.z()}; }

// Brute force: every window cell's count = occupied cells in the window within the radius.
void expectInflationMatchesBruteForce(const OccupancyGrid& g) {
  const auto occ = g.occupiedCells();
  const IndexBox w = g.index().window();
  const double r = g.inflationRadius() / g.index().resolution();
  const int k = static_cast<int>(std::floor(r + 1e-9));
  std::set<Key> occ_set;
  for (const auto& c : occ) {
    ASSERT_TRUE(w.contains(c));
    occ_set.insert(key(c));
  }
  std::size_t mismatches = 0;
  Vec3i i;
  for (i.x() = w.min.x(); i.x() <= w.max.x(); ++i.x())
    for (i.y() = w.min.y(); i.y() <= w.max.y(); ++i.y())
      for (i.z() = w.min.z(); i.z() <= w.max.z(); ++i.z()) {
        std::uint32_t n = 0;
        for (const auto& c : occ) {
          const Vec3i d = c - i;
          if (d.cwiseAbs().maxCoeff() <= k && d.squaredNorm() <= r * r + 1e-9) ++n;
        }
        if (g.inflationCount(i) != n) ++mismatches;
        if (g.occupiedAt(i) != (occ_set.count(key(i)) == 1)) ++mismatches;
      }
  EXPECT_EQ(mismatches, 0U);
}

TEST(OccupancyGrid, SetAndClearWithInflationAtWindowEdges) {
  OccupancyGrid g(0.1, Vec3i(11, 9, 7), Vec3i(-4, 3, -2), 0.25);  // kernel radius 2 cells
  const IndexBox w = g.index().window();
  // corner cell: its kernel is clipped by the window on three sides
  ASSERT_TRUE(g.setOccupied(w.min));
  EXPECT_FALSE(g.setOccupied(w.min));  // no change
  EXPECT_TRUE(g.inflatedAt(w.min + Vec3i(2, 0, 0)));
  EXPECT_FALSE(g.inflatedAt(w.min + Vec3i(3, 0, 0)));
  EXPECT_TRUE(g.inflatedAt(w.min + Vec3i(2, 1, 1)));   // sqrt(6) < 2.5
  EXPECT_FALSE(g.inflatedAt(w.min + Vec3i(2, 2, 0)));  // sqrt(8) > 2.5
  EXPECT_FALSE(g.setOccupied(w.min - Vec3i(1, 0, 0)));  // outside: ignored
  g.setOccupied(w.max);
  g.setOccupied(Vec3i(w.min.x(), w.max.y(), w.min.z() + 3));
  expectInflationMatchesBruteForce(g);
  EXPECT_TRUE(g.clearOccupied(w.min));
  EXPECT_FALSE(g.inflatedAt(w.min + Vec3i(2, 0, 0)));
  EXPECT_EQ(g.occupiedCount(), 2U);
  expectInflationMatchesBruteForce(g);
}

TEST(OccupancyGrid, RandomEditsAndSlidesMatchBruteForce) {
  std::mt19937 rng(7);
  OccupancyGrid g(0.1, Vec3i(13, 11, 9), Vec3i(-20, -3, 1), 0.21);
  std::uniform_int_distribution<int> step(-4, 4);
  for (int round = 0; round < 40; ++round) {
    const IndexBox w = g.index().window();
    std::uniform_int_distribution<int> dx(w.min.x() - 1, w.max.x() + 1), dy(w.min.y() - 1, w.max.y() + 1),
        dz(w.min.z() - 1, w.max.z() + 1);
    for (int n = 0; n < 40; ++n) {
      const Vec3i c(dx(rng), dy(rng), dz(rng));
      if (rng() % 3 == 0) g.clearOccupied(c); else g.setOccupied(c);
    }
    std::size_t cleared = 0;
    const Vec3i nc = g.index().center() + Vec3i(step(rng), step(rng), step(rng) / 2);
    std::set<Key> before;
    for (const auto& c : g.occupiedCells()) before.insert(key(c));
    g.slideTo(nc, [&](const Vec3i& c) {
      ++cleared;
      EXPECT_FALSE(g.index().windowAt(nc).contains(c));
      EXPECT_EQ(before.count(key(c)), 1U);
    });
    EXPECT_EQ(g.index().center(), nc);
    std::size_t kept = 0;
    for (const auto& k : before)
      if (g.index().window().contains(Vec3i(std::get<0>(k), std::get<1>(k), std::get<2>(k)))) ++kept;
    EXPECT_EQ(g.occupiedCount(), kept);
    EXPECT_EQ(cleared + kept, before.size());
    expectInflationMatchesBruteForce(g);
    if (testing::Test::HasFailure()) return;
  }
  // a slide farther than the window clears everything
  g.slideTo(g.index().center() + Vec3i(100, 0, 0));
  EXPECT_EQ(g.occupiedCount(), 0U);
  expectInflationMatchesBruteForce(g);
}

TEST(OccupancyGrid, FirstOccupiedInColumnMatchesACellByCellScan) {
  // A column 70 cells tall spans two words and wraps in the ring buffer once the window has
  // slid; ranges reach beyond the window (unknown = free) and run both ways.
  std::mt19937 rng(11);
  OccupancyGrid g(0.1, Vec3i(5, 3, 71), Vec3i(2, -1, 10), 0.0);
  std::uniform_int_distribution<int> slide(-40, 40);
  int hits = 0, misses = 0;
  for (int round = 0; round < 12; ++round) {
    g.slideTo(g.index().center() + Vec3i(round % 3 - 1, 0, slide(rng)));
    const IndexBox w = g.index().window();
    std::uniform_int_distribution<int> z(w.min.z() - 5, w.max.z() + 5);
    for (int n = 0; n < 60; ++n) g.setOccupied(Vec3i(w.min.x() + n % 5, w.min.y() + n % 3, z(rng)));
    for (int n = 0; n < 300; ++n) {
      const int gx = w.min.x() - 1 + static_cast<int>(rng() % 7), gy = w.min.y() - 1 + static_cast<int>(rng() % 5);
      const int k0 = z(rng), k1 = z(rng);
      std::optional<int> want;
      for (int k = k0;; k += k1 >= k0 ? 1 : -1) {
        if (g.occupiedAt(Vec3i(gx, gy, k))) {
          want = k;
          break;
        }
        if (k == k1) break;
      }
      ASSERT_EQ(g.firstOccupiedInColumn(gx, gy, k0, k1), want) << gx << " " << gy << " " << k0 << " " << k1;
      (want ? hits : misses) += 1;
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 300);
}

TEST(OccupancyGrid, WideKernelUsesSixteenBitCounts) {
  OccupancyGrid g(0.1, Vec3i(21, 21, 21), Vec3i::Zero(), 0.5);  // 515 cells
  EXPECT_GT(g.kernelCells(), 255U);
  Vec3i i;
  for (i.x() = -2; i.x() <= 2; ++i.x())
    for (i.y() = -2; i.y() <= 2; ++i.y())
      for (i.z() = -2; i.z() <= 2; ++i.z()) g.setOccupied(i);
  EXPECT_GT(g.inflationCount(Vec3i::Zero()), 100U);
  expectInflationMatchesBruteForce(g);
}

// A radius under one cell inflates only the cell itself: the grid keeps no counts (the
// occupancy-only replica's grid) and every inflated query reads the occupied bits.
TEST(OccupancyGrid, SubCellRadiusKeepsNoCountsAndInflatedIsOccupied) {
  OccupancyGrid g(0.1, Vec3i(31, 31, 21), Vec3i(5, -7, 2), 0.05);
  OccupancyGrid counted(0.1, Vec3i(31, 31, 21), Vec3i(5, -7, 2), 0.1);  // one cell: the 7-cell cross
  EXPECT_EQ(g.kernelCells(), 1U);
  EXPECT_LT(g.memoryBytes().inflation_bytes, g.index().cellCount() / 8);
  EXPECT_GE(counted.memoryBytes().inflation_bytes, counted.index().cellCount());
  std::mt19937 rng(11);
  for (int round = 0; round < 6; ++round) {
    const IndexBox w = g.index().window();
    for (int n = 0; n < 300; ++n) {
      const Vec3i c(w.min.x() + static_cast<int>(rng() % 31), w.min.y() + static_cast<int>(rng() % 31),
                    w.min.z() + static_cast<int>(rng() % 21));
      if (rng() % 4 == 0) g.clearOccupied(c); else g.setOccupied(c);
    }
    g.slideTo(g.index().center() + Vec3i(static_cast<int>(rng() % 7) - 3, static_cast<int>(rng() % 7) - 3, 1));
    const IndexBox v = g.index().window();
    Vec3i i;
    std::size_t wrong = 0, occupied = 0;
    for (i.x() = v.min.x(); i.x() <= v.max.x(); ++i.x())
      for (i.y() = v.min.y(); i.y() <= v.max.y(); ++i.y())
        for (i.z() = v.min.z(); i.z() <= v.max.z(); ++i.z()) {
          occupied += g.occupiedAt(i) ? 1 : 0;
          wrong += g.inflatedAt(i) != g.occupiedAt(i) ? 1 : 0;
          wrong += g.anyInflatedIn(IndexBox{i, i}) != g.occupiedAt(i) ? 1 : 0;
        }
    EXPECT_EQ(wrong, 0U) << "round " << round;
    EXPECT_GT(occupied, 100U);
    // a box query over a column run and the inflated line test agree with the bits
    const Vec3i c = g.occupiedCells().front();
    EXPECT_TRUE(g.anyInflatedIn(IndexBox{c - Vec3i(0, 0, 3), c + Vec3i(0, 0, 3)}));
    const Vec3 a = g.index().cellCenter(c) - Vec3(0.5, 0, 0), b = g.index().cellCenter(c) + Vec3(0.5, 0, 0);
    EXPECT_FALSE(g.lineFree(a, b, true));
    EXPECT_EQ(g.lineFree(a, b, true), g.lineFree(a, b, false));
  }
}

TEST(OccupancyGrid, RejectsBadInflationRadius) {
  EXPECT_THROW(OccupancyGrid(0.1, Vec3i(5, 5, 5), Vec3i::Zero(), -0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(0.1, Vec3i(5, 5, 5), Vec3i::Zero(), std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(0.1, Vec3i(5, 5, 5), Vec3i::Zero(), 3.0), std::invalid_argument);
}

// Distance from point p to the cell box of idx (0 inside).
double distToCell(const SlidingIndex& idx, const Vec3i& c, const Vec3& p) {
  const Vec3 lo = c.cast<double>() * idx.resolution();
  const Vec3 hi = lo + Vec3::Constant(idx.resolution());
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}
double distSegmentToCell(const SlidingIndex& idx, const Vec3i& c, const Vec3& a, const Vec3& b) {
  double best = 1e9;
  for (int s = 0; s <= 4000; ++s) best = std::min(best, distToCell(idx, c, a + (b - a) * (s / 4000.0)));
  return best;
}

TEST(OccupancyGrid, LineFreeAndRaycastAgreeWithSampling) {
  std::mt19937 rng(11);
  OccupancyGrid g(0.1, Vec3i(41, 41, 21), Vec3i(-5, 7, -3), 0.1);
  const Aabb wb = g.index().bounds();
  std::uniform_real_distribution<double> ux(wb.min.x() - 0.5, wb.max.x() + 0.5), uy(wb.min.y() - 0.5, wb.max.y() + 0.5),
      uz(wb.min.z() - 0.5, wb.max.z() + 0.5);
  for (int n = 0; n < 250; ++n) g.setOccupied(g.index().toGlobal(Vec3(ux(rng), uy(rng), uz(rng))));
  int blocked = 0, free_lines = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3 a(ux(rng), uy(rng), uz(rng)), b(ux(rng), uy(rng), uz(rng));
    const bool inflated = trial % 2 == 1;
    const Vec3i end = g.index().toGlobal(b);
    // fine sampling: any blocking cell found must make lineFree false
    bool sampled_block = false;
    const int samples = 20000;
    for (int s = 0; s <= samples && !sampled_block; ++s) {
      const Vec3i c = g.index().toGlobal(a + (b - a) * (static_cast<double>(s) / samples));
      if (c != end && (inflated ? g.inflatedAt(c) : g.occupiedAt(c))) sampled_block = true;
    }
    const bool free = g.lineFree(a, b, inflated);
    if (sampled_block) {
      EXPECT_FALSE(free) << "trial " << trial;
    }
    // every cell the DDA visits lies on the segment; a block the sampling missed is a graze
    g.traverse(a, b, [&](const Vec3i& c, double) {
      EXPECT_LT(distSegmentToCell(g.index(), c, a, b), 1e-3);
      return false;
    });
    if (!free && !sampled_block) {
      bool graze = false;
      g.traverse(a, b, [&](const Vec3i& c, double) {
        if (c != end && (inflated ? g.inflatedAt(c) : g.occupiedAt(c))) graze = distSegmentToCell(g.index(), c, a, b) < 1e-3;
        return graze;
      });
      EXPECT_TRUE(graze);
    }
    free ? ++free_lines : ++blocked;
    // raycast: the first sampled occupied cell is the hit (up to grazes)
    const Vec3 dir = b - a;
    const double len = dir.norm();
    const auto hit = g.raycast(a, dir, len, inflated);
    std::optional<double> first;
    for (int s = 0; s <= samples; ++s) {
      const double t = static_cast<double>(s) / samples;
      const Vec3i c = g.index().toGlobal(a + dir * t);
      if (inflated ? g.inflatedAt(c) : g.occupiedAt(c)) { first = t * len; break; }
    }
    if (first) {
      ASSERT_TRUE(hit.has_value()) << "trial " << trial;
      EXPECT_LE(hit->distance_m, *first + 1e-9);
      if (hit->distance_m < *first - len / samples - 1e-6) {  // only a graze of an earlier corner
        EXPECT_LT(distSegmentToCell(g.index(), hit->idx_g, a, b), 1e-3);
      }
      EXPECT_TRUE(inflated ? g.inflatedAt(hit->idx_g) : g.occupiedAt(hit->idx_g));
    } else if (hit) {
      EXPECT_LT(distSegmentToCell(g.index(), hit->idx_g, a, b), 1e-3);
    }
  }
  EXPECT_GT(blocked, 20);
  EXPECT_GT(free_lines, 20);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(g.lineFree(Vec3(nan, 0, 0), Vec3::Zero(), false));
  EXPECT_FALSE(g.raycast(Vec3::Zero(), Vec3::Zero(), 5.0).has_value());
}

TEST(OccupancyGrid, LineEndingInsideAnOccupiedCellIsFree) {
  OccupancyGrid g(0.1, Vec3i(21, 21, 21), Vec3i::Zero(), 0.0);
  g.setOccupied(Vec3i(5, 0, 0));
  EXPECT_TRUE(g.lineFree(Vec3(0.05, 0.05, 0.05), Vec3(0.55, 0.05, 0.05), false));   // ends in it
  EXPECT_FALSE(g.lineFree(Vec3(0.05, 0.05, 0.05), Vec3(0.85, 0.05, 0.05), false));  // passes it
  EXPECT_FALSE(g.lineFree(Vec3(0.85, 0.05, 0.05), Vec3(-5.0, 0.05, 0.05), false));  // leaves the window
  const auto hit = g.raycast(Vec3(0.05, 0.05, 0.05), Vec3(1, 0, 0), 2.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->idx_g, Vec3i(5, 0, 0));
  EXPECT_NEAR(hit->distance_m, 0.45, 1e-9);
}

TEST(OccupancyGrid, BoxQueryAndSortedCells) {
  std::mt19937 rng(3);
  OccupancyGrid g(0.2, Vec3i(31, 31, 11), Vec3i(-7, -7, 0), 0.0);
  const IndexBox w = g.index().window();
  std::uniform_int_distribution<int> dx(w.min.x(), w.max.x()), dy(w.min.y(), w.max.y()), dz(w.min.z(), w.max.z());
  std::set<Key> ref;
  for (int n = 0; n < 300; ++n) {
    const Vec3i c(dx(rng), dy(rng), dz(rng));
    g.setOccupied(c);
    ref.insert(key(c));
  }
  const auto cells = g.occupiedCells();
  ASSERT_EQ(cells.size(), ref.size());
  std::size_t i = 0;
  for (const auto& k : ref) EXPECT_EQ(key(cells[i++]), k);
  Aabb box;
  box.min = Vec3(-3.1, -2.0, -0.5);
  box.max = Vec3(-0.3, 0.7, 0.9);
  std::set<Key> in_box;
  for (const auto& c : g.occupiedIn(box)) in_box.insert(key(c));
  std::size_t expected = 0;
  for (const auto& c : cells) {
    const Vec3 lo = c.cast<double>() * 0.2, hi = lo + Vec3::Constant(0.2);
    const bool touches = (lo.array() <= box.max.array()).all() && (hi.array() > box.min.array()).all();
    if (touches) {
      ++expected;
      EXPECT_EQ(in_box.count(key(c)), 1U);
    }
  }
  EXPECT_EQ(in_box.size(), expected);
  EXPECT_GT(expected, 0U);
}

}  // namespace
}  // namespace slider::map
