// Tests of the synthetic world / scan generator used by the frontier tests and benchmark.
#include <gtest/gtest.h>

#include "synthetic_world.h"

namespace slider::frontier::testing {
namespace {

TEST(SyntheticWorld, LineFreeExcludesEndCellAndSeesWalls) {
  SyntheticWorld w(core::Aabb{core::Vec3(-5, -5, 0), core::Vec3(5, 5, 3)});
  w.addBox(core::Vec3(2.0, -1, 0), core::Vec3(2.2, 1, 3));
  EXPECT_FALSE(w.lineFree(core::Vec3(0, 0, 1.5), core::Vec3(4, 0, 1.5), false));
  EXPECT_TRUE(w.lineFree(core::Vec3(0, 0, 1.5), core::Vec3(2.05, 0, 1.5), false));  // ends in the wall cell
  EXPECT_TRUE(w.lineFree(core::Vec3(0, 2, 1.5), core::Vec3(4, 2, 1.5), false));     // passes beside it
  // Outside the window the wall is unknown = free.
  w.setWindow(core::Aabb{core::Vec3(-5, -5, 0), core::Vec3(1, 5, 3)});
  EXPECT_TRUE(w.lineFree(core::Vec3(0, 0, 1.5), core::Vec3(4, 0, 1.5), false));
  EXPECT_FALSE(w.isOccupied(core::Vec3(2.1, 0, 1.5)));
}

TEST(SyntheticWorld, ScanHitsWallAtItsDistance) {
  SyntheticWorld w(core::Aabb{core::Vec3(-5, -5, 0), core::Vec3(15, 5, 4)});
  w.addBox(core::Vec3(8.0, -2, 0.5), core::Vec3(8.2, 2, 3));
  const auto scan = generateScan(w, core::Pose::fromYaw(core::Vec3(0, 0, 1.5), 0.0), ScanPattern{});
  ASSERT_GT(scan.size(), 100u);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const core::Vec3f p = scan.point(i);
    EXPECT_NEAR(p.x(), 8.0, 0.01);
    EXPECT_LE(std::abs(p.y()), 2.05);
  }
}

}  // namespace
}  // namespace slider::frontier::testing
