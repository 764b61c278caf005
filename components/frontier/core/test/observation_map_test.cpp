// ObservationMap (blocked M_obs) against a plain std::map reference: inserts, lookups, prunes
// with negative coordinates, block-boundary voxels and partial blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>

#include "slider/frontier/observation_map.h"

using namespace slider;
using namespace slider::frontier;

TEST(ObservationMap, MatchesAReferenceMapThroughInsertsAndPrunes) {
  const VoxelGridSpec spec{0.2};
  ObservationMap m;
  std::map<VoxelKey, std::uint32_t> ref;  // key -> hist_checked tag
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(-40, 40);
  std::uint32_t tag = 1;
  for (int round = 0; round < 6; ++round) {
    for (int i = 0; i < 4000; ++i) {
      const core::Vec3i idx(coord(rng), coord(rng), coord(rng) / 4);
      const VoxelKey k = VoxelGridSpec::pack(idx);
      auto [v, inserted] = m.emplace(k);
      ASSERT_EQ(inserted, ref.count(k) == 0) << "voxel " << idx.transpose();
      if (inserted) {
        v->hist_checked = tag;
        ref[k] = tag++;
      }
    }
    ASSERT_EQ(m.size(), ref.size());
    for (const auto& [k, t] : ref) {
      const ObsVoxel* v = m.find(k);
      ASSERT_NE(v, nullptr);
      EXPECT_EQ(v->hist_checked, t) << "voxel " << VoxelGridSpec::unpack(k).transpose();
    }
    // A window that cuts blocks (bounds not on the 0.8 m block grid), shifted every round.
    const double o = -3.3 + 0.7 * round;
    const core::Aabb win{core::Vec3(o, o - 1.1, -1.5), core::Vec3(o + 5.1, o + 4.3, 1.7)};
    std::size_t expect_removed = 0;
    for (auto it = ref.begin(); it != ref.end();) {
      if (!win.contains(spec.center(it->first))) {
        it = ref.erase(it);
        ++expect_removed;
      } else {
        ++it;
      }
    }
    EXPECT_EQ(m.prune(win, spec), expect_removed);
    ASSERT_EQ(m.size(), ref.size());
    std::size_t seen = 0;
    m.forEach([&](VoxelKey k, const ObsVoxel& v) {
      ++seen;
      auto it = ref.find(k);
      ASSERT_NE(it, ref.end()) << "forEach returned a pruned voxel";
      EXPECT_EQ(v.hist_checked, it->second);
    });
    EXPECT_EQ(seen, ref.size());
    for (const auto& [k, t] : ref) {  // the block table is rebuilt when a prune empties blocks
      const ObsVoxel* v = m.find(k);
      ASSERT_NE(v, nullptr) << "voxel " << VoxelGridSpec::unpack(k).transpose() << " lost by the prune";
      EXPECT_EQ(v->hist_checked, t);
    }
  }
  // Missing keys next to present ones (same block) are not found.
  const VoxelKey absent = VoxelGridSpec::pack(core::Vec3i(1000, 1000, 1000));
  EXPECT_EQ(m.find(absent), nullptr);
  EXPECT_GT(m.memoryBytes(), m.size() * sizeof(ObsVoxel));
}

TEST(ObservationMap, TheNormalSurvivesItsSixteenBitOctahedralCode) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  ObsVoxel v;
  EXPECT_NEAR((v.normal() - core::Vec3::UnitZ()).norm(), 0.0, 1e-12);  // the default: +z
  double worst = 0.0;
  for (int i = 0; i < 5000; ++i) {
    core::Vec3 n(g(rng), g(rng), g(rng));
    if (i < 6) n = core::Vec3::Zero(), n[i % 3] = i < 3 ? 1.0 : -1.0;  // the axes
    n.normalize();
    v.setNormal(n);
    worst = std::max(worst, std::acos(std::clamp(v.normal().dot(n), -1.0, 1.0)));
    EXPECT_NEAR(v.normal().norm(), 1.0, 1e-12);
  }
  std::cout << "ObsVoxel worst normal error: " << worst * 180.0 / M_PI << " deg" << std::endl;
  EXPECT_LT(worst, 0.01 * M_PI / 180.0);
  v.setNormal(core::Vec3(std::nan(""), 0, 0));
  EXPECT_NEAR((v.normal() - core::Vec3::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(ObservationMap, APruneToASmallWindowGivesTheMemoryBackAndAMoveKeepsTheVoxels) {
  const VoxelGridSpec spec{0.2};
  ObservationMap m;
  auto z = [](int x, int y) { return ((x * 7 + y) % 3 + 3) % 3; };  // 0..2: one block layer
  for (int x = -100; x < 100; ++x)
    for (int y = -100; y < 100; ++y) m.emplace(VoxelGridSpec::pack(core::Vec3i(x, y, z(x, y))));
  ASSERT_EQ(m.size(), 40000U);
  const std::size_t full = m.memoryBytes();
  const core::Aabb win{core::Vec3(-1.0, -1.0, -1.0), core::Vec3(1.0, 1.0, 1.0)};  // 10 x 10 voxels of the 200 x 200
  EXPECT_EQ(m.prune(win, spec), 40000U - 100U);
  EXPECT_EQ(m.blockCount(), 16U);  // x, y in -5..4: blocks -2..1 on each axis, one layer in z
  EXPECT_LT(m.memoryBytes() * 100, full) << "the slot table and the emptied blocks were not freed";
  ObservationMap moved(std::move(m));
  EXPECT_EQ(moved.size(), 100U);
  EXPECT_NE(moved.find(VoxelGridSpec::pack(core::Vec3i(0, 0, z(0, 0)))), nullptr);
  EXPECT_EQ(moved.find(VoxelGridSpec::pack(core::Vec3i(50, 0, z(50, 0)))), nullptr);
  ObservationMap assigned;
  assigned.emplace(VoxelGridSpec::pack(core::Vec3i(500, 0, 0)));
  assigned = std::move(moved);
  EXPECT_EQ(assigned.size(), 100U);
  EXPECT_EQ(assigned.find(VoxelGridSpec::pack(core::Vec3i(500, 0, 0))), nullptr);
  EXPECT_NE(assigned.find(VoxelGridSpec::pack(core::Vec3i(-5, 4, z(-5, 4)))), nullptr);
}
