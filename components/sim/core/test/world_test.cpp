#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slider/sim/rng.h"
#include "slider/sim/targets.h"
#include "test_worlds.h"

using namespace slider::sim;
using slider::core::Pose;

namespace {

void expectBounds(const World& w, Vec3 size) {
  EXPECT_TRUE(w.bounds().min.isApprox(Vec3::Zero(), 1e-9)) << w.name;
  EXPECT_TRUE(w.bounds().max.isApprox(size, 1e-9)) << w.name << " max " << w.bounds().max.transpose();
  EXPECT_TRUE(isFreeForRobot(w, w.start_pose_w.position, 0.3)) << w.name << " start not free";
  EXPECT_TRUE(w.grid.isOccupied(Vec3(10.05, 10.05, 0.05))) << w.name << " ground layer must be occupied";
  // Genuinely cluttered: a good share of horizontal rays from the start meet an obstacle.
  int hits = 0;
  const int n = 360;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    if (w.grid.raycast(w.start_pose_w.position, Vec3(std::cos(a), std::sin(a), 0.0), 30.0)) ++hits;
  }
  EXPECT_GT(hits, n / 5) << w.name << " looks empty";
}

}  // namespace

TEST(World, ForestBoundsStartAndClutter) { expectBounds(test::forest(), Vec3(90, 70, 4)); }
TEST(World, GarageBoundsStartAndClutter) { expectBounds(test::garage(), Vec3(192, 156, 4)); }
TEST(World, CampusBoundsStartAndClutter) { expectBounds(test::campus(), Vec3(140, 120, 27)); }

TEST(World, GarageHasCeilingCampusHasSky) {
  const World& g = test::garage();
  EXPECT_TRUE(g.grid.raycast(g.start_pose_w.position, Vec3(0, 0, 1), 10.0).has_value());
  const World& c = test::campus();
  EXPECT_FALSE(c.grid.raycast(c.start_pose_w.position, Vec3(0, 0, 1), 100.0).has_value());
}

TEST(World, SameSeedSameWorldOtherSeedDiffers) {
  EXPECT_TRUE(makeForest(5) == makeForest(5));
  EXPECT_FALSE(makeForest(5) == makeForest(6));
}

TEST(World, MemoryIsAboutOneBitPerVoxel) {
  const World& w = test::forest();
  const double voxels = 900.0 * 700.0 * 40.0;
  // 1 bit per voxel + row padding to 64 bits (960/900) + one byte per 4^3 block (1/64 B).
  EXPECT_LT(static_cast<double>(w.memoryBytes()), voxels * (1.0 / 8.0 * 960.0 / 900.0 + 1.0 / 64.0) * 1.01);
  EXPECT_GT(static_cast<double>(w.memoryBytes()), voxels / 8.0);
}

TEST(VoxelWorld, RaycastHitsWallFaceExactly) {
  VoxelWorld g(Aabb{Vec3(0, 0, 0), Vec3(10, 10, 4)}, 0.1);
  g.fillBox(Vec3(5.0, 0, 0), Vec3(5.3, 10, 4));
  const auto h = g.raycast(Vec3(1.0, 5.05, 2.05), Vec3(1, 0, 0), 13.0);
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(h->distance_m, 4.0, 1e-9);
  EXPECT_NEAR(h->point_w.x(), 5.0, 1e-9);
  EXPECT_TRUE(h->normal_w.isApprox(Vec3(-1, 0, 0)));
  EXPECT_EQ(h->voxel.x(), 50);
  // Beyond max range / away from the wall / bad input: no hit.
  EXPECT_FALSE(g.raycast(Vec3(1.0, 5.05, 2.05), Vec3(1, 0, 0), 3.9).has_value());
  EXPECT_FALSE(g.raycast(Vec3(1.0, 5.05, 2.05), Vec3(-1, 0, 0), 13.0).has_value());
  EXPECT_FALSE(g.raycast(Vec3(NAN, 5, 2), Vec3(1, 0, 0), 13.0).has_value());
  EXPECT_FALSE(g.raycast(Vec3(1, 5, 2), Vec3(0, 0, 0), 13.0).has_value());
  // Origin inside an occupied voxel: distance 0.
  const auto in = g.raycast(Vec3(5.15, 5, 2), Vec3(1, 0, 0), 13.0);
  ASSERT_TRUE(in.has_value());
  EXPECT_DOUBLE_EQ(in->distance_m, 0.0);
  // From outside the grid: enters and hits.
  const auto out = g.raycast(Vec3(-3.0, 5.05, 2.05), Vec3(1, 0, 0), 13.0);
  ASSERT_TRUE(out.has_value());
  EXPECT_NEAR(out->distance_m, 8.0, 1e-9);
  // Oblique ray: hit point on the plane x = 5.
  const auto ob = g.raycast(Vec3(1.0, 1.0, 1.0), Vec3(1, 0.7, 0.2), 13.0);
  ASSERT_TRUE(ob.has_value());
  EXPECT_NEAR(ob->point_w.x(), 5.0, 1e-9);
}

namespace {
// Casts from random origins inside the grid (and some from outside) with the block DDA and the
// plain voxel DDA; returns how many of n disagree (hit vs miss, or distance by > 1e-9 m).
int castDisagreements(const VoxelWorld& g, std::uint64_t seed, int n, double range) {
  Rng rng(seed);
  const Aabb b = g.bounds();
  int differ = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 pad = (i % 10 == 0) ? Vec3::Constant(3.0) : Vec3::Zero();
    const Vec3 o(rng.uniform(b.min.x() - pad.x(), b.max.x() + pad.x()), rng.uniform(b.min.y() - pad.y(), b.max.y() + pad.y()),
                 rng.uniform(b.min.z() + 0.15, b.max.z() - 0.15));
    const Vec3 d = Vec3(rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized();
    const double a = g.raycastDistance(o, d, range), r = g.raycastReference(o, d, range);
    if (!((a < 0 && r < 0) || std::abs(a - r) < 1e-9)) ++differ;
  }
  return differ;
}

// A world of a few random boxes: large empty stretches, so casts take long skips.
VoxelWorld sparseBoxes(std::uint64_t seed) {
  VoxelWorld g(Aabb{Vec3(0, 0, 0), Vec3(24, 18, 9)}, 0.1);
  Rng rng(seed);
  for (int i = 0; i < 25; ++i) {
    const Vec3 lo(rng.uniform(0, 23), rng.uniform(0, 17), rng.uniform(0, 8));
    g.fillBox(lo, lo + Vec3(rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0)));
  }
  return g;
}
}  // namespace

TEST(VoxelWorld, BlockDdaMatchesPlainDda) {
  for (const World* w : {&test::forest(), &test::garage(), &test::campus()}) {
    ASSERT_TRUE(w->grid.skipDistancesCurrent()) << w->name;
    EXPECT_LE(castDisagreements(w->grid, 3, 20000, 20.0), 20) << w->name << ": block DDA disagrees with the plain DDA";
  }
  VoxelWorld g = sparseBoxes(11);
  g.buildSkipDistances();
  EXPECT_LE(castDisagreements(g, 4, 20000, 40.0), 20);
}

TEST(VoxelWorld, SkipDistancesAreChebyshevDistancesToTheNearestFlaggedBlock) {
  VoxelWorld g = sparseBoxes(5);
  EXPECT_FALSE(g.skipDistancesCurrent());  // filled after construction
  g.buildSkipDistances();
  ASSERT_TRUE(g.skipDistancesCurrent());
  const Vec3i bd = g.blockDims();
  std::vector<Vec3i> flagged;
  for (int z = 0; z < bd.z(); ++z)
    for (int y = 0; y < bd.y(); ++y)
      for (int x = 0; x < bd.x(); ++x)
        if (g.blockSkip(x, y, z) == 0) flagged.emplace_back(x, y, z);
  ASSERT_FALSE(flagged.empty());
  int far = 0;
  for (int z = 0; z < bd.z(); ++z)
    for (int y = 0; y < bd.y(); ++y)
      for (int x = 0; x < bd.x(); ++x) {
        int best = VoxelWorld::kMaxSkip;
        for (const Vec3i& f : flagged) best = std::min(best, (f - Vec3i(x, y, z)).cwiseAbs().maxCoeff());
        ASSERT_EQ(g.blockSkip(x, y, z), best) << "block " << x << "," << y << "," << z;
        far += best == VoxelWorld::kMaxSkip;
      }
  EXPECT_GT(far, 0) << "the scene should have empty space beyond the cap";
}

TEST(VoxelWorld, AVoxelSetAfterTheSkipDistancesIsStillHit) {
  // An empty world: every block far from anything. A voxel set afterwards must not be jumped
  // over: until the distances are rebuilt, casts step block by block.
  VoxelWorld g(Aabb{Vec3(0, 0, 0), Vec3(30, 30, 10)}, 0.1);
  ASSERT_TRUE(g.skipDistancesCurrent());
  const Vec3 o(3.05, 15.05, 5.05), dir(1, 0, 0);
  EXPECT_LT(g.raycastDistance(o, dir, 40.0), 0.0);
  g.set(200, 150, 50, true);  // x in [20.0, 20.1)
  EXPECT_FALSE(g.skipDistancesCurrent());
  EXPECT_NEAR(g.raycastDistance(o, dir, 40.0), 20.0 - 3.05, 1e-9);
  EXPECT_EQ(castDisagreements(g, 6, 2000, 40.0), 0);
  g.buildSkipDistances();
  EXPECT_NEAR(g.raycastDistance(o, dir, 40.0), 20.0 - 3.05, 1e-9);
  // Oblique casts aimed at the voxel centre from everywhere in the box.
  Rng rng(8);
  const Vec3 c = g.center(Vec3i(200, 150, 50));
  for (int i = 0; i < 500; ++i) {
    const Vec3 from(rng.uniform(0.0, 30.0), rng.uniform(0.0, 30.0), rng.uniform(0.0, 10.0));
    if ((from - c).norm() < 0.2) continue;
    const double t = g.raycastDistance(from, (c - from).normalized(), 60.0);
    ASSERT_GE(t, 0.0) << "missed the voxel from " << from.transpose();
    EXPECT_LE(t, (c - from).norm());
  }
}

TEST(VoxelWorld, SphereCollisionAndBoxQuery) {
  VoxelWorld g(Aabb{Vec3(0, 0, 0), Vec3(10, 10, 4)}, 0.1);
  g.fillBox(Vec3(5.0, 0, 0), Vec3(5.3, 10, 4));
  EXPECT_FALSE(g.sphereCollides(Vec3(4.65, 5, 2), 0.3));
  EXPECT_TRUE(g.sphereCollides(Vec3(4.75, 5, 2), 0.3));
  EXPECT_TRUE(g.anyOccupied(Vec3i(49, 0, 0), Vec3i(50, 0, 0)));
  EXPECT_FALSE(g.anyOccupied(Vec3i(0, 0, 0), Vec3i(49, 99, 39)));
  EXPECT_TRUE(g.anyOccupied(Vec3i(0, 0, 0), Vec3i(99, 99, 39)));
  EXPECT_THROW(VoxelWorld(Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.0), std::invalid_argument);
  EXPECT_THROW(VoxelWorld(Aabb{Vec3(0, 0, 0), Vec3(0, 1, 1)}, 0.1), std::invalid_argument);
}

TEST(World, ConfigValidationAndStart) {
  WorldConfig c;
  c.kind = "moon";
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = WorldConfig{};
  c.resolution_m = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = WorldConfig{};
  c.kind = "file";
  EXPECT_THROW(c.validate(), std::invalid_argument);  // no map_path
  c = WorldConfig{};
  c.start_pose_w = Pose::fromYaw(Vec3(5, 5, 0.05), 0.0);  // in the ground
  EXPECT_THROW(makeWorld(c), std::invalid_argument);
  c.start_pose_w = Pose::fromYaw(Vec3(3, 33.5, 2.0), 0.5);
  const World w = makeWorld(c);
  EXPECT_TRUE(w.start_pose_w.position.isApprox(Vec3(3, 33.5, 2)));
}

// The start must not be boxed in: garage seed 5 once placed rooms in the cells beside the start
// cell, whose walls and the pillars left gaps narrower than the robot, so the robot could reach
// only the start's 8 x 8 m cell and all 16 targets were placed (and found, in 8 s) there.
TEST(World, TheStartReachesMostOfEveryGarage) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const World w = makeGarage(seed);
    const double share = Reachability(w, 0.3, 0.5).reachableShare();
    EXPECT_GT(share, 0.5) << "garage seed " << seed << ": the start reaches only " << share << " of the flight volume";
  }
}
