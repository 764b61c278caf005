#include <gtest/gtest.h>

#include <cmath>

#include "slider/sim/rng.h"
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

TEST(VoxelWorld, BlockDdaMatchesPlainDda) {
  const World& w = test::forest();
  Rng rng(3);
  int same = 0, n = 20000;
  for (int i = 0; i < n; ++i) {
    const Vec3 o(rng.uniform(0, 90), rng.uniform(0, 70), rng.uniform(0.2, 3.8));
    const Vec3 d = Vec3(rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized();
    const double a = w.grid.raycastDistance(o, d, 20.0), b = w.grid.raycastReference(o, d, 20.0);
    if ((a < 0 && b < 0) || std::abs(a - b) < 1e-9) ++same;
  }
  EXPECT_GE(same, n - n / 1000) << "block DDA disagrees with the plain DDA";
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
