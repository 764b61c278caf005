#pragma once
// A synthetic cluttered scene for tests and benchmarks: ground plane z = 0, vertical pillars
// (cylinders) and a ceiling-less set of axis-aligned boxes, and a MID360-like ray pattern
// (360° azimuth, [-7°, 52°] elevation) intersected with it analytically.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "slider/core/sensor.h"

namespace slider::sliding_map::testing {

struct Pillar { double x, y, r, h; };
struct Box { core::Vec3 lo, hi; };

class SyntheticScene {
 public:
  SyntheticScene(double extent_m, int pillars, int boxes, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-extent_m, extent_m), ur(0.15, 0.6), uh(2.0, 5.0), us(0.5, 3.0);
    for (int i = 0; i < pillars; ++i) pillars_.push_back({u(rng), u(rng), ur(rng), uh(rng)});
    for (int i = 0; i < boxes; ++i) {
      const core::Vec3 c(u(rng), u(rng), 0.0);
      const core::Vec3 s(us(rng), us(rng), us(rng));
      boxes_.push_back({core::Vec3(c.x() - s.x() / 2, c.y() - s.y() / 2, 0.0), core::Vec3(c.x() + s.x() / 2, c.y() + s.y() / 2, s.z())});
    }
  }

  // Distance to the first surface along unit ray d from o (inf when none within max_t).
  [[nodiscard]] double intersect(const core::Vec3& o, const core::Vec3& d, double max_t,
                                 const std::vector<const Pillar*>& near_pillars,
                                 const std::vector<const Box*>& near_boxes) const {
    double best = std::numeric_limits<double>::infinity();
    if (d.z() < -1e-9) {
      const double t = -o.z() / d.z();
      if (t > 0 && t < best) best = t;
    }
    for (const Pillar* p : near_pillars) {
      const double ox = o.x() - p->x, oy = o.y() - p->y;
      const double a = d.x() * d.x() + d.y() * d.y();
      if (a < 1e-12) continue;
      const double b = 2 * (ox * d.x() + oy * d.y()), c = ox * ox + oy * oy - p->r * p->r;
      const double disc = b * b - 4 * a * c;
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      if (t > 0 && t < best && o.z() + t * d.z() <= p->h && o.z() + t * d.z() >= 0) best = t;
    }
    for (const Box* bx : near_boxes) {
      double t0 = 0, t1 = best;
      bool hit = true;
      for (int ax = 0; ax < 3 && hit; ++ax) {
        if (std::abs(d[ax]) < 1e-12) {
          if (o[ax] < bx->lo[ax] || o[ax] > bx->hi[ax]) hit = false;
          continue;
        }
        double ta = (bx->lo[ax] - o[ax]) / d[ax], tb = (bx->hi[ax] - o[ax]) / d[ax];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) hit = false;
      }
      if (hit && t0 > 0 && t0 < best) best = t0;
    }
    return best <= max_t ? best : std::numeric_limits<double>::infinity();
  }

  // A scan of n rays from sensor position o; misses are not reported. returns_target: cast
  // rays until n returns were collected (at most 50 n rays).
  [[nodiscard]] core::LidarScan scan(const core::Vec3& o, std::size_t n, double max_range, std::mt19937& rng,
                                     core::TimeNs stamp = 0, bool returns_target = false) const {
    std::vector<const Pillar*> np;
    std::vector<const Box*> nb;
    for (const auto& p : pillars_)
      if (std::hypot(p.x - o.x(), p.y - o.y()) < max_range + p.r) np.push_back(&p);
    for (const auto& b : boxes_)
      if ((o.cwiseMax(b.lo).cwiseMin(b.hi) - o).norm() < max_range) nb.push_back(&b);
    core::LidarScan s;
    s.stamp_ns = stamp;
    s.sensor_pose_w.position = o;
    s.max_range_m = static_cast<float>(max_range);
    s.xyz_w.reserve(3 * n);
    std::uniform_real_distribution<double> az(-M_PI, M_PI), el(std::sin(-7.0 * M_PI / 180), std::sin(52.0 * M_PI / 180));
    const std::size_t max_rays = returns_target ? 50 * n : n;
    for (std::size_t i = 0; i < max_rays && s.size() < n; ++i) {
      const double a = az(rng), sz = el(rng), cz = std::sqrt(1 - sz * sz);
      const core::Vec3 d(cz * std::cos(a), cz * std::sin(a), sz);
      const double t = intersect(o, d, max_range, np, nb);
      if (!std::isfinite(t)) continue;
      const core::Vec3 p = o + t * d;
      s.xyz_w.insert(s.xyz_w.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
    }
    return s;
  }

 private:
  std::vector<Pillar> pillars_;
  std::vector<Box> boxes_;
};

}  // namespace slider::sliding_map::testing
