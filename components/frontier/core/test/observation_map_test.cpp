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
