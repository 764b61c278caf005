#include "slider/map/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace slider::map {
namespace {

// Calls fn(addr, idx_g) for every cell of box b (must lie inside the window), z fastest.
template <class Fn>
void forEachCell(const SlidingIndex& index, const IndexBox& b, Fn&& fn) {
  if (b.empty()) return;
  const Vec3i& s = index.size();
  Vec3i i;
  for (i.x() = b.min.x(); i.x() <= b.max.x(); ++i.x()) {
    const auto lx = static_cast<std::size_t>(posMod(i.x(), s.x()));
    for (i.y() = b.min.y(); i.y() <= b.max.y(); ++i.y()) {
      const auto ly = static_cast<std::size_t>(posMod(i.y(), s.y()));
      const std::size_t base = (lx * static_cast<std::size_t>(s.y()) + ly) * static_cast<std::size_t>(s.z());
      int lz = posMod(b.min.z(), s.z());
      for (i.z() = b.min.z(); i.z() <= b.max.z(); ++i.z()) {
        fn(base + static_cast<std::size_t>(lz), static_cast<const Vec3i&>(i));
        if (++lz == s.z()) lz = 0;
      }
    }
  }
}

}  // namespace

OccupancyGrid::OccupancyGrid(double resolution_m, const Vec3i& size_i, const Vec3i& center_g,
                             double inflation_radius_m)
    : index_(resolution_m, size_i, center_g), inflation_radius_m_(inflation_radius_m) {
  if (!std::isfinite(inflation_radius_m) || inflation_radius_m < 0.0)
    throw std::invalid_argument("inflation_radius_m must be finite and >= 0, got " +
                                std::to_string(inflation_radius_m));
  const double r_cells = inflation_radius_m / resolution_m;
  if (r_cells > 25.0)
    throw std::invalid_argument("inflation_radius_m: " + std::to_string(inflation_radius_m) +
                                " m is more than 25 cells; kernel too large");
  kernel_radius_i_ = static_cast<int>(std::floor(r_cells + 1e-9));
  const double r2 = r_cells * r_cells + 1e-9;
  kernel_cells_ = 0;
  const int k = kernel_radius_i_;
  for (int dx = -k; dx <= k; ++dx) {
    for (int dy = -k; dy <= k; ++dy) {
      const double rest = r2 - static_cast<double>(dx * dx + dy * dy);
      if (rest < 0.0) continue;
      const int dz = static_cast<int>(std::floor(std::sqrt(rest)));
      kernel_.push_back(KernelRun{dx, dy, -dz, dz});
      kernel_cells_ += static_cast<std::size_t>(2 * dz + 1);
    }
  }
  if (kernel_cells_ > kMaxKernelCells)
    throw std::invalid_argument("inflation_radius_m: kernel of " + std::to_string(kernel_cells_) + " cells too large");
  wide_ = kernel_cells_ > std::numeric_limits<std::uint8_t>::max();
  const std::size_t n = index_.cellCount();
  bits_.assign((n + 63) / 64, 0);
  if (wide_) counts16_.assign(n, 0); else counts8_.assign(n, 0);
}

void OccupancyGrid::inflate(const Vec3i& c, int delta, const IndexBox& region) {
  if (region.empty()) return;
  const Vec3i& s = index_.size();
  for (const KernelRun& r : kernel_) {
    const int x = c.x() + r.dx, y = c.y() + r.dy;
    if (x < region.min.x() || x > region.max.x() || y < region.min.y() || y > region.max.y()) continue;
    const int z0 = std::max(c.z() + r.dz_min, region.min.z());
    const int z1 = std::min(c.z() + r.dz_max, region.max.z());
    if (z0 > z1) continue;
    const std::size_t base = (static_cast<std::size_t>(posMod(x, s.x())) * static_cast<std::size_t>(s.y()) +
                              static_cast<std::size_t>(posMod(y, s.y()))) * static_cast<std::size_t>(s.z());
    int lz = posMod(z0, s.z());
    for (int z = z0; z <= z1; ++z) {
      const std::size_t a = base + static_cast<std::size_t>(lz);
      if (wide_) counts16_[a] = static_cast<std::uint16_t>(counts16_[a] + delta);
      else counts8_[a] = static_cast<std::uint8_t>(counts8_[a] + delta);
      if (++lz == s.z()) lz = 0;
    }
  }
}

void OccupancyGrid::inflateEntering(const Vec3i& c, const IndexBox& old_win, const IndexBox& new_win) {
  // Kernel cells in new_win \ old_win, as disjoint boxes; the kernel is clipped to each.
  const IndexBox kbox{c - Vec3i::Constant(kernel_radius_i_), c + Vec3i::Constant(kernel_radius_i_)};
  for (const IndexBox& e : boxDifference(new_win, old_win)) {
    const IndexBox part = e.intersect(kbox);
    if (!part.empty()) inflate(c, +1, part);
  }
}

bool OccupancyGrid::setOccupied(const Vec3i& idx_g) {
  if (!index_.inWindow(idx_g)) return false;
  const std::size_t a = index_.address(idx_g);
  if (bit(a)) return false;
  setBit(a);
  ++occupied_count_;
  inflate(idx_g, +1, index_.window());
  return true;
}

bool OccupancyGrid::clearOccupied(const Vec3i& idx_g) {
  if (!index_.inWindow(idx_g)) return false;
  const std::size_t a = index_.address(idx_g);
  if (!bit(a)) return false;
  clearBit(a);
  --occupied_count_;
  inflate(idx_g, -1, index_.window());
  return true;
}

void OccupancyGrid::clearBox(const IndexBox& b) {
  forEachCell(index_, b, [&](std::size_t a, const Vec3i&) {
    clearBit(a);
    if (wide_) counts16_[a] = 0; else counts8_[a] = 0;
  });
}

void OccupancyGrid::slideTo(const Vec3i& new_center_g, const std::function<void(const Vec3i&)>& on_cleared) {
  if (new_center_g == index_.center()) return;
  const IndexBox old_win = index_.window();
  const IndexBox new_win = index_.windowAt(new_center_g);
  const IndexBox stay = old_win.intersect(new_win);
  const std::vector<IndexBox> leaving = boxDifference(old_win, new_win);
  // 1. Occupied cells that leave: report, and drop their contribution to the cells that stay.
  for (const IndexBox& b : leaving) {
    forEachCell(index_, b, [&](std::size_t a, const Vec3i& i) {
      if (!bit(a)) return;
      if (on_cleared) on_cleared(i);
      inflate(i, -1, stay);
      clearBit(a);
      --occupied_count_;
    });
  }
  // 2. Their slots are reused by the entering cells: zero them.
  for (const IndexBox& b : leaving) clearBox(b);
  index_.setCenter(new_center_g);
  if (stay.empty() || occupied_count_ == 0) return;
  // 3. Entering cells get the counts of occupied cells still inside, within the kernel
  //    radius of the entering region (each such cell visited once).
  std::vector<IndexBox> bands;
  for (const IndexBox& e : boxDifference(new_win, old_win)) {
    IndexBox d{e.min - Vec3i::Constant(kernel_radius_i_), e.max + Vec3i::Constant(kernel_radius_i_)};
    d = d.intersect(stay);
    if (!d.empty()) bands.push_back(d);
  }
  for (std::size_t j = 0; j < bands.size(); ++j) {
    forEachCell(index_, bands[j], [&](std::size_t a, const Vec3i& i) {
      if (!bit(a)) return;
      for (std::size_t k = 0; k < j; ++k)
        if (bands[k].contains(i)) return;
      inflateEntering(i, old_win, new_win);
    });
  }
}

void OccupancyGrid::clear() {
  std::fill(bits_.begin(), bits_.end(), 0);
  std::fill(counts8_.begin(), counts8_.end(), 0);
  std::fill(counts16_.begin(), counts16_.end(), 0);
  occupied_count_ = 0;
}

void OccupancyGrid::reset(const Vec3i& center_g) {
  clear();
  index_.setCenter(center_g);
}

std::vector<Vec3i> OccupancyGrid::occupiedCells() const {
  std::vector<Vec3i> out;
  out.reserve(occupied_count_);
  for (std::size_t w = 0; w < bits_.size(); ++w) {
    std::uint64_t word = bits_[w];
    while (word != 0) {
      const int b = __builtin_ctzll(word);
      word &= word - 1;
      out.push_back(index_.localToGlobal(index_.addressToLocal(w * 64 + static_cast<std::size_t>(b))));
    }
  }
  std::sort(out.begin(), out.end(), [](const Vec3i& p, const Vec3i& q) {
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  });
  return out;
}

std::vector<Vec3i> OccupancyGrid::occupiedIn(const Aabb& box_w) const {
  std::vector<Vec3i> out;
  forEachOccupiedIn(box_w, [&](const Vec3i& i) { out.push_back(i); });
  return out;
}

bool OccupancyGrid::traverse(const Vec3& a_w, const Vec3& b_w,
                             const std::function<bool(const Vec3i&, double)>& fn) const {
  return walk(a_w, b_w, [&](const Vec3i& c, double t) { return fn(c, t); });
}

bool OccupancyGrid::lineFree(const Vec3& a_w, const Vec3& b_w, bool inflated) const {
  if (!a_w.allFinite() || !b_w.allFinite()) return false;
  const Vec3i end_cell = index_.toGlobal(b_w);
  const bool blocked = walk(a_w, b_w, [&](const Vec3i& c, double) {
    if (c == end_cell) return false;
    const std::size_t a = index_.address(c);
    return inflated ? countAt(a) != 0 : bit(a);
  });
  return !blocked;
}

std::optional<RayHit> OccupancyGrid::raycast(const Vec3& origin_w, const Vec3& dir_w, double max_range_m,
                                             bool inflated) const {
  const double n = dir_w.norm();
  if (!origin_w.allFinite() || !std::isfinite(n) || n <= 0.0 || !std::isfinite(max_range_m) || max_range_m <= 0.0)
    return std::nullopt;
  const Vec3 u = dir_w / n;
  std::optional<RayHit> hit;
  walk(origin_w, origin_w + u * max_range_m, [&](const Vec3i& c, double t) {
    const std::size_t a = index_.address(c);
    if (inflated ? countAt(a) == 0 : !bit(a)) return false;
    hit = RayHit{c, t * max_range_m, origin_w + u * (t * max_range_m)};
    return true;
  });
  return hit;
}

GridMemory OccupancyGrid::memoryBytes() const {
  GridMemory m;
  m.occupancy_bytes = bits_.capacity() * sizeof(std::uint64_t);
  m.inflation_bytes = counts8_.capacity() * sizeof(std::uint8_t) + counts16_.capacity() * sizeof(std::uint16_t) +
                      kernel_.capacity() * sizeof(KernelRun);
  return m;
}

}  // namespace slider::map
