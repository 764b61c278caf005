#include "slider/map/occupancy_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace slider::map {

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
  counted_ = kernel_cells_ > 1;
  wide_ = kernel_cells_ > std::numeric_limits<std::uint8_t>::max();
  const std::size_t n = index_.cellCount();
  bits_.assign((n + 63) / 64, 0);
  if (!counted_) return;
  if (wide_) counts16_.assign(n, 0); else counts8_.assign(n, 0);
}

void OccupancyGrid::inflate(const Vec3i& c, int delta, const IndexBox& region) {
  if (!counted_ || region.empty()) return;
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

OccupancyGrid::Assigned OccupancyGrid::assignOccupied(const std::vector<std::int32_t>& cells) {
  std::vector<std::uint64_t> want(bits_.size(), 0);
  for (std::size_t i = 0; i + 2 < cells.size(); i += 3) {
    const Vec3i c(cells[i], cells[i + 1], cells[i + 2]);
    if (!index_.inWindow(c)) continue;
    const std::size_t a = index_.address(c);
    want[a >> 6] |= std::uint64_t{1} << (a & 63U);
  }
  Assigned r;
  for (std::size_t w = 0; w < bits_.size(); ++w) {
    std::uint64_t diff = bits_[w] ^ want[w];
    while (diff != 0) {
      const std::size_t a = w * 64 + static_cast<std::size_t>(std::countr_zero(diff));
      diff &= diff - 1;
      const Vec3i g = index_.localToGlobal(index_.addressToLocal(a));
      if ((want[w] >> (a & 63U)) & 1U) {
        setOccupied(g);
        ++r.added;
      } else {
        clearOccupied(g);
        ++r.removed;
      }
    }
  }
  return r;
}

void OccupancyGrid::clearRun(std::size_t addr, std::size_t len) {
  if (!counted_) {
  } else if (wide_) {
    std::fill_n(counts16_.begin() + static_cast<std::ptrdiff_t>(addr), len, std::uint16_t{0});
  } else {
    std::fill_n(counts8_.begin() + static_cast<std::ptrdiff_t>(addr), len, std::uint8_t{0});
  }
  const std::size_t end = addr + len;
  for (std::size_t w = addr >> 6; w <= (end - 1) >> 6; ++w) {
    const std::size_t lo = std::max(addr, w * 64) - w * 64, hi = std::min(end, w * 64 + 64) - w * 64;
    const std::uint64_t mask = (hi - lo == 64) ? ~std::uint64_t{0} : (((std::uint64_t{1} << (hi - lo)) - 1) << lo);
    bits_[w] &= ~mask;
  }
}

template <class Fn>
void OccupancyGrid::forEachOccupiedInRun(std::size_t addr, std::size_t len, const Vec3i& first, Fn&& fn) const {
  const std::size_t end = addr + len;
  for (std::size_t w = addr >> 6; w <= (end - 1) >> 6; ++w) {
    std::uint64_t word = bits_[w];
    while (word != 0) {
      const std::size_t a = w * 64 + static_cast<std::size_t>(__builtin_ctzll(word));
      word &= word - 1;
      if (a < addr || a >= end) continue;
      fn(Vec3i(first + Vec3i(0, 0, static_cast<int>(a - addr))));
    }
  }
}

void OccupancyGrid::slideTo(const Vec3i& new_center_g, const std::function<void(const Vec3i&)>& on_cleared,
                            const std::function<void(std::size_t, std::size_t)>& on_slots_cleared) {
  if (new_center_g == index_.center()) return;
  const IndexBox old_win = index_.window();
  const IndexBox new_win = index_.windowAt(new_center_g);
  const IndexBox stay = old_win.intersect(new_win);
  // 1. Leaving cells, run by run: report occupied ones, drop their contribution to the cells
  //    that stay, then zero the slots (the entering cells reuse them).
  for (const IndexBox& b : boxDifference(old_win, new_win)) {
    forEachSlotRun(index_, b, [&](std::size_t addr, std::size_t len, const Vec3i& first) {
      if (occupied_count_ != 0) {
        forEachOccupiedInRun(addr, len, first, [&](const Vec3i& i) {
          if (on_cleared) on_cleared(i);
          inflate(i, -1, stay);
          --occupied_count_;
        });
      }
      clearRun(addr, len);
      if (on_slots_cleared) on_slots_cleared(addr, len);
    });
  }
  index_.setCenter(new_center_g);
  if (!counted_ || stay.empty() || occupied_count_ == 0) return;
  // 2. Entering cells get the counts of occupied cells still inside, within the kernel
  //    radius of the entering region (each such cell visited once).
  const std::vector<IndexBox> entering = boxDifference(new_win, old_win);
  std::vector<IndexBox> bands;
  for (const IndexBox& e : entering) {
    IndexBox d{e.min - Vec3i::Constant(kernel_radius_i_), e.max + Vec3i::Constant(kernel_radius_i_)};
    d = d.intersect(stay);
    if (!d.empty()) bands.push_back(d);
  }
  for (std::size_t j = 0; j < bands.size(); ++j) {
    forEachSlotRun(index_, bands[j], [&](std::size_t addr, std::size_t len, const Vec3i& first) {
      forEachOccupiedInRun(addr, len, first, [&](const Vec3i& i) {
        for (std::size_t k = 0; k < j; ++k)
          if (bands[k].contains(i)) return;
        const IndexBox kbox{i - Vec3i::Constant(kernel_radius_i_), i + Vec3i::Constant(kernel_radius_i_)};
        for (const IndexBox& e : entering) {
          const IndexBox part = e.intersect(kbox);
          if (!part.empty()) inflate(i, +1, part);
        }
      });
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
  const bool blocked = walk(a_w, b_w, [&](const Vec3i& c, double, std::size_t a) {
    if (c == end_cell) return false;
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
  walk(origin_w, origin_w + u * max_range_m, [&](const Vec3i& c, double t, std::size_t a) {
    if (inflated ? countAt(a) == 0 : !bit(a)) return false;
    hit = RayHit{c, t * max_range_m, origin_w + u * (t * max_range_m)};
    return true;
  });
  return hit;
}

std::size_t OccupancyGrid::findBit(std::size_t a, std::size_t b, bool lowest) const {
  const std::size_t wa = a >> 6, wb = b >> 6;
  auto word = [&](std::size_t w) {
    std::uint64_t m = bits_[w];
    if (w == wa) m &= ~std::uint64_t{0} << (a & 63U);
    if (w == wb) m &= ~std::uint64_t{0} >> (63U - (b & 63U));
    return m;
  };
  if (lowest) {
    for (std::size_t w = wa; w <= wb; ++w)
      if (const std::uint64_t m = word(w)) return (w << 6) + static_cast<std::size_t>(std::countr_zero(m));
  } else {
    for (std::size_t w = wb + 1; w-- > wa;)
      if (const std::uint64_t m = word(w)) return (w << 6) + 63U - static_cast<std::size_t>(std::countl_zero(m));
  }
  return std::numeric_limits<std::size_t>::max();
}

std::optional<int> OccupancyGrid::firstOccupiedInColumn(int gx, int gy, int k_from, int k_to) const {
  const IndexBox w = index_.window();
  if (gx < w.min.x() || gx > w.max.x() || gy < w.min.y() || gy > w.max.y()) return std::nullopt;
  const bool up = k_to >= k_from;
  const int lo = std::max(std::min(k_from, k_to), w.min.z()), hi = std::min(std::max(k_from, k_to), w.max.z());
  if (lo > hi) return std::nullopt;
  // [lo, hi] holds at most size.z cells: slots posMod(lo) .. size.z - 1, then 0 .. (wrapped).
  const int sz = index_.size().z();
  const std::size_t base = index_.addressLocal(Vec3i(posMod(gx, index_.size().x()), posMod(gy, index_.size().y()), 0));
  const int s_lo = posMod(lo, sz);
  const int first_end = std::min(hi, lo + (sz - 1 - s_lo));  // the last k of the first run
  auto scan = [&](int k0, int k1) -> std::optional<int> {  // k0..k1 in contiguous slots
    const int s0 = posMod(k0, sz);
    const std::size_t a = base + static_cast<std::size_t>(s0), b = a + static_cast<std::size_t>(k1 - k0);
    const std::size_t hit = findBit(a, b, up);
    if (hit == std::numeric_limits<std::size_t>::max()) return std::nullopt;
    return k0 + static_cast<int>(hit - a);
  };
  if (up) {
    if (auto k = scan(lo, first_end)) return k;
    return first_end < hi ? scan(first_end + 1, hi) : std::nullopt;
  }
  if (first_end < hi)
    if (auto k = scan(first_end + 1, hi)) return k;
  return scan(lo, first_end);
}

bool OccupancyGrid::anyInflatedIn(const IndexBox& box) const {
  const IndexBox b = box.intersect(index_.window());
  if (b.empty()) return false;
  const Vec3i& size = index_.size();
  const int sz = size.z();
  // [b.min.z, b.max.z] holds at most size.z cells: slots s_lo .. s_lo + n - 1, wrapping once.
  const int s_lo = posMod(b.min.z(), sz), n = b.max.z() - b.min.z() + 1;
  const int run1 = std::min(n, sz - s_lo), run2 = n - run1;
  auto anyNonZero = [&](std::size_t a, int len) {
    if (!counted_) return findBit(a, a + static_cast<std::size_t>(len) - 1, true) != std::numeric_limits<std::size_t>::max();
    if (wide_) return std::any_of(counts16_.begin() + static_cast<std::ptrdiff_t>(a),
                                  counts16_.begin() + static_cast<std::ptrdiff_t>(a) + len, [](std::uint16_t c) { return c != 0; });
    return std::any_of(counts8_.begin() + static_cast<std::ptrdiff_t>(a),
                       counts8_.begin() + static_cast<std::ptrdiff_t>(a) + len, [](std::uint8_t c) { return c != 0; });
  };
  for (int gx = b.min.x(); gx <= b.max.x(); ++gx) {
    const int lx = posMod(gx, size.x());
    for (int gy = b.min.y(); gy <= b.max.y(); ++gy) {
      const std::size_t base = index_.addressLocal(Vec3i(lx, posMod(gy, size.y()), 0));
      if (anyNonZero(base + static_cast<std::size_t>(s_lo), run1)) return true;
      if (run2 > 0 && anyNonZero(base, run2)) return true;
    }
  }
  return false;
}

GridMemory OccupancyGrid::memoryBytes() const {
  GridMemory m;
  m.occupancy_bytes = bits_.capacity() * sizeof(std::uint64_t);
  m.inflation_bytes = counts8_.capacity() * sizeof(std::uint8_t) + counts16_.capacity() * sizeof(std::uint16_t) +
                      kernel_.capacity() * sizeof(KernelRun);
  return m;
}

}  // namespace slider::map
