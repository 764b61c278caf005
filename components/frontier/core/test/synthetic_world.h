#pragma once
// Test/benchmark support: a dense synthetic occupancy world that implements
// core::OccupancyQuery (with a movable window standing in for the sliding map), and a
// LiDAR scan generator that raycasts it from a sensor pose.
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "slider/core/occupancy_query.h"
#include "slider/core/sensor.h"

namespace slider::frontier::testing {

class SyntheticWorld : public core::OccupancyQuery {
 public:
  SyntheticWorld(const core::Aabb& bounds, double res = 0.1) : bounds_(bounds), res_(res), window_(bounds) {
    dims_ = ((bounds.max - bounds.min) / res).array().ceil().cast<int>();
    if ((dims_.array() <= 0).any()) throw std::invalid_argument("SyntheticWorld: empty bounds");
    cells_.assign(static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z(), 0);
  }

  // Fills the cells whose centres lie inside the box.
  void addBox(const core::Vec3& lo, const core::Vec3& hi) {
    forCells(lo, hi, [&](const core::Vec3&) { return true; });
  }
  // Vertical cylinder (tree trunk).
  void addCylinder(double cx, double cy, double radius, double z0, double z1) {
    forCells(core::Vec3(cx - radius, cy - radius, z0), core::Vec3(cx + radius, cy + radius, z1),
             [&](const core::Vec3& c) { return std::hypot(c.x() - cx, c.y() - cy) <= radius; });
  }
  // Marks the cell containing p occupied (building a map from scan points). False if outside.
  bool markOccupied(const core::Vec3& p) {
    const core::Vec3i i = index(p);
    if ((i.array() < 0).any() || (i.array() >= dims_.array()).any()) return false;
    cells_[flat(i)] = 1;
    return true;
  }
  void setWindow(const core::Aabb& w) { window_ = w; }
  // Window of the given size centred on p (clipped to nothing; outside the world is empty).
  void centerWindow(const core::Vec3& p, const core::Vec3& size) {
    window_.min = p - 0.5 * size;
    window_.max = p + 0.5 * size;
  }

  // --- OccupancyQuery ---
  [[nodiscard]] double resolution() const override { return res_; }
  [[nodiscard]] bool inWindow(const core::Vec3& p) const override { return window_.contains(p); }
  [[nodiscard]] bool isOccupied(const core::Vec3& p) const override {
    return inWindow(p) && occupiedRaw(index(p));
  }
  [[nodiscard]] bool isInflated(const core::Vec3& p) const override { return isOccupied(p); }
  [[nodiscard]] bool lineFree(const core::Vec3& a, const core::Vec3& b, bool /*inflated*/) const override {
    const core::Vec3i end = index(b);
    bool free = true;
    traverse(a, b, [&](const core::Vec3i& idx, double) {
      if (idx == end) return false;
      if (occupiedRaw(idx) && inWindow(center(idx))) {
        free = false;
        return false;
      }
      return true;
    });
    return free;
  }
  [[nodiscard]] core::Aabb windowBounds() const override { return window_; }

  // --- raw access (ignores the window: the sensor sees the real world) ---
  [[nodiscard]] core::Vec3i index(const core::Vec3& p) const {
    return ((p - bounds_.min) / res_).array().floor().cast<int>();
  }
  [[nodiscard]] core::Vec3 center(const core::Vec3i& i) const {
    return bounds_.min + (i.cast<double>() + core::Vec3::Constant(0.5)) * res_;
  }
  [[nodiscard]] bool occupiedRaw(const core::Vec3i& i) const {
    if ((i.array() < 0).any() || (i.array() >= dims_.array()).any()) return false;
    return cells_[flat(i)] != 0;
  }
  // Distance along the unit direction to the first occupied cell, or -1 if none within max_t.
  [[nodiscard]] double castRay(const core::Vec3& o, const core::Vec3& dir, double max_t) const {
    double hit = -1.0;
    traverse(o, o + dir * max_t, [&](const core::Vec3i& idx, double t) {
      if (occupiedRaw(idx)) {
        hit = t;
        return false;
      }
      return true;
    });
    return hit;
  }

  // Amanatides-Woo voxel traversal from a to b; fn(index, t_entry_m) returns false to stop.
  template <class Fn>
  void traverse(const core::Vec3& a, const core::Vec3& b, Fn&& fn) const {
    const core::Vec3 d = b - a;
    const double len = d.norm();
    core::Vec3i idx = index(a);
    const core::Vec3i end = index(b);
    if (len < 1e-12) {
      fn(idx, 0.0);
      return;
    }
    const core::Vec3 dir = d / len;
    core::Vec3i step;
    core::Vec3 t_max, t_delta;
    for (int k = 0; k < 3; ++k) {
      if (dir[k] > 0) {
        step[k] = 1;
        t_max[k] = ((bounds_.min[k] + (idx[k] + 1) * res_) - a[k]) / dir[k];
        t_delta[k] = res_ / dir[k];
      } else if (dir[k] < 0) {
        step[k] = -1;
        t_max[k] = ((bounds_.min[k] + idx[k] * res_) - a[k]) / dir[k];
        t_delta[k] = -res_ / dir[k];
      } else {
        step[k] = 0;
        t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
      }
    }
    double t = 0.0;
    const int max_steps = 3 * static_cast<int>(len / res_) + 6;
    for (int s = 0; s < max_steps; ++s) {
      if (!fn(idx, t)) return;
      if (idx == end) return;
      int k = 0;
      if (t_max[1] < t_max[k]) k = 1;
      if (t_max[2] < t_max[k]) k = 2;
      t = t_max[k];
      if (t > len) return;
      idx[k] += step[k];
      t_max[k] += t_delta[k];
    }
  }

  [[nodiscard]] std::size_t occupiedCount() const {
    std::size_t n = 0;
    for (auto c : cells_) n += c;
    return n;
  }

 private:
  [[nodiscard]] std::size_t flat(const core::Vec3i& i) const {
    return (static_cast<std::size_t>(i.z()) * dims_.y() + i.y()) * dims_.x() + i.x();
  }
  template <class Pred>
  void forCells(const core::Vec3& lo, const core::Vec3& hi, Pred&& pred) {
    const core::Vec3i a = index(lo).cwiseMax(core::Vec3i::Zero());
    const core::Vec3i b = index(hi).cwiseMin(dims_ - core::Vec3i::Ones());
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) {
          const core::Vec3 c = center({x, y, z});
          if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all() && pred(c)) cells_[flat({x, y, z})] = 1;
        }
  }

  core::Aabb bounds_;
  double res_;
  core::Aabb window_;
  core::Vec3i dims_;
  std::vector<std::uint8_t> cells_;
};

// A MID360-like scan: rows over the elevation band, columns over 360 deg; with a seed,
// every ray gets a small random offset (non-repetitive pattern).
struct ScanPattern {
  int columns = 720;            // azimuth samples over 360 deg
  int rows = 118;               // elevation samples over [min_el, max_el]
  double min_elevation_deg = -7.0;
  double max_elevation_deg = 52.0;
  double max_range_m = 13.0;
  std::uint32_t seed = 0;       // 0: regular grid
};

inline core::LidarScan generateScan(const SyntheticWorld& world, const core::Pose& sensor_w,
                                    const ScanPattern& pat, core::TimeNs stamp = 0, std::uint32_t seq = 0) {
  core::LidarScan scan;
  scan.stamp_ns = stamp;
  scan.seq = seq;
  scan.sensor_pose_w = sensor_w;
  scan.max_range_m = static_cast<float>(pat.max_range_m);
  std::mt19937 rng(pat.seed);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  const double el0 = pat.min_elevation_deg * M_PI / 180.0, el1 = pat.max_elevation_deg * M_PI / 180.0;
  scan.xyz_w.reserve(static_cast<std::size_t>(pat.rows) * pat.columns);
  for (int r = 0; r < pat.rows; ++r) {
    for (int c = 0; c < pat.columns; ++c) {
      const double jr = pat.seed ? jitter(rng) : 0.0, jc = pat.seed ? jitter(rng) : 0.0;
      const double el = el0 + (el1 - el0) * (r + 0.5 + jr) / pat.rows;
      const double az = 2.0 * M_PI * (c + 0.5 + jc) / pat.columns;
      const core::Vec3 d_s(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const core::Vec3 d_w = sensor_w.orientation * d_s;
      const double t = world.castRay(sensor_w.position, d_w, pat.max_range_m);
      if (t < 0) continue;
      const core::Vec3 p = sensor_w.position + d_w * (t + 1e-4);
      scan.xyz_w.push_back(static_cast<float>(p.x()));
      scan.xyz_w.push_back(static_cast<float>(p.y()));
      scan.xyz_w.push_back(static_cast<float>(p.z()));
    }
  }
  return scan;
}

}  // namespace slider::frontier::testing
