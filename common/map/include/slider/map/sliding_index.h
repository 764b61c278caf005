#pragma once
// Ring-buffer index math of the robot-centred sliding grid (ROG-Map style). Pure integer
// arithmetic; no storage. Shared by sliding_map (the source) and every GridReplica.
//
// Coordinate convention (one axis drawn; x, y and z are alike):
//
//   world p_w (m)   ...  -0.2   -0.1    0.0    0.1    0.2    0.3  ...
//                          |      |      |      |      |      |
//   global idx_g           |  -2  |  -1  |   0  |   1  |   2  |       idx_g = floor(p_w / res)
//                                                                     centre = (idx_g + 0.5) * res
//
//   window: s = 2h + 1 cells (odd), centred on cell c (a global index):
//
//         idx_g:   c-h  ...  c-1   c   c+1  ...  c+h
//         idx_l:   posmod(idx_g, s)           (local slot in the ring buffer)
//
//   example s = 5 (h = 2), c = 1:   idx_g  -1  0  1  2  3
//                                   idx_l   4  0  1  2  3
//   slide to c = 2:                 idx_g   0  1  2  3  4      idx_g -1 left slot 4,
//                                   idx_l   0  1  2  3  4      idx_g  4 entered slot 4
//
//   A cell keeps its slot for as long as it stays in the window, so a slide only clears the
//   slabs that leave (which are exactly the slots the entering slabs reuse). Negative
//   coordinates need the positive modulo (posmod(-1, 5) = 4) and floor, not truncation.
//
//   Memory slot: address = (idx_l.x * s_y + idx_l.y) * s_z + idx_l.z  (z fastest).
//   Window bounds in metres: [(c - h) * res, (c + h + 1) * res) per axis.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"

namespace slider::map {

using core::Aabb;
using core::Vec3;
using core::Vec3i;

// Inclusive box of global indices. Empty when min > max on any axis.
struct IndexBox {
  Vec3i min = Vec3i::Zero();
  Vec3i max = Vec3i::Constant(-1);
  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  [[nodiscard]] bool contains(const Vec3i& i) const {
    return (i.array() >= min.array()).all() && (i.array() <= max.array()).all();
  }
  [[nodiscard]] std::int64_t volume() const;
  [[nodiscard]] IndexBox intersect(const IndexBox& o) const {
    return IndexBox{min.cwiseMax(o.min), max.cwiseMin(o.max)};
  }
  bool operator==(const IndexBox& o) const { return min == o.min && max == o.max; }
};

// a \ b as disjoint boxes (at most 6).
std::vector<IndexBox> boxDifference(const IndexBox& a, const IndexBox& b);

// Positive modulo: result in [0, m) for m > 0, also for negative a.
constexpr int posMod(int a, int m) {
  const int r = a % m;
  return r < 0 ? r + m : r;
}

class SlidingIndex {
 public:
  // Limits accepted by the constructor (and by GridReplica when validating updates).
  static constexpr int kMaxCellsPerAxis = 4095;
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 30;

  SlidingIndex() = default;  // 1x1x1 window at the origin, resolution 0.1 m
  // Throws std::invalid_argument naming the field: resolution_m finite in (0, 100];
  // size_i odd in [1, kMaxCellsPerAxis] per axis, product <= kMaxCells.
  SlidingIndex(double resolution_m, const Vec3i& size_i, const Vec3i& center_g);

  [[nodiscard]] double resolution() const { return res_; }
  [[nodiscard]] const Vec3i& size() const { return size_; }
  [[nodiscard]] const Vec3i& halfSize() const { return half_; }
  [[nodiscard]] const Vec3i& center() const { return center_; }
  [[nodiscard]] std::size_t cellCount() const {
    return static_cast<std::size_t>(size_.x()) * static_cast<std::size_t>(size_.y()) *
           static_cast<std::size_t>(size_.z());
  }
  void setCenter(const Vec3i& center_g) { center_ = center_g; }

  // floor(p / res) per axis. Non-finite or huge coordinates map to an index far outside
  // any window (never UB).
  // Inline: every ray cell, box-lattice sample and replica query starts here.
  [[nodiscard]] Vec3i toGlobal(const Vec3& p_w) const {
    return {axisIndex(p_w.x()), axisIndex(p_w.y()), axisIndex(p_w.z())};
  }
  // One axis of toGlobal: floor(v / resolution), clamped far outside any window (NaN too).
  [[nodiscard]] int axisIndex(double v) const {
    constexpr double kFar = 1.0e9;  // far outside any window, well inside int range
    double f = std::floor(v / res_);
    if (!(f >= -kFar)) f = -kFar;  // also catches NaN
    if (f > kFar) f = kFar;
    return static_cast<int>(f);
  }
  [[nodiscard]] Vec3 cellCenter(const Vec3i& idx_g) const {
    return (idx_g.cast<double>().array() + 0.5).matrix() * res_;
  }
  [[nodiscard]] bool inWindow(const Vec3i& idx_g) const {
    return ((idx_g - center_).cwiseAbs().array() <= half_.array()).all();
  }
  [[nodiscard]] bool inWindow(const Vec3& p_w) const;
  [[nodiscard]] Vec3i toLocal(const Vec3i& idx_g) const {
    return {posMod(idx_g.x(), size_.x()), posMod(idx_g.y(), size_.y()), posMod(idx_g.z(), size_.z())};
  }
  // The global index in the current window that owns local slot idx_l.
  [[nodiscard]] Vec3i localToGlobal(const Vec3i& idx_l) const;
  [[nodiscard]] std::size_t addressLocal(const Vec3i& idx_l) const {
    return (static_cast<std::size_t>(idx_l.x()) * static_cast<std::size_t>(size_.y()) +
            static_cast<std::size_t>(idx_l.y())) * static_cast<std::size_t>(size_.z()) +
           static_cast<std::size_t>(idx_l.z());
  }
  // Memory slot of a global index (meaningful only when inWindow(idx_g)).
  [[nodiscard]] std::size_t address(const Vec3i& idx_g) const { return addressLocal(toLocal(idx_g)); }
  [[nodiscard]] Vec3i addressToLocal(std::size_t addr) const;

  [[nodiscard]] IndexBox window() const { return windowAt(center_); }
  [[nodiscard]] IndexBox windowAt(const Vec3i& center_g) const { return IndexBox{center_g - half_, center_g + half_}; }
  // Window bounds in metres (world frame).
  [[nodiscard]] Aabb bounds() const;
  // Global-index box of the cells a metric box touches, clipped to the window (may be empty).
  [[nodiscard]] IndexBox boxToIndex(const Aabb& box_w) const;

  // Disjoint boxes of the cells that leave (old window \ new window) / enter
  // (new window \ old window) when the centre moves to new_center_g.
  [[nodiscard]] std::vector<IndexBox> leavingBoxes(const Vec3i& new_center_g) const {
    return boxDifference(window(), windowAt(new_center_g));
  }
  [[nodiscard]] std::vector<IndexBox> enteringBoxes(const Vec3i& new_center_g) const {
    return boxDifference(windowAt(new_center_g), window());
  }

  bool operator==(const SlidingIndex& o) const {
    return res_ == o.res_ && size_ == o.size_ && center_ == o.center_;
  }

 private:
  double res_ = 0.1;
  Vec3i size_ = Vec3i::Ones();
  Vec3i half_ = Vec3i::Zero();
  Vec3i center_ = Vec3i::Zero();
};

}  // namespace slider::map
