#include <gtest/gtest.h>

#include <set>

#include "slider/sim/targets.h"
#include "test_worlds.h"

using namespace slider::sim;

namespace {

// Distance from p to the nearest occupied voxel (box distance), searched within 3 voxels.
double distToOccupied(const VoxelWorld& g, const Vec3& p) {
  const Vec3i c = g.index(p);
  double best = 1e9;
  for (int dz = -3; dz <= 3; ++dz)
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const Vec3i v = c + Vec3i(dx, dy, dz);
        if (!g.isOccupied(v.x(), v.y(), v.z())) continue;
        const Vec3 lo = g.bounds().min + v.cast<double>() * g.resolution();
        const Vec3 q = p.cwiseMax(lo).cwiseMin(lo + Vec3::Constant(g.resolution()));
        best = std::min(best, (q - p).norm());
      }
  return best;
}

void checkTargets(const World& w) {
  const Reachability reach(w);
  ASSERT_GT(reach.reachableCount(), 1000u) << w.name;
  const TargetConfig cfg;
  const auto targets = placeTargets(w, reach, cfg);
  ASSERT_EQ(targets.size(), 16u) << w.name;
  std::set<int> ids;
  const double res = w.grid.resolution();
  for (const Target& t : targets) {
    ids.insert(t.tag_id);
    SCOPED_TRACE(w.name + " tag " + std::to_string(t.tag_id));
    EXPECT_NEAR(t.normal_w.norm(), 1.0, 1e-9);
    EXPECT_FALSE(w.grid.isOccupied(t.position_w)) << "target inside an obstacle";
    EXPECT_LE(distToOccupied(w.grid, t.position_w), res) << "target not on a surface";
    EXPECT_FALSE(w.grid.isOccupied(t.position_w + t.normal_w * res)) << "normal not outward";
    EXPECT_GE(t.position_w.z(), w.flight_z_min_m);
    EXPECT_LE(t.position_w.z(), w.flight_z_max_m);
    // Reachable: a collision-free, reachable viewing spot in front of the tag.
    bool reachable = false;
    for (double d : {0.6, 1.0, 1.5, 2.0, 2.5}) {
      const Vec3 vp = t.position_w + t.normal_w * d;
      reachable = reachable || (reach.reachable(vp) && !w.grid.sphereCollides(vp, 0.3));
    }
    EXPECT_TRUE(reachable);
  }
  EXPECT_EQ(ids.size(), 16u);
  EXPECT_EQ(*ids.begin(), 0);
  EXPECT_EQ(*ids.rbegin(), 15);
  // Same seed -> same targets; another seed -> different.
  EXPECT_EQ(placeTargets(w, reach, cfg), targets);
  TargetConfig other = cfg;
  other.seed = cfg.seed + 1;
  EXPECT_NE(placeTargets(w, reach, other), targets);
}

}  // namespace

TEST(Targets, ForestTargetsOnSurfacesReachable) { checkTargets(test::forest()); }
TEST(Targets, GarageTargetsOnSurfacesReachable) { checkTargets(test::garage()); }
TEST(Targets, CampusTargetsOnSurfacesReachable) { checkTargets(test::campus()); }

TEST(Targets, SealedRoomIsUnreachable) {
  World w = test::boxWorld(20, 20, 4);
  // A closed room (walls + roof) in the middle.
  w.grid.fillBox(Vec3(8, 8, 0), Vec3(8.3, 14, 4));
  w.grid.fillBox(Vec3(13.7, 8, 0), Vec3(14, 14, 4));
  w.grid.fillBox(Vec3(8, 8, 0), Vec3(14, 8.3, 4));
  w.grid.fillBox(Vec3(8, 13.7, 0), Vec3(14, 14, 4));
  const Reachability reach(w);
  EXPECT_TRUE(reach.reachable(Vec3(5, 5, 2)));
  EXPECT_FALSE(reach.reachable(Vec3(11, 11, 2)));
  // Open a 1.5 m door: now reachable.
  w.grid.fillBox(Vec3(10, 7.9, 0.1), Vec3(11.5, 8.4, 3.0), false);
  const Reachability reach2(w);
  EXPECT_TRUE(reach2.reachable(Vec3(11, 11, 2)));
  // Targets in the sealed world never land inside the room.
  w.grid.fillBox(Vec3(10, 7.9, 0.1), Vec3(11.5, 8.4, 3.0), true);
  const Reachability reach3(w);
  TargetConfig cfg;
  cfg.count = 6;
  cfg.min_separation_m = 2.0;
  for (const Target& t : placeTargets(w, reach3, cfg)) {
    const bool inside = t.position_w.x() > 8.3 && t.position_w.x() < 13.7 && t.position_w.y() > 8.3 && t.position_w.y() < 13.7;
    EXPECT_FALSE(inside);
  }
}

TEST(Targets, ConfigValidationAndImpossiblePlacement) {
  TargetConfig c;
  c.count = -1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = TargetConfig{};
  c.first_tag_id = 580;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = TargetConfig{};
  c.max_normal_z = 2;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  // An empty box world has only its ground: no vertical surface for a tag.
  World w = test::boxWorld(10, 10, 3);
  const Reachability reach(w);
  EXPECT_THROW(placeTargets(w, reach, TargetConfig{}), std::runtime_error);
}

TEST(Targets, SurfaceNormalOfAWall) {
  World w = test::boxWorld(10, 10, 4);
  w.grid.fillBox(Vec3(5.0, 0, 0), Vec3(6.0, 10, 4));
  const Vec3 n = surfaceNormal(w.grid, w.grid.index(Vec3(5.05, 5.05, 2.05)));
  EXPECT_GT(n.dot(Vec3(-1, 0, 0)), 0.99);
}
