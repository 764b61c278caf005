#include "slider/sim/voxel_world.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace slider::sim {

VoxelWorld::VoxelWorld(const Aabb& bounds, double resolution_m) : res_(resolution_m) {
  if (!(resolution_m > 0.0 && resolution_m <= 10.0)) {
    throw std::invalid_argument("VoxelWorld: resolution_m must be in (0, 10], got " + std::to_string(resolution_m));
  }
  if (!bounds.min.allFinite() || !bounds.max.allFinite() || (bounds.max.array() <= bounds.min.array()).any()) {
    throw std::invalid_argument("VoxelWorld: bounds must be finite and non-empty");
  }
  const Vec3 ext = bounds.max - bounds.min;
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / res_ - 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / res_ - 1e-9)));
  nz_ = std::max(1, static_cast<int>(std::ceil(ext.z() / res_ - 1e-9)));
  const double cells = static_cast<double>(nx_) * ny_ * nz_;
  if (cells > 8e9) throw std::invalid_argument("VoxelWorld: grid too large (" + std::to_string(cells) + " voxels)");
  bounds_.min = bounds.min;
  bounds_.max = bounds.min + Vec3(nx_, ny_, nz_) * res_;
  wpr_ = static_cast<std::size_t>((nx_ + 63) / 64);
  words_.assign(wpr_ * static_cast<std::size_t>(ny_) * static_cast<std::size_t>(nz_), 0u);
  bnx_ = (nx_ + kBlock - 1) / kBlock;
  bny_ = (ny_ + kBlock - 1) / kBlock;
  bnz_ = (nz_ + kBlock - 1) / kBlock;
  blocks_.assign(static_cast<std::size_t>(bnx_) * bny_ * bnz_, kMaxSkip);  // all empty
  skip_current_ = true;
}

Vec3i VoxelWorld::index(const Vec3& p_w) const {
  const Vec3 g = (p_w - bounds_.min) / res_;
  return {static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())), static_cast<int>(std::floor(g.z()))};
}

Vec3 VoxelWorld::center(const Vec3i& idx) const {
  return bounds_.min + (idx.cast<double>() + Vec3::Constant(0.5)) * res_;
}

bool VoxelWorld::isOccupied(const Vec3& p_w) const {
  if (!p_w.allFinite()) return false;
  const Vec3i i = index(p_w);
  return isOccupied(i.x(), i.y(), i.z());
}

void VoxelWorld::set(int ix, int iy, int iz, bool occupied) {
  if (!inGrid(ix, iy, iz)) return;
  const std::uint64_t m = 1ull << (ix & 63);
  std::uint64_t& w = words_[wordIndex(ix, iy, iz)];
  w = occupied ? (w | m) : (w & ~m);
  // Blocks stay marked once touched (conservative: a marked block is merely searched).
  if (!occupied) return;
  const std::size_t bi = (static_cast<std::size_t>(iz / kBlock) * bny_ + iy / kBlock) * bnx_ + ix / kBlock;
  if (blocks_[bi] != 0) {
    blocks_[bi] = 0;
    skip_current_ = false;
  }
}

void VoxelWorld::buildSkipDistances() {
  // Chebyshev distance to the nearest flagged block, capped at kMaxSkip: exact by separable
  // passes (along x the 1-D distance; along y, then z, d(i) = min_j max(|i - j|, d_prev(j))).
  // (Distances for rays going up / down apart, ignoring the half-space behind them, saved 3 %
  // of the forest's cast instructions for twice the memory: not kept.)
  if (blocks_.empty()) return;
  const std::size_t n = blocks_.size();
  std::vector<std::uint8_t> d(n), e(n);
  constexpr int K = kMaxSkip;
  auto at = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * bny_ + y) * bnx_ + x; };
  for (int z = 0; z < bnz_; ++z)
    for (int y = 0; y < bny_; ++y) {
      int run = K;
      for (int x = 0; x < bnx_; ++x) {
        run = blocks_[at(x, y, z)] == 0 ? 0 : std::min(K, run + 1);
        d[at(x, y, z)] = static_cast<std::uint8_t>(run);
      }
      run = K;
      for (int x = bnx_ - 1; x >= 0; --x) {
        run = d[at(x, y, z)] == 0 ? 0 : std::min(K, run + 1);
        d[at(x, y, z)] = static_cast<std::uint8_t>(std::min<int>(run, d[at(x, y, z)]));
      }
    }
  // One pass of dst(i) = min_j max(|i - j|, src(j)) along an axis with `count` blocks and index
  // stride `stride`.
  auto pass = [&](const std::vector<std::uint8_t>& src, std::vector<std::uint8_t>& dst, int count, std::size_t stride) {
    for (std::size_t base = 0; base < n; ++base) {
      const int i = static_cast<int>((base / stride) % static_cast<std::size_t>(count));
      int best = src[base];
      for (int s = 1; s < best; ++s) {
        if (i - s >= 0) best = std::min(best, std::max(s, static_cast<int>(src[base - s * stride])));
        if (i + s < count) best = std::min(best, std::max(s, static_cast<int>(src[base + s * stride])));
      }
      dst[base] = static_cast<std::uint8_t>(best);
    }
  };
  pass(d, e, bny_, static_cast<std::size_t>(bnx_));
  pass(e, blocks_, bnz_, static_cast<std::size_t>(bnx_) * bny_);
  skip_current_ = true;
}

template <class Inside>
void VoxelWorld::fillShape(const Vec3& lo_w, const Vec3& hi_w, bool occupied, Inside inside) {
  if (words_.empty()) return;
  // voxel centres inside [lo, hi]: i >= (lo-min)/res - 0.5
  const Vec3 glo = (lo_w - bounds_.min) / res_ - Vec3::Constant(0.5);
  const Vec3 ghi = (hi_w - bounds_.min) / res_ - Vec3::Constant(0.5);
  const int x0 = std::max(0, static_cast<int>(std::ceil(glo.x()))), x1 = std::min(nx_ - 1, static_cast<int>(std::floor(ghi.x())));
  const int y0 = std::max(0, static_cast<int>(std::ceil(glo.y()))), y1 = std::min(ny_ - 1, static_cast<int>(std::floor(ghi.y())));
  const int z0 = std::max(0, static_cast<int>(std::ceil(glo.z()))), z1 = std::min(nz_ - 1, static_cast<int>(std::floor(ghi.z())));
  for (int iz = z0; iz <= z1; ++iz)
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix)
        if (inside(center({ix, iy, iz}))) set(ix, iy, iz, occupied);
}

void VoxelWorld::fillBox(const Vec3& min_w, const Vec3& max_w, bool occupied) {
  fillShape(min_w, max_w, occupied, [](const Vec3&) { return true; });
}

void VoxelWorld::fillCylinderZ(double cx, double cy, double radius, double z0, double z1, bool occupied) {
  const double r2 = radius * radius;
  fillShape(Vec3(cx - radius, cy - radius, z0), Vec3(cx + radius, cy + radius, z1), occupied, [&](const Vec3& c) {
    const double dx = c.x() - cx, dy = c.y() - cy;
    return dx * dx + dy * dy <= r2;
  });
}

void VoxelWorld::fillEllipsoid(const Vec3& c_w, const Vec3& radii, bool occupied) {
  fillShape(c_w - radii, c_w + radii, occupied, [&](const Vec3& c) {
    return ((c - c_w).array() / radii.array()).square().sum() <= 1.0;
  });
}

void VoxelWorld::fillCapsule(const Vec3& a_w, const Vec3& b_w, double radius, bool occupied) {
  const Vec3 ab = b_w - a_w;
  const double len2 = std::max(ab.squaredNorm(), 1e-12);
  const double r2 = radius * radius;
  fillShape(a_w.cwiseMin(b_w) - Vec3::Constant(radius), a_w.cwiseMax(b_w) + Vec3::Constant(radius), occupied,
            [&](const Vec3& c) {
              const double t = std::clamp((c - a_w).dot(ab) / len2, 0.0, 1.0);
              return (a_w + t * ab - c).squaredNorm() <= r2;
            });
}

void VoxelWorld::fillRamp(double x_min, double x_max, double y_min, double y_max, double z_start, double slope_x,
                          double slope_y, double thickness) {
  const double zc[4] = {z_start, z_start + slope_x * (x_max - x_min), z_start + slope_y * (y_max - y_min),
                        z_start + slope_x * (x_max - x_min) + slope_y * (y_max - y_min)};
  const double ztop = *std::max_element(zc, zc + 4);
  const double zbot = *std::min_element(zc, zc + 4) - thickness;
  fillShape(Vec3(x_min, y_min, zbot), Vec3(x_max, y_max, ztop), true, [&](const Vec3& c) {
    const double z = z_start + slope_x * (c.x() - x_min) + slope_y * (c.y() - y_min);
    return c.z() <= z && c.z() >= z - thickness;
  });
}

bool VoxelWorld::anyOccupied(const Vec3i& lo, const Vec3i& hi) const {
  const int x0 = std::max(0, lo.x()), x1 = std::min(nx_ - 1, hi.x());
  const int y0 = std::max(0, lo.y()), y1 = std::min(ny_ - 1, hi.y());
  const int z0 = std::max(0, lo.z()), z1 = std::min(nz_ - 1, hi.z());
  if (x0 > x1 || y0 > y1 || z0 > z1) return false;
  const int w0 = x0 >> 6, w1 = x1 >> 6;
  const std::uint64_t m0 = ~0ull << (x0 & 63);
  const std::uint64_t m1 = ((x1 & 63) == 63) ? ~0ull : ((1ull << ((x1 & 63) + 1)) - 1);
  for (int iz = z0; iz <= z1; ++iz) {
    for (int iy = y0; iy <= y1; ++iy) {
      const std::uint64_t* row = words_.data() + wordIndex(0, iy, iz);
      if (w0 == w1) {
        if (row[w0] & m0 & m1) return true;
      } else {
        if (row[w0] & m0) return true;
        for (int w = w0 + 1; w < w1; ++w)
          if (row[w]) return true;
        if (row[w1] & m1) return true;
      }
    }
  }
  return false;
}

bool VoxelWorld::sphereCollides(const Vec3& c_w, double radius_m) const {
  if (!c_w.allFinite()) return true;
  bool hit = false;
  forEachOccupiedInSphere(c_w, radius_m, [&](const Vec3i&) { return !(hit = true); });
  return hit;
}

std::size_t VoxelWorld::occupiedCount() const {
  std::size_t n = 0;
  for (const std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

std::optional<RayHit> VoxelWorld::raycast(const Vec3& origin_w, const Vec3& dir_w, double max_range_m) const {
  const double n = dir_w.norm();
  if (!(n > 1e-12) || !origin_w.allFinite() || !dir_w.allFinite()) return std::nullopt;
  RayHit hit;
  if (dda(origin_w, dir_w / n, max_range_m, &hit) < 0.0) return std::nullopt;
  return hit;
}

double VoxelWorld::raycastDistance(const Vec3& origin_w, const Vec3& dir_unit_w, double max_range_m) const {
  return dda(origin_w, dir_unit_w, max_range_m, nullptr);
}

namespace {
struct Ray {
  Vec3 o, d, inv;
  int step[3];
};

// Calls f(std::integral_constant<int, a>) for the runtime axis a in {0, 1, 2}: with a constant
// axis the DDA's per-axis state stays in registers instead of being indexed in memory.
template <class F>
inline decltype(auto) onAxis(int a, F&& f) {
  if (a == 0) return f(std::integral_constant<int, 0>{});
  if (a == 1) return f(std::integral_constant<int, 1>{});
  return f(std::integral_constant<int, 2>{});
}

// The axis of the nearest face (ties: the higher axis, as the DDAs here always chose).
inline int nearestAxis(const double t[3]) { return (t[0] < t[1]) ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2); }
}  // namespace

// Fine DDA over voxels in the inclusive index box [lo, hi], for t in [ta, tb].
static inline double fineDda(const Ray& r, double ta, double tb, int axis, const int lo[3], const int hi[3],
                             const Vec3& gmin, double res, const std::uint64_t* words, std::int64_t row_bits,
                             std::int64_t layer_bits, RayHit* hit) {
  int idx[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    const double pa = r.o[a] + r.d[a] * ta;
    idx[a] = std::clamp(static_cast<int>(std::floor((pa - gmin[a]) / res)), lo[a], hi[a]);
    if (r.step[a] > 0) {
      t_delta[a] = res * r.inv[a];
      t_max[a] = (gmin[a] + (idx[a] + 1) * res - r.o[a]) * r.inv[a];
    } else if (r.step[a] < 0) {
      t_delta[a] = -res * r.inv[a];
      t_max[a] = (gmin[a] + idx[a] * res - r.o[a]) * r.inv[a];
    } else {
      t_delta[a] = t_max[a] = std::numeric_limits<double>::infinity();
    }
  }
  const std::int64_t stride[3] = {1, row_bits, layer_bits};
  std::int64_t bit = idx[0] + row_bits * idx[1] + layer_bits * idx[2];
  double t = ta;
  for (;;) {
    if ((words[bit >> 6] >> (bit & 63)) & 1u) {
      if (hit) {
        hit->distance_m = t;
        hit->point_w = r.o + r.d * t;
        hit->voxel = Vec3i(idx[0], idx[1], idx[2]);
        hit->normal_w.setZero();
        if (axis >= 0) hit->normal_w[axis] = r.d[axis] > 0 ? -1.0 : 1.0;
        else hit->normal_w = -r.d;
      }
      return t;
    }
    axis = nearestAxis(t_max);
    const bool inside = onAxis(axis, [&](auto ax) {
      constexpr int a = decltype(ax)::value;
      t = t_max[a];
      if (t > tb) return false;
      idx[a] += r.step[a];
      if (idx[a] < lo[a] || idx[a] > hi[a]) return false;
      t_max[a] += t_delta[a];
      bit += r.step[a] * stride[a];
      return true;
    });
    if (!inside) return -1.0;
  }
}

double VoxelWorld::dda(const Vec3& o, const Vec3& d, double max_range, RayHit* hit) const {
  return ddaImpl(o, d, max_range, hit, true);
}

double VoxelWorld::raycastReference(const Vec3& o, const Vec3& d, double max_range) const {
  return ddaImpl(o, d.normalized(), max_range, nullptr, false);
}

double VoxelWorld::ddaImpl(const Vec3& o, const Vec3& d, double max_range, RayHit* hit, bool use_blocks) const {
  if (words_.empty() || !(max_range > 0.0)) return -1.0;
  // Clip [0, max_range] against the grid box (slab method).
  double t0 = 0.0, t1 = max_range;
  int entry_axis = -1;
  Ray r;
  r.o = o;
  r.d = d;
  for (int a = 0; a < 3; ++a) {
    r.step[a] = d[a] > 0.0 ? 1 : (d[a] < 0.0 ? -1 : 0);
    r.inv[a] = d[a] != 0.0 ? 1.0 / d[a] : std::numeric_limits<double>::infinity();
    if (d[a] == 0.0) {
      if (o[a] < bounds_.min[a] || o[a] >= bounds_.max[a]) return -1.0;
      continue;
    }
    double ta = (bounds_.min[a] - o[a]) * r.inv[a], tb = (bounds_.max[a] - o[a]) * r.inv[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) { t0 = ta; entry_axis = a; }
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1.0;
  }
  const std::int64_t row_bits = static_cast<std::int64_t>(wpr_) * 64;
  const std::int64_t layer_bits = row_bits * ny_;
  const int glo[3] = {0, 0, 0}, ghi[3] = {nx_ - 1, ny_ - 1, nz_ - 1};
  if (!use_blocks || blocks_.empty())
    return fineDda(r, t0, t1, entry_axis, glo, ghi, bounds_.min, res_, words_.data(), row_bits, layer_bits, hit);
  // Coarse DDA over kBlock^3 blocks; fine DDA only inside blocks holding occupied voxels.
  const double bres = res_ * kBlock;
  const int bn[3] = {bnx_, bny_, bnz_};
  int bidx[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    const double pa = o[a] + d[a] * t0;
    bidx[a] = std::clamp(static_cast<int>(std::floor((pa - bounds_.min[a]) / bres)), 0, bn[a] - 1);
    if (r.step[a] > 0) {
      t_delta[a] = bres * r.inv[a];
      t_max[a] = (bounds_.min[a] + (bidx[a] + 1) * bres - o[a]) * r.inv[a];
    } else if (r.step[a] < 0) {
      t_delta[a] = -bres * r.inv[a];
      t_max[a] = (bounds_.min[a] + bidx[a] * bres - o[a]) * r.inv[a];
    } else {
      t_delta[a] = t_max[a] = std::numeric_limits<double>::infinity();
    }
  }
  double inv_delta[3];
  for (int a = 0; a < 3; ++a) inv_delta[a] = r.step[a] != 0 ? 1.0 / t_delta[a] : 0.0;
  const bool skip = skip_current_;

  double t_enter = t0;
  int axis = entry_axis;
  for (;;) {
    const int k = blocks_[(static_cast<std::size_t>(bidx[2]) * bny_ + bidx[1]) * bnx_ + bidx[0]];
    if (k >= kMinJump && skip) {
      // Every block within Chebyshev distance k-1 is empty: go to the face of that cube.
      const int span = k - 1;
      double tc[3];
      for (int a = 0; a < 3; ++a) tc[a] = t_max[a] + span * t_delta[a];
      axis = nearestAxis(tc);
      const bool inside = onAxis(axis, [&](auto ax) {
        constexpr int e = decltype(ax)::value;
        const double t_cube = tc[e];
        if (t_cube >= t1) return false;
        for (int a = 0; a < 3; ++a) {
          if (a == e || !(t_max[a] < t_cube)) continue;
          // Block faces crossed on axis a before t_cube (at most span: the cube's extent).
          const int m = std::min(span, static_cast<int>((t_cube - t_max[a]) * inv_delta[a]) + 1);
          bidx[a] += m * r.step[a];
          t_max[a] += m * t_delta[a];
        }
        bidx[e] += k * r.step[e];
        if (bidx[e] < 0 || bidx[e] >= bn[e]) return false;
        t_max[e] += k * t_delta[e];
        t_enter = t_cube;
        return true;
      });
      if (!inside) return -1.0;
      continue;
    }
    const double t_exit = std::min({t_max[0], t_max[1], t_max[2], t1});
    if (k == 0) {
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = bidx[a] * kBlock;
        hi[a] = std::min(lo[a] + kBlock, ghi[a] + 1) - 1;
      }
      const double tr = fineDda(r, t_enter, t_exit, axis, lo, hi, bounds_.min, res_, words_.data(), row_bits, layer_bits, hit);
      if (tr >= 0.0) return tr;
    }
    if (t_exit >= t1) return -1.0;
    axis = nearestAxis(t_max);
    const bool inside = onAxis(axis, [&](auto ax) {
      constexpr int a = decltype(ax)::value;
      t_enter = t_max[a];
      bidx[a] += r.step[a];
      if (bidx[a] < 0 || bidx[a] >= bn[a]) return false;
      t_max[a] += t_delta[a];
      return true;
    });
    if (!inside) return -1.0;
  }
}

}  // namespace slider::sim
