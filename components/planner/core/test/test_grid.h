#pragma once
// A small dense occupancy grid implementing core::OccupancyQuery for tests and benchmarks:
// fixed world extent, a movable window (cube around a centre) outside of which everything is
// unknown (= free), and an inflated layer computed by a spherical dilation.
#include <cmath>
#include <random>
#include <vector>

#include "slider/core/occupancy_query.h"

namespace slider::planner::testutil {

using core::Aabb;
using core::Vec3;

class TestGrid final : public core::OccupancyQuery {
 public:
  TestGrid(const Vec3& min_w, const Vec3& max_w, double res) : min_(min_w), res_(res) {
    for (int k = 0; k < 3; ++k) dim_[k] = static_cast<int>(std::ceil((max_w[k] - min_w[k]) / res));
    occ_.assign(size(), 0);
    inf_.assign(size(), 0);
    window_.min = min_w;
    window_.max = min_w + dim_.cast<double>() * res;
  }
  void setWindow(const Vec3& center, const Vec3& half) { window_ = Aabb{center - half, center + half}; }
  void setWindowBounds(const Aabb& b) { window_ = b; }
  void setOccupied(const Vec3& p) {
    long i = index(p);
    if (i >= 0) occ_[static_cast<std::size_t>(i)] = 1;
  }
  void addBox(const Vec3& lo, const Vec3& hi) {
    for (double x = lo.x(); x <= hi.x() + 1e-9; x += res_ * 0.5)
      for (double y = lo.y(); y <= hi.y() + 1e-9; y += res_ * 0.5)
        for (double z = lo.z(); z <= hi.z() + 1e-9; z += res_ * 0.5) setOccupied(Vec3(x, y, z));
  }
  // Dilates the occupied cells by radius (m).
  void inflate(double radius) {
    inf_ = occ_;
    const int r = static_cast<int>(std::ceil(radius / res_));
    std::vector<Eigen::Vector3i> offs;
    for (int dz = -r; dz <= r; ++dz)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if ((dx * dx + dy * dy + dz * dz) * res_ * res_ <= radius * radius + 1e-9) offs.emplace_back(dx, dy, dz);
    for (int z = 0; z < dim_.z(); ++z)
      for (int y = 0; y < dim_.y(); ++y)
        for (int x = 0; x < dim_.x(); ++x) {
          if (!occ_[lin(x, y, z)]) continue;
          for (const auto& o : offs) {
            const int a = x + o.x(), b = y + o.y(), c = z + o.z();
            if (a < 0 || b < 0 || c < 0 || a >= dim_.x() || b >= dim_.y() || c >= dim_.z()) continue;
            inf_[lin(a, b, c)] = 1;
          }
        }
  }

  double resolution() const override { return res_; }
  bool inWindow(const Vec3& p) const override { return window_.contains(p); }
  bool isOccupied(const Vec3& p) const override { return test(occ_, p); }
  bool isInflated(const Vec3& p) const override { return test(inf_, p); }
  bool lineFree(const Vec3& a, const Vec3& b, bool inflated) const override {
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / (0.25 * res_))));
    const long end_cell = index(b);
    for (int i = 0; i <= n; ++i) {
      const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
      if (index(p) == end_cell && end_cell >= 0) continue;
      if (inflated ? isInflated(p) : isOccupied(p)) return false;
    }
    return true;
  }
  Aabb windowBounds() const override { return window_; }

 private:
  std::size_t size() const { return static_cast<std::size_t>(dim_.x()) * dim_.y() * dim_.z(); }
  std::size_t lin(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dim_.y() + y) * dim_.x() + x;
  }
  long index(const Vec3& p) const {
    int i[3];
    for (int k = 0; k < 3; ++k) {
      i[k] = static_cast<int>(std::floor((p[k] - min_[k]) / res_));
      if (i[k] < 0 || i[k] >= dim_[k]) return -1;
    }
    return static_cast<long>(lin(i[0], i[1], i[2]));
  }
  bool test(const std::vector<std::uint8_t>& layer, const Vec3& p) const {
    if (!window_.contains(p)) return false;
    const long i = index(p);
    return i >= 0 && layer[static_cast<std::size_t>(i)] != 0;
  }

  Vec3 min_;
  double res_;
  Eigen::Vector3i dim_;
  std::vector<std::uint8_t> occ_, inf_;
  Aabb window_;
};

// Random field of vertical cylinders (trees) in [lo, hi] keeping `keep_free` points clear.
inline void addForest(TestGrid& g, const Vec3& lo, const Vec3& hi, int trees, double r_max, std::mt19937& rng,
                      const std::vector<Vec3>& keep_free, double clear_radius) {
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), ur(0.15, r_max);
  const double res = g.resolution();
  for (int t = 0; t < trees; ++t) {
    const double cx = ux(rng), cy = uy(rng), r = ur(rng);
    bool ok = true;
    for (const auto& k : keep_free)
      if (std::hypot(k.x() - cx, k.y() - cy) < r + clear_radius) ok = false;
    if (!ok) continue;
    for (double x = cx - r; x <= cx + r; x += res * 0.5)
      for (double y = cy - r; y <= cy + r; y += res * 0.5)
        if (std::hypot(x - cx, y - cy) <= r)
          for (double z = lo.z(); z <= hi.z(); z += res * 0.5) g.setOccupied(Vec3(x, y, z));
  }
}

}  // namespace slider::planner::testutil
