#pragma once
// A small dense occupancy grid implementing core::OccupancyQuery, for unit tests and the
// synthetic benchmarks of the viewpoint and topology cores (the real map is
// slider::map::GridReplica). Obstacles are rasterised from boxes and vertical cylinders; the
// inflated layer is the same primitives grown by the robot radius. Everything outside the
// grid (= the window) is unknown and therefore free.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/occupancy_query.h"

namespace slider::testing {

class DenseTestGrid final : public core::OccupancyQuery {
 public:
  // Grid covering [min_w, max_w] (the window) at `resolution_m`.
  DenseTestGrid(const core::Vec3& min_w, const core::Vec3& max_w, double resolution_m, double inflation_m)
      : res_(resolution_m), inflation_(inflation_m) {
    reset(min_w, max_w);
  }

  // Moves / resizes the window and clears it (the caller re-adds the obstacles it sees).
  void reset(const core::Vec3& min_w, const core::Vec3& max_w) {
    origin_ = min_w;
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(std::ceil((max_w[a] - min_w[a]) / res_)));
    occ_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], 0);
  }

  void addBox(const core::Vec3& bmin, const core::Vec3& bmax) {
    rasterBox(bmin, bmax, kOcc);
    rasterBox(bmin - core::Vec3::Constant(inflation_), bmax + core::Vec3::Constant(inflation_), kInfl);
  }
  // Vertical cylinder (axis along z) from z0 to z1.
  void addCylinder(double cx, double cy, double radius, double z0, double z1) {
    rasterCylinder(cx, cy, radius, z0, z1, kOcc);
    rasterCylinder(cx, cy, radius + inflation_, z0 - inflation_, z1 + inflation_, kInfl);
  }

  [[nodiscard]] double resolution() const override { return res_; }
  [[nodiscard]] bool inWindow(const core::Vec3& p) const override {
    int i[3];
    return index(p, i);
  }
  [[nodiscard]] bool isOccupied(const core::Vec3& p) const override { return test(p, kOcc); }
  [[nodiscard]] bool isInflated(const core::Vec3& p) const override { return test(p, kInfl); }
  [[nodiscard]] core::Aabb windowBounds() const override {
    core::Aabb b;
    b.min = origin_;
    b.max = origin_ + core::Vec3(dims_[0], dims_[1], dims_[2]) * res_;
    return b;
  }
  // Amanatides-Woo traversal; the end cell is excluded; cells outside the grid are free.
  [[nodiscard]] bool lineFree(const core::Vec3& a, const core::Vec3& b, bool inflated) const override {
    const std::uint8_t bit = inflated ? kInfl : kOcc;
    const core::Vec3 ga = (a - origin_) / res_;
    const core::Vec3 gb = (b - origin_) / res_;
    long c[3], e[3], step[3];
    double tmax[3], tdelta[3];
    const core::Vec3 d = gb - ga;
    for (int k = 0; k < 3; ++k) {
      c[k] = static_cast<long>(std::floor(ga[k]));
      e[k] = static_cast<long>(std::floor(gb[k]));
      if (d[k] > 0) {
        step[k] = 1;
        tdelta[k] = 1.0 / d[k];
        tmax[k] = (static_cast<double>(c[k]) + 1.0 - ga[k]) / d[k];
      } else if (d[k] < 0) {
        step[k] = -1;
        tdelta[k] = -1.0 / d[k];
        tmax[k] = (ga[k] - static_cast<double>(c[k])) / -d[k];
      } else {
        step[k] = 0;
        tdelta[k] = tmax[k] = 1e300;
      }
    }
    const long max_steps = std::labs(e[0] - c[0]) + std::labs(e[1] - c[1]) + std::labs(e[2] - c[2]) + 3;
    for (long n = 0; n < max_steps; ++n) {
      if (c[0] == e[0] && c[1] == e[1] && c[2] == e[2]) return true;
      if (cellBit(c, bit)) return false;
      int k = 0;
      if (tmax[1] < tmax[k]) k = 1;
      if (tmax[2] < tmax[k]) k = 2;
      if (tmax[k] > 1.0) return true;  // passed b's cell boundary numerically
      c[k] += step[k];
      tmax[k] += tdelta[k];
    }
    return true;
  }

  [[nodiscard]] std::size_t occupiedCells() const {
    return static_cast<std::size_t>(std::count_if(occ_.begin(), occ_.end(), [](std::uint8_t v) { return (v & kOcc) != 0; }));
  }

 private:
  static constexpr std::uint8_t kOcc = 1, kInfl = 2;

  bool index(const core::Vec3& p, int* i) const {
    for (int k = 0; k < 3; ++k) {
      const double g = (p[k] - origin_[k]) / res_;
      if (!(g >= 0.0) || g >= dims_[k]) return false;  // also rejects NaN
      i[k] = static_cast<int>(g);
    }
    return true;
  }
  bool test(const core::Vec3& p, std::uint8_t bit) const {
    int i[3];
    if (!index(p, i)) return false;
    return (occ_[flat(i[0], i[1], i[2])] & bit) != 0;
  }
  bool cellBit(const long* c, std::uint8_t bit) const {
    for (int k = 0; k < 3; ++k)
      if (c[k] < 0 || c[k] >= dims_[k]) return false;
    return (occ_[flat(static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2]))] & bit) != 0;
  }
  [[nodiscard]] std::size_t flat(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }
  void cellRange(const core::Vec3& bmin, const core::Vec3& bmax, int* lo, int* hi) const {
    for (int k = 0; k < 3; ++k) {
      // cells whose centre lies inside [bmin, bmax]
      lo[k] = std::max(0, static_cast<int>(std::ceil((bmin[k] - origin_[k]) / res_ - 0.5)));
      hi[k] = std::min(dims_[k] - 1, static_cast<int>(std::floor((bmax[k] - origin_[k]) / res_ - 0.5)));
    }
  }
  void rasterBox(const core::Vec3& bmin, const core::Vec3& bmax, std::uint8_t bit) {
    int lo[3], hi[3];
    cellRange(bmin, bmax, lo, hi);
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) occ_[flat(x, y, z)] |= bit;
  }
  void rasterCylinder(double cx, double cy, double r, double z0, double z1, std::uint8_t bit) {
    int lo[3], hi[3];
    cellRange(core::Vec3(cx - r, cy - r, z0), core::Vec3(cx + r, cy + r, z1), lo, hi);
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const double px = origin_[0] + (x + 0.5) * res_ - cx, py = origin_[1] + (y + 0.5) * res_ - cy;
        if (px * px + py * py > r * r) continue;
        for (int z = lo[2]; z <= hi[2]; ++z) occ_[flat(x, y, z)] |= bit;
      }
  }

  double res_;
  double inflation_;
  core::Vec3 origin_ = core::Vec3::Zero();
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint8_t> occ_;
};

}  // namespace slider::testing
