#pragma once
// Two-state (occupied / unknown) ring-buffer grid with an inflated layer. This is the ONE
// occupancy mechanism of the project: sliding_map owns one (and feeds it from hit counting),
// every GridReplica owns one (and feeds it from map/update). Same code, same cells.
//
// Inflated layer: per cell the number of occupied cells inside the window whose centre lies
// within inflation_radius_m of this cell's centre (a sphere kernel of offsets). Counting makes
// removal exact. A radius under one cell inflates nothing beyond the cell itself: no counts are
// kept then and the inflated layer is the occupied one. Only cells inside the window are counted: an occupied cell that leaves the
// window stops inflating its neighbours (outside the window is unknown = free), and cells that
// enter the window are given the counts of the occupied cells already inside.
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "slider/map/sliding_index.h"

namespace slider::map {

struct RayHit {
  Vec3i idx_g = Vec3i::Zero();   // the first occupied (or inflated) cell on the ray
  double distance_m = 0.0;       // along the ray, from the origin to where it enters that cell
  Vec3 point_w = Vec3::Zero();   // origin + dir * distance_m
};

struct GridMemory {
  std::size_t occupancy_bytes = 0;  // occupied bit field
  std::size_t inflation_bytes = 0;  // inflation counts + kernel
  [[nodiscard]] std::size_t total() const { return occupancy_bytes + inflation_bytes; }
};

// Calls fn(first_addr, len, first_idx_g) for every run of consecutive slots of box b (which
// must lie inside the window): the cells (x, y, z0 .. z0 + len - 1) with consecutive memory
// addresses (a z-run, split where the ring wraps).
template <class Fn>
void forEachSlotRun(const SlidingIndex& index, const IndexBox& b, Fn&& fn) {
  if (b.empty()) return;
  const Vec3i& s = index.size();
  const int lz0 = posMod(b.min.z(), s.z());
  const int nz = b.max.z() - b.min.z() + 1;
  const int first_len = std::min(nz, s.z() - lz0);
  const int ly0 = posMod(b.min.y(), s.y());
  Vec3i i;
  // The local x / y indices follow the global ones incrementally (no division per column: a
  // z slide clears one short run in every column of the window).
  int lx = posMod(b.min.x(), s.x());
  for (i.x() = b.min.x(); i.x() <= b.max.x(); ++i.x(), lx = lx + 1 == s.x() ? 0 : lx + 1) {
    int ly = ly0;
    for (i.y() = b.min.y(); i.y() <= b.max.y(); ++i.y(), ly = ly + 1 == s.y() ? 0 : ly + 1) {
      const std::size_t base = (static_cast<std::size_t>(lx) * static_cast<std::size_t>(s.y()) + static_cast<std::size_t>(ly)) *
                               static_cast<std::size_t>(s.z());
      i.z() = b.min.z();
      fn(base + static_cast<std::size_t>(lz0), static_cast<std::size_t>(first_len), static_cast<const Vec3i&>(i));
      if (first_len < nz) {
        i.z() = b.min.z() + first_len;
        fn(base, static_cast<std::size_t>(nz - first_len), static_cast<const Vec3i&>(i));
      }
    }
  }
}

class OccupancyGrid {
 public:
  // Largest kernel (cells in the inflation sphere); radius <= ~2.4 m at 0.1 m resolution.
  static constexpr std::size_t kMaxKernelCells = 65535;

  // Throws std::invalid_argument naming the field (see SlidingIndex; inflation_radius_m
  // finite, >= 0, kernel <= kMaxKernelCells).
  OccupancyGrid(double resolution_m, const Vec3i& size_i, const Vec3i& center_g, double inflation_radius_m);

  [[nodiscard]] const SlidingIndex& index() const { return index_; }
  [[nodiscard]] double inflationRadius() const { return inflation_radius_m_; }
  [[nodiscard]] std::size_t kernelCells() const { return kernel_cells_; }

  [[nodiscard]] bool occupiedAt(const Vec3i& idx_g) const {
    return index_.inWindow(idx_g) && bit(index_.address(idx_g));
  }
  [[nodiscard]] bool inflatedAt(const Vec3i& idx_g) const {
    return index_.inWindow(idx_g) && countAt(index_.address(idx_g)) != 0;
  }
  // Inflation count of a cell (0 outside the window).
  [[nodiscard]] std::uint32_t inflationCount(const Vec3i& idx_g) const {
    return index_.inWindow(idx_g) ? countAt(index_.address(idx_g)) : 0U;
  }

  // Change one cell; true when its state changed. Cells outside the window are ignored.
  bool setOccupied(const Vec3i& idx_g);
  bool clearOccupied(const Vec3i& idx_g);
  // Makes the occupied set equal to `cells` (flat x y z global indices; cells outside the
  // window are ignored) by changing only the cells that differ, so the inflation kernel runs
  // around those alone: a replica that follows the deltas gets each keyframe for the price of
  // one delta, where resetting and setting every cell ran the kernel around all of them.
  struct Assigned { std::size_t added = 0, removed = 0; };
  Assigned assignOccupied(const std::vector<std::int32_t>& cells);

  // Moves the window centre. Cells that leave are cleared (on_cleared is called with the
  // global index of every occupied cell that left, before it is cleared); inflation counts of
  // the remaining cells drop their contributions, entering cells get theirs. on_slots_cleared
  // (first slot address, slot count) reports every contiguous run of slots that was cleared,
  // so an owner can clear its own per-slot arrays (sliding_map's hit counters).
  void slideTo(const Vec3i& new_center_g, const std::function<void(const Vec3i&)>& on_cleared = {},
               const std::function<void(std::size_t, std::size_t)>& on_slots_cleared = {});
  // Forgets everything (window centre unchanged).
  void clear();
  // Clears and re-centres.
  void reset(const Vec3i& center_g);

  [[nodiscard]] std::size_t occupiedCount() const { return occupied_count_; }
  // Every occupied cell, sorted lexicographically (x, then y, then z).
  [[nodiscard]] std::vector<Vec3i> occupiedCells() const;
  // Every occupied cell whose cell touches box_w (metres), in no particular order.
  template <class Fn>
  void forEachOccupiedIn(const Aabb& box_w, Fn&& fn) const {
    const IndexBox b = index_.boxToIndex(box_w);
    if (b.empty()) return;
    Vec3i i;
    for (i.x() = b.min.x(); i.x() <= b.max.x(); ++i.x())
      for (i.y() = b.min.y(); i.y() <= b.max.y(); ++i.y())
        for (i.z() = b.min.z(); i.z() <= b.max.z(); ++i.z())
          if (bit(index_.address(i))) fn(static_cast<const Vec3i&>(i));
  }
  [[nodiscard]] std::vector<Vec3i> occupiedIn(const Aabb& box_w) const;

  // Line of sight from a to b (Amanatides-Woo 3D DDA): false when a cell on the segment other
  // than the cell of b is occupied (inflated=true: inflated). Cells outside the window are
  // unknown = free. Non-finite input: false.
  [[nodiscard]] bool lineFree(const Vec3& a_w, const Vec3& b_w, bool inflated) const;
  // First occupied (inflated=true: inflated) cell along origin + t * dir, t in [0, max_range_m]
  // (dir need not be unit length). nullopt when none inside the window, or on bad input.
  [[nodiscard]] std::optional<RayHit> raycast(const Vec3& origin_w, const Vec3& dir_w, double max_range_m,
                                              bool inflated = false) const;
  // Visits the cells of segment a->b (inside the window, in order, including b's cell) until
  // fn(idx_g, t_enter in [0,1]) returns true. Returns true when stopped by fn.
  bool traverse(const Vec3& a_w, const Vec3& b_w, const std::function<bool(const Vec3i&, double)>& fn) const;

  // The same walk without std::function: visit(idx_g, t_enter) -> bool (true stops), or
  // visit(idx_g, t_enter, address) with the cell's memory slot.
  template <class Visit>
  bool walk(const Vec3& a_w, const Vec3& b_w, Visit&& visit) const;

  // The cells (gx, gy, k) for k from k_from to k_to inclusive (either direction): the first
  // occupied one met, or nullopt (cells outside the window are unknown = free). A column's
  // slots are contiguous in memory (z fastest), so this scans 64 cells per word.
  [[nodiscard]] std::optional<int> firstOccupiedInColumn(int gx, int gy, int k_from, int k_to) const;
  // True when a cell of box b (global indices, inclusive; the part outside the window is
  // unknown = free) is inflated. Scans each column's z run as contiguous counts.
  [[nodiscard]] bool anyInflatedIn(const IndexBox& b) const;

  [[nodiscard]] GridMemory memoryBytes() const;

 private:
  // The lowest (or highest) set bit in bit addresses [a, b], or SIZE_MAX.
  [[nodiscard]] std::size_t findBit(std::size_t a, std::size_t b, bool lowest) const;
  struct KernelRun { int dx, dy, dz_min, dz_max; };

  [[nodiscard]] bool bit(std::size_t a) const { return ((bits_[a >> 6] >> (a & 63U)) & 1U) != 0; }
  void setBit(std::size_t a) { bits_[a >> 6] |= (std::uint64_t{1} << (a & 63U)); }
  void clearBit(std::size_t a) { bits_[a >> 6] &= ~(std::uint64_t{1} << (a & 63U)); }
  [[nodiscard]] std::uint32_t countAt(std::size_t a) const {
    if (!counted_) return bit(a) ? 1U : 0U;
    return wide_ ? counts16_[a] : counts8_[a];
  }
  // Adds delta (+1 / -1) to the count of every kernel cell around c that lies in `region`.
  void inflate(const Vec3i& c, int delta, const IndexBox& region);
  template <class Fn>
  void forEachOccupiedInRun(std::size_t addr, std::size_t len, const Vec3i& first, Fn&& fn) const;
  void clearRun(std::size_t addr, std::size_t len);

  SlidingIndex index_;
  double inflation_radius_m_ = 0.0;
  std::vector<KernelRun> kernel_;
  int kernel_radius_i_ = 0;
  std::size_t kernel_cells_ = 1;
  bool counted_ = true;                  // false: the kernel is the cell alone (radius < 1 cell), no counts kept
  bool wide_ = false;                    // counts need 16 bits (kernel > 255 cells)
  std::vector<std::uint64_t> bits_;      // occupied flags, one bit per slot
  std::vector<std::uint8_t> counts8_;    // inflation counts (narrow kernel)
  std::vector<std::uint16_t> counts16_;  // inflation counts (wide kernel)
  std::size_t occupied_count_ = 0;
};

template <class Visit>
inline bool OccupancyGrid::walk(const Vec3& a_w, const Vec3& b_w, Visit&& visit) const {
  if (!a_w.allFinite() || !b_w.allFinite()) return false;
  const Vec3 d = b_w - a_w;
  const Aabb wb = index_.bounds();
  // Clip the segment to the window (outside is unknown = free: nothing to visit there).
  double t0 = 0.0, t1 = 1.0;
  for (int ax = 0; ax < 3; ++ax) {
    if (std::abs(d[ax]) < 1e-12) {
      if (a_w[ax] < wb.min[ax] || a_w[ax] >= wb.max[ax]) return false;
      continue;
    }
    double ta = (wb.min[ax] - a_w[ax]) / d[ax];
    double tb = (wb.max[ax] - a_w[ax]) / d[ax];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return false;
  const double res = index_.resolution();
  const IndexBox win = index_.window();
  Vec3i cell = index_.toGlobal(a_w + t0 * d).cwiseMax(win.min).cwiseMin(win.max);
  const Vec3i end_cell = index_.toGlobal(b_w);
  Vec3i step;
  Vec3 t_max, t_delta;
  for (int ax = 0; ax < 3; ++ax) {
    if (d[ax] > 0.0) {
      step[ax] = 1;
      t_max[ax] = ((cell[ax] + 1) * res - a_w[ax]) / d[ax];
      t_delta[ax] = res / d[ax];
    } else if (d[ax] < 0.0) {
      step[ax] = -1;
      t_max[ax] = (cell[ax] * res - a_w[ax]) / d[ax];
      t_delta[ax] = -res / d[ax];
    } else {
      step[ax] = 0;
      t_max[ax] = std::numeric_limits<double>::infinity();
      t_delta[ax] = std::numeric_limits<double>::infinity();
    }
  }
  double t_enter = t0;
  const std::int64_t max_steps = static_cast<std::int64_t>(index_.size().sum()) + 8;
  // The ring-buffer slot and its address follow the cell incrementally (no modulo or address
  // arithmetic per cell); each axis's step is written out with a constant axis so that the
  // walk's state stays in registers.
  const Vec3i size = index_.size();
  Vec3i local = index_.toLocal(cell);
  std::size_t addr = index_.addressLocal(local);
  const std::size_t stride[3] = {static_cast<std::size_t>(size.y()) * static_cast<std::size_t>(size.z()),
                                 static_cast<std::size_t>(size.z()), 1};
  auto advance = [&](auto axis) {  // false: the walk left the window
    constexpr int m = decltype(axis)::value;
    t_enter = t_max[m];
    cell[m] += step[m];
    t_max[m] += t_delta[m];
    if (cell[m] < win.min[m] || cell[m] > win.max[m]) return false;
    local[m] += step[m];
    if (step[m] > 0) {
      addr += stride[m];
      if (local[m] == size[m]) {
        local[m] = 0;
        addr -= static_cast<std::size_t>(size[m]) * stride[m];
      }
    } else {
      addr -= stride[m];
      if (local[m] < 0) {
        local[m] = size[m] - 1;
        addr += static_cast<std::size_t>(size[m]) * stride[m];
      }
    }
    return true;
  };
  for (std::int64_t n = 0; n < max_steps; ++n) {
    if constexpr (std::is_invocable_v<Visit, const Vec3i&, double, std::size_t>) {
      if (visit(static_cast<const Vec3i&>(cell), t_enter, addr)) return true;
    } else {
      if (visit(static_cast<const Vec3i&>(cell), t_enter)) return true;
    }
    if (cell == end_cell) return false;
    // The axis of the nearest face (ties: the lowest axis).
    if (t_max[1] < t_max[0]) {
      if (t_max[2] < t_max[1]) {
        if (t_max[2] > t1 || !advance(std::integral_constant<int, 2>{})) return false;
      } else if (t_max[1] > t1 || !advance(std::integral_constant<int, 1>{})) {
        return false;
      }
    } else if (t_max[2] < t_max[0]) {
      if (t_max[2] > t1 || !advance(std::integral_constant<int, 2>{})) return false;
    } else if (t_max[0] > t1 || !advance(std::integral_constant<int, 0>{})) {
      return false;
    }
  }
  return false;
}

}  // namespace slider::map
