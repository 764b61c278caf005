#include "slider/map/sliding_index.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace slider::map {

std::int64_t IndexBox::volume() const {
  if (empty()) return 0;
  const Vec3i d = max - min + Vec3i::Ones();
  return static_cast<std::int64_t>(d.x()) * d.y() * d.z();
}

std::vector<IndexBox> boxDifference(const IndexBox& a, const IndexBox& b) {
  std::vector<IndexBox> out;
  if (a.empty()) return out;
  if (a.intersect(b).empty()) {
    out.push_back(a);
    return out;
  }
  IndexBox rest = a;  // shrinks to a ∩ b axis by axis
  for (int ax = 0; ax < 3; ++ax) {
    if (rest.min[ax] < b.min[ax]) {
      IndexBox s = rest;
      s.max[ax] = b.min[ax] - 1;
      out.push_back(s);
      rest.min[ax] = b.min[ax];
    }
    if (rest.max[ax] > b.max[ax]) {
      IndexBox s = rest;
      s.min[ax] = b.max[ax] + 1;
      out.push_back(s);
      rest.max[ax] = b.max[ax];
    }
  }
  return out;
}

SlidingIndex::SlidingIndex(double resolution_m, const Vec3i& size_i, const Vec3i& center_g)
    : res_(resolution_m), size_(size_i), center_(center_g) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0 || resolution_m > 100.0)
    throw std::invalid_argument("resolution_m must be finite in (0, 100], got " + std::to_string(resolution_m));
  std::int64_t cells = 1;
  for (int ax = 0; ax < 3; ++ax) {
    const int s = size_i[ax];
    if (s < 1 || s > kMaxCellsPerAxis || s % 2 == 0)
      throw std::invalid_argument("window_size_i[" + std::to_string(ax) + "] must be odd in [1, " +
                                  std::to_string(kMaxCellsPerAxis) + "], got " + std::to_string(s));
    cells *= s;
  }
  if (cells > kMaxCells)
    throw std::invalid_argument("window_size_i: " + std::to_string(cells) + " cells exceed the limit of " +
                                std::to_string(kMaxCells));
  half_ = (size_ - Vec3i::Ones()) / 2;
}

bool SlidingIndex::inWindow(const Vec3& p_w) const {
  return p_w.allFinite() && inWindow(toGlobal(p_w));
}

Vec3i SlidingIndex::localToGlobal(const Vec3i& idx_l) const {
  const Vec3i lo = center_ - half_;
  Vec3i g;
  for (int ax = 0; ax < 3; ++ax) g[ax] = lo[ax] + posMod(idx_l[ax] - lo[ax], size_[ax]);
  return g;
}

Vec3i SlidingIndex::addressToLocal(std::size_t addr) const {
  const auto sz = static_cast<std::size_t>(size_.z());
  const auto sy = static_cast<std::size_t>(size_.y());
  const auto lz = static_cast<int>(addr % sz);
  addr /= sz;
  const auto ly = static_cast<int>(addr % sy);
  const auto lx = static_cast<int>(addr / sy);
  return {lx, ly, lz};
}

Aabb SlidingIndex::bounds() const {
  Aabb b;
  b.min = (center_ - half_).cast<double>() * res_;
  b.max = (center_ + half_ + Vec3i::Ones()).cast<double>() * res_;
  return b;
}

IndexBox SlidingIndex::boxToIndex(const Aabb& box_w) const {
  if (box_w.empty() || !box_w.min.allFinite() || !box_w.max.allFinite()) return IndexBox{};
  return IndexBox{toGlobal(box_w.min), toGlobal(box_w.max)}.intersect(window());
}

}  // namespace slider::map
