#include "slider/map/sliding_index.h"

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <stdexcept>

namespace slider::map {
namespace {

TEST(SlidingIndex, PosModAndFloorHandleNegatives) {
  EXPECT_EQ(posMod(-1, 5), 4);
  EXPECT_EQ(posMod(-5, 5), 0);
  EXPECT_EQ(posMod(-6, 5), 4);
  EXPECT_EQ(posMod(7, 5), 2);
  const SlidingIndex idx(0.1, Vec3i(5, 5, 5), Vec3i::Zero());
  EXPECT_EQ(idx.toGlobal(Vec3(-0.05, 0.05, -0.1)), Vec3i(-1, 0, -1));
  EXPECT_EQ(idx.toGlobal(Vec3(-0.25, 0.25, -1.0)), Vec3i(-3, 2, -10));
  // cell centres map back to their cell
  for (int i = -50; i <= 50; ++i) EXPECT_EQ(idx.toGlobal(idx.cellCenter(Vec3i(i, -i, i))), Vec3i(i, -i, i));
}

TEST(SlidingIndex, NonFiniteAndHugeCoordinatesAreOutside) {
  const SlidingIndex idx(0.1, Vec3i(5, 5, 5), Vec3i::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(idx.inWindow(Vec3(nan, 0, 0)));
  EXPECT_FALSE(idx.inWindow(Vec3(1e300, 0, 0)));
  EXPECT_FALSE(idx.inWindow(Vec3(-std::numeric_limits<double>::infinity(), 0, 0)));
  EXPECT_TRUE(idx.inWindow(Vec3(0.0, -0.2, 0.24)));
  EXPECT_FALSE(idx.inWindow(Vec3(0.0, -0.21, 0.0)));  // idx -3
}

TEST(SlidingIndex, WindowBoundsAndMembership) {
  const SlidingIndex idx(0.5, Vec3i(5, 3, 1), Vec3i(-10, 4, -2));
  EXPECT_EQ(idx.window().min, Vec3i(-12, 3, -2));
  EXPECT_EQ(idx.window().max, Vec3i(-8, 5, -2));
  const Aabb b = idx.bounds();
  EXPECT_DOUBLE_EQ(b.min.x(), -6.0);
  EXPECT_DOUBLE_EQ(b.max.x(), -3.5);
  EXPECT_DOUBLE_EQ(b.min.z(), -1.0);
  EXPECT_DOUBLE_EQ(b.max.z(), -0.5);
  EXPECT_TRUE(idx.inWindow(Vec3i(-12, 5, -2)));
  EXPECT_FALSE(idx.inWindow(Vec3i(-13, 5, -2)));
  EXPECT_FALSE(idx.inWindow(Vec3i(-12, 5, -1)));
}

TEST(SlidingIndex, LocalIndexIsABijectionAndStableAcrossSlides) {
  SlidingIndex idx(0.1, Vec3i(7, 5, 3), Vec3i(-3, -8, 1));
  const Vec3i centres[] = {Vec3i(-3, -8, 1), Vec3i(-5, -9, 0), Vec3i(-11, -2, -4), Vec3i(2, 3, -1), Vec3i(-100, 50, 7)};
  for (const Vec3i& c : centres) {
    const IndexBox before = idx.window();
    std::set<std::size_t> addrs;
    Vec3i i;
    for (i.x() = before.min.x(); i.x() <= before.max.x(); ++i.x())
      for (i.y() = before.min.y(); i.y() <= before.max.y(); ++i.y())
        for (i.z() = before.min.z(); i.z() <= before.max.z(); ++i.z()) {
          const std::size_t a = idx.address(i);
          ASSERT_LT(a, idx.cellCount());
          addrs.insert(a);
          EXPECT_EQ(idx.localToGlobal(idx.addressToLocal(a)), i);
        }
    EXPECT_EQ(addrs.size(), idx.cellCount());
    // a cell staying in the window keeps its slot after the slide
    SlidingIndex moved = idx;
    moved.setCenter(c);
    const IndexBox stay = before.intersect(moved.window());
    for (i.x() = stay.min.x(); i.x() <= stay.max.x(); ++i.x())
      for (i.y() = stay.min.y(); i.y() <= stay.max.y(); ++i.y())
        for (i.z() = stay.min.z(); i.z() <= stay.max.z(); ++i.z()) EXPECT_EQ(moved.address(i), idx.address(i));
    // leaving and entering regions have the same size and use the same slots
    std::multiset<std::size_t> leave_slots, enter_slots;
    for (const IndexBox& b : idx.leavingBoxes(c))
      for (i.x() = b.min.x(); i.x() <= b.max.x(); ++i.x())
        for (i.y() = b.min.y(); i.y() <= b.max.y(); ++i.y())
          for (i.z() = b.min.z(); i.z() <= b.max.z(); ++i.z()) leave_slots.insert(idx.address(i));
    for (const IndexBox& b : idx.enteringBoxes(c))
      for (i.x() = b.min.x(); i.x() <= b.max.x(); ++i.x())
        for (i.y() = b.min.y(); i.y() <= b.max.y(); ++i.y())
          for (i.z() = b.min.z(); i.z() <= b.max.z(); ++i.z()) enter_slots.insert(moved.address(i));
    EXPECT_EQ(leave_slots, enter_slots);
    EXPECT_EQ(static_cast<std::int64_t>(leave_slots.size()), before.volume() - stay.volume());
    idx = moved;
  }
}

TEST(SlidingIndex, BoxDifferenceIsDisjointAndComplete) {
  const IndexBox a{Vec3i(-3, -2, -1), Vec3i(4, 5, 2)};
  const IndexBox bs[] = {IndexBox{Vec3i(-1, 0, 0), Vec3i(2, 2, 1)}, IndexBox{Vec3i(-10, -10, -10), Vec3i(10, 10, 10)},
                         IndexBox{Vec3i(3, 4, 2), Vec3i(9, 9, 9)}, IndexBox{Vec3i(20, 20, 20), Vec3i(21, 21, 21)}};
  for (const IndexBox& b : bs) {
    const auto parts = boxDifference(a, b);
    std::int64_t vol = 0;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      vol += parts[p].volume();
      EXPECT_TRUE(parts[p].intersect(b).empty());
      for (std::size_t q = p + 1; q < parts.size(); ++q) EXPECT_TRUE(parts[p].intersect(parts[q]).empty());
    }
    EXPECT_EQ(vol, a.volume() - a.intersect(b).volume());
  }
}

TEST(SlidingIndex, RejectsBadConfiguration) {
  EXPECT_THROW(SlidingIndex(0.1, Vec3i(4, 5, 5), Vec3i::Zero()), std::invalid_argument);
  EXPECT_THROW(SlidingIndex(0.1, Vec3i(5, 0, 5), Vec3i::Zero()), std::invalid_argument);
  EXPECT_THROW(SlidingIndex(0.0, Vec3i(5, 5, 5), Vec3i::Zero()), std::invalid_argument);
  EXPECT_THROW(SlidingIndex(std::numeric_limits<double>::quiet_NaN(), Vec3i(5, 5, 5), Vec3i::Zero()),
               std::invalid_argument);
  EXPECT_THROW(SlidingIndex(0.1, Vec3i(4095, 4095, 4095), Vec3i::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace slider::map
