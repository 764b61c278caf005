#pragma once
// VoxelWorld: the simulator's ground-truth geometry, a dense 1-bit-per-voxel occupancy grid.
//
//   bounds.min ──► voxel (0,0,0); voxel (ix,iy,iz) covers
//   [min + i*res, min + (i+1)*res) on each axis; its centre is min + (i+0.5)*res.
//   Storage: x rows padded to whole 64-bit words, rows ordered y then z
//   (word = (iz*ny + iy)*words_per_row + ix/64, bit = ix%64).
//
// Everything outside the bounds is FREE (rays leave the grid and return nothing); worlds add
// their own ground / ceiling / walls as occupied voxels.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "slider/core/geometry.h"

namespace slider::sim {

using core::Aabb;
using core::Vec3;
using core::Vec3i;

struct RayHit {
  double distance_m = 0.0;       // along the (unit) ray from the origin to the entry face
  Vec3 point_w = Vec3::Zero();   // origin + distance * dir (on the face of the hit voxel)
  Vec3 normal_w = Vec3::Zero();  // axis-aligned normal of the entered face (points back to the ray)
  Vec3i voxel = Vec3i::Zero();   // index of the hit voxel
};

class VoxelWorld {
 public:
  VoxelWorld() = default;
  // Grid covering `bounds` (rounded up to whole voxels). Throws std::invalid_argument on an
  // empty/non-finite box or a resolution outside (0, 10] m.
  VoxelWorld(const Aabb& bounds, double resolution_m);

  [[nodiscard]] double resolution() const { return res_; }
  [[nodiscard]] const Aabb& bounds() const { return bounds_; }
  [[nodiscard]] Vec3i dims() const { return {nx_, ny_, nz_}; }
  [[nodiscard]] bool empty() const { return words_.empty(); }

  [[nodiscard]] bool inBounds(const Vec3& p_w) const { return bounds_.contains(p_w); }
  [[nodiscard]] bool inGrid(int ix, int iy, int iz) const {
    return ix >= 0 && iy >= 0 && iz >= 0 && ix < nx_ && iy < ny_ && iz < nz_;
  }
  // Voxel index of a point (floor); may be outside the grid.
  [[nodiscard]] Vec3i index(const Vec3& p_w) const;
  [[nodiscard]] Vec3 center(const Vec3i& idx) const;

  [[nodiscard]] bool isOccupied(const Vec3& p_w) const;
  [[nodiscard]] bool isOccupied(int ix, int iy, int iz) const {
    if (!inGrid(ix, iy, iz)) return false;
    const std::size_t w = wordIndex(ix, iy, iz);
    return (words_[w] >> (ix & 63)) & 1u;
  }
  void set(int ix, int iy, int iz, bool occupied);

  // Rasterisers: every voxel whose CENTRE lies inside the shape is set (or cleared when
  // occupied == false). Shapes are clipped to the grid.
  void fillBox(const Vec3& min_w, const Vec3& max_w, bool occupied = true);
  void fillCylinderZ(double cx, double cy, double radius, double z0, double z1, bool occupied = true);
  void fillEllipsoid(const Vec3& c_w, const Vec3& radii, bool occupied = true);
  // Capsule (segment a-b, radius r): branches, poles.
  void fillCapsule(const Vec3& a_w, const Vec3& b_w, double radius, bool occupied = true);
  // A slab of `thickness` below the plane z = z0 + slope_x*(x-x0) + slope_y*(y-y0), within
  // the xy rectangle [min, max] (ramps).
  void fillRamp(double x_min, double x_max, double y_min, double y_max, double z_start,
                double slope_x, double slope_y, double thickness);

  // True when any voxel with index in the inclusive box [lo, hi] is occupied (clipped to
  // the grid). Word-parallel along x.
  [[nodiscard]] bool anyOccupied(const Vec3i& lo, const Vec3i& hi) const;
  // True when a sphere (centre, radius) overlaps an occupied voxel.
  [[nodiscard]] bool sphereCollides(const Vec3& c_w, double radius_m) const;
  // Calls f(voxel index) for every occupied voxel a sphere (finite centre, radius) overlaps
  // (its box strictly nearer than the radius); stops when f returns false.
  template <class F>
  void forEachOccupiedInSphere(const Vec3& c_w, double radius_m, F&& f) const {
    const Vec3i lo = index(c_w - Vec3::Constant(radius_m));
    const Vec3i hi = index(c_w + Vec3::Constant(radius_m));
    if (!anyOccupied(lo, hi)) return;
    const double r2 = radius_m * radius_m;
    for (int iz = lo.z(); iz <= hi.z(); ++iz)
      for (int iy = lo.y(); iy <= hi.y(); ++iy)
        for (int ix = lo.x(); ix <= hi.x(); ++ix) {
          if (!isOccupied(ix, iy, iz)) continue;
          const Vec3 vmin = bounds_.min + Vec3(ix, iy, iz) * res_;
          const Vec3 q = c_w.cwiseMax(vmin).cwiseMin(vmin + Vec3::Constant(res_));
          if ((q - c_w).squaredNorm() < r2 && !f(Vec3i(ix, iy, iz))) return;
        }
  }

  // First occupied voxel along the ray within max_range (3D DDA, Amanatides & Woo). dir need
  // not be unit (it is normalised). An origin inside an occupied voxel hits at distance 0.
  // Non-finite input or max_range <= 0 returns nullopt.
  [[nodiscard]] std::optional<RayHit> raycast(const Vec3& origin_w, const Vec3& dir_w, double max_range_m) const;
  // Distance only (the hot path of the LiDAR); < 0 when nothing was hit.
  [[nodiscard]] double raycastDistance(const Vec3& origin_w, const Vec3& dir_unit_w, double max_range_m) const;
  // The same cast without the block acceleration (plain voxel DDA): a reference for tests.
  [[nodiscard]] double raycastReference(const Vec3& origin_w, const Vec3& dir_w, double max_range_m) const;
  // Empty-space skipping: blocks of kBlock^3 voxels flagged when they hold an occupied voxel;
  // the DDA steps block by block and descends to voxels only in flagged blocks. Each empty
  // block also holds its Chebyshev distance k (in blocks, up to kMaxSkip) to the nearest
  // flagged one: the cube of (2k-1)^3 blocks around it is empty, so a ray inside it jumps to
  // the cube's face in one step.
  static constexpr int kBlock = 4;
  static constexpr int kMaxSkip = 16;
  // Recomputes the skip distances; until it is called after a change (set / fill*), casts
  // stay exact but step block by block. The world builders call it when they are done.
  void buildSkipDistances();
  [[nodiscard]] bool skipDistancesCurrent() const { return skip_current_; }
  [[nodiscard]] Vec3i blockDims() const { return {bnx_, bny_, bnz_}; }
  // 0 for a flagged block, else its skip distance (while not current, > 0 means merely empty).
  [[nodiscard]] int blockSkip(int bx, int by, int bz) const {
    return blocks_[(static_cast<std::size_t>(bz) * bny_ + by) * bnx_ + bx];
  }

  [[nodiscard]] std::size_t memoryBytes() const { return words_.capacity() * sizeof(std::uint64_t) + blocks_.capacity(); }
  [[nodiscard]] std::size_t occupiedCount() const;
  [[nodiscard]] std::size_t wordsPerRow() const { return wpr_; }
  [[nodiscard]] const std::vector<std::uint64_t>& words() const { return words_; }
  [[nodiscard]] std::size_t wordIndex(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(iy)) * wpr_ +
           static_cast<std::size_t>(ix >> 6);
  }

  bool operator==(const VoxelWorld& o) const {
    return res_ == o.res_ && bounds_ == o.bounds_ && nx_ == o.nx_ && ny_ == o.ny_ && nz_ == o.nz_ && words_ == o.words_;
  }

 private:
  template <class Inside>
  void fillShape(const Vec3& lo_w, const Vec3& hi_w, bool occupied, Inside inside);
  // Shared DDA; returns distance or -1, fills hit details when `hit` is non-null.
  double dda(const Vec3& o, const Vec3& d, double max_range, RayHit* hit) const;
  double ddaImpl(const Vec3& o, const Vec3& d, double max_range, RayHit* hit, bool use_blocks) const;

  // Smallest skip distance that jumps (jumping only from k >= 3 cost more instructions in the
  // forest, session 22).
  static constexpr int kMinJump = 2;

  double res_ = 0.1;
  Aabb bounds_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::size_t wpr_ = 0;  // 64-bit words per x row
  std::vector<std::uint64_t> words_;
  int bnx_ = 0, bny_ = 0, bnz_ = 0;
  // 0 = block holds (or held) an occupied voxel; k >= 1 = empty, and so is every block within
  // Chebyshev distance k-1 when skip_current_; otherwise only "empty" is known.
  std::vector<std::uint8_t> blocks_;
  bool skip_current_ = false;
};

}  // namespace slider::sim
