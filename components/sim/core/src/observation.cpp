#include "slider/sim/observation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slider::sim {

void ObservationConfig::validate() const {
  if (!(r_good_m > 0.0 && r_good_m <= 50.0)) throw std::invalid_argument("ObservationConfig.r_good_m must be in (0, 50]");
  if (!(r_camera_m > 0.0 && r_camera_m <= 50.0)) throw std::invalid_argument("ObservationConfig.r_camera_m must be in (0, 50]");
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg <= 90.0))
    throw std::invalid_argument("ObservationConfig.max_view_angle_deg must be in (0, 90]");
  if (!(vfov_min_deg >= -90.0 && vfov_min_deg < vfov_max_deg && vfov_max_deg <= 90.0))
    throw std::invalid_argument("ObservationConfig.vfov_min_deg/vfov_max_deg must satisfy -90 <= min < max <= 90");
  if (!(bucket_m >= 0.5 && bucket_m <= 20.0)) throw std::invalid_argument("ObservationConfig.bucket_m must be in [0.5, 20]");
}

namespace {
bool inFov(const ObservationConfig& cfg, const core::Pose& camera_w, const Vec3& d_w, double dist) {
  const Vec3 d_b = camera_w.orientation.conjugate() * d_w;
  const double el = std::asin(std::clamp(d_b.z() / dist, -1.0, 1.0)) * 180.0 / M_PI;
  return el >= cfg.vfov_min_deg && el <= cfg.vfov_max_deg;
}
}  // namespace

TargetView viewTarget(const VoxelWorld& world, const ObservationConfig& cfg, const core::Pose& camera_w, const Vec3& p_w,
                      const Vec3& n_w, bool check_range) {
  TargetView v;
  const Vec3 d = p_w - camera_w.position;
  const double dist = d.norm();
  v.distance_m = dist;
  if (!(dist > 1e-6) || (check_range && dist > cfg.r_good_m)) return v;
  v.result = ViewTest::kFov;
  if (!inFov(cfg, camera_w, d, dist)) return v;
  v.result = ViewTest::kFacing;
  const double cos_limit = std::cos(cfg.max_view_angle_deg * M_PI / 180.0);
  if (n_w.normalized().dot(-d / dist) < cos_limit) return v;
  const double r = world.raycastDistance(camera_w.position, d / dist, dist);
  if (r < 0.0 || r >= dist - 2.0 * world.resolution()) {
    v.result = ViewTest::kVisible;
  } else {
    v.result = ViewTest::kBlocked;
    v.blocked_in_front_m = dist - r;
  }
  return v;
}

bool targetVisible(const VoxelWorld& world, const ObservationConfig& cfg, const core::Pose& camera_w, const Vec3& p_w,
                   const Vec3& n_w) {
  return viewTarget(world, cfg, camera_w, p_w, n_w).result == ViewTest::kVisible;
}

CoverageTracker::CoverageTracker(const World& world, const ObservationConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  const VoxelWorld& g = world.grid;
  const Vec3i dims = g.dims();
  if (dims.maxCoeff() > 65535) throw std::invalid_argument("CoverageTracker: grid larger than 65535 voxels per axis");
  res_ = g.resolution();
  grid_bounds_ = g.bounds();
  origin_ = grid_bounds_.min;
  bucket_vox_ = std::max(1, static_cast<int>(std::lround(cfg_.bucket_m / res_)));
  bucket_dims_ = (dims.array() + bucket_vox_ - 1) / bucket_vox_;
  const std::size_t nb = static_cast<std::size_t>(bucket_dims_.x()) * bucket_dims_.y() * bucket_dims_.z();
  const int z_lo = std::max(1, static_cast<int>(std::ceil((world.flight_z_min_m - origin_.z()) / res_ - 0.5)));
  const int z_hi = std::min(dims.z() - 1, static_cast<int>(std::floor((world.flight_z_max_m - origin_.z()) / res_ - 0.5)));
  const std::size_t wpr = g.wordsPerRow();
  const auto& words = g.words();
  const int ny = dims.y(), nz = dims.z();
  // Pass 1 counts per bucket, pass 2 fills.
  std::vector<std::uint32_t> count(nb + 1, 0);
  auto forEachSurface = [&](auto&& fn) {
    for (int iz = z_lo; iz <= z_hi; ++iz)
      for (int iy = 0; iy < ny; ++iy) {
        const std::uint64_t* row = words.data() + g.wordIndex(0, iy, iz);
        const std::uint64_t* ym = iy > 0 ? words.data() + g.wordIndex(0, iy - 1, iz) : nullptr;
        const std::uint64_t* yp = iy + 1 < ny ? words.data() + g.wordIndex(0, iy + 1, iz) : nullptr;
        const std::uint64_t* zm = iz > 0 ? words.data() + g.wordIndex(0, iy, iz - 1) : nullptr;
        const std::uint64_t* zp = iz + 1 < nz ? words.data() + g.wordIndex(0, iy, iz + 1) : nullptr;
        for (std::size_t w = 0; w < wpr; ++w) {
          const std::uint64_t occ = row[w];
          if (!occ) continue;
          const std::uint64_t prev = w > 0 ? row[w - 1] : 0, next = w + 1 < wpr ? row[w + 1] : 0;
          const std::uint64_t left = (occ << 1) | (prev >> 63);   // bit i: voxel i-1 occupied
          std::uint64_t right = (occ >> 1) | (next << 63);        // bit i: voxel i+1 occupied
          std::uint64_t inner = occ & left & right;
          inner &= ym ? ym[w] : 0;
          inner &= yp ? yp[w] : 0;
          inner &= zm ? zm[w] : 0;
          inner &= zp ? zp[w] : 0;
          std::uint64_t surf = occ & ~inner;
          while (surf) {
            const int b = __builtin_ctzll(surf);
            surf &= surf - 1;
            fn(static_cast<int>(w * 64) + b, iy, iz);
          }
        }
      }
  };
  auto bucketOf = [&](int ix, int iy, int iz) {
    return (static_cast<std::size_t>(iz / bucket_vox_) * bucket_dims_.y() + iy / bucket_vox_) * bucket_dims_.x() +
           ix / bucket_vox_;
  };
  forEachSurface([&](int ix, int iy, int iz) { ++count[bucketOf(ix, iy, iz) + 1]; });
  for (std::size_t b = 0; b < nb; ++b) count[b + 1] += count[b];
  bucket_begin_ = count;
  const std::size_t total = count[nb];
  voxel_idx_.resize(3 * total);
  std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
  forEachSurface([&](int ix, int iy, int iz) {
    const std::size_t i = fill[bucketOf(ix, iy, iz)]++;
    voxel_idx_[3 * i] = static_cast<std::uint16_t>(ix);
    voxel_idx_[3 * i + 1] = static_cast<std::uint16_t>(iy);
    voxel_idx_[3 * i + 2] = static_cast<std::uint16_t>(iz);
  });
  seen_.assign(total, 0);
}

Vec3 CoverageTracker::voxelCenter(std::size_t i) const {
  return origin_ + (voxelIndex(i).cast<double>() + Vec3::Constant(0.5)) * res_;
}

std::size_t CoverageTracker::memoryBytes() const {
  return bucket_begin_.capacity() * sizeof(std::uint32_t) + voxel_idx_.capacity() * sizeof(std::uint16_t) +
         seen_.capacity();
}

std::size_t CoverageTracker::observe(const VoxelWorld& grid, const core::Pose& camera_w) {
  rays_last_ = 0;
  const Vec3 c = camera_w.position;
  if (!c.allFinite() || voxel_idx_.empty()) return 0;
  const double r = cfg_.r_camera_m;
  const double bucket_m = bucket_vox_ * res_;
  Vec3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, static_cast<int>(std::floor((c[a] - r - origin_[a]) / bucket_m)));
    hi[a] = std::min(bucket_dims_[a] - 1, static_cast<int>(std::floor((c[a] + r - origin_[a]) / bucket_m)));
  }
  std::size_t added = 0;
  const double r2 = r * r;
  for (int bz = lo.z(); bz <= hi.z(); ++bz)
    for (int by = lo.y(); by <= hi.y(); ++by)
      for (int bx = lo.x(); bx <= hi.x(); ++bx) {
        const std::size_t b = (static_cast<std::size_t>(bz) * bucket_dims_.y() + by) * bucket_dims_.x() + bx;
        for (std::uint32_t i = bucket_begin_[b]; i < bucket_begin_[b + 1]; ++i) {
          if (seen_[i]) continue;
          const Vec3 p = voxelCenter(i);
          const Vec3 d = p - c;
          const double d2 = d.squaredNorm();
          if (d2 > r2 || d2 < 1e-12) continue;
          const double dist = std::sqrt(d2);
          if (!inFov(cfg_, camera_w, d, dist)) continue;
          ++rays_last_;
          const double hit = grid.raycastDistance(c, d / dist, dist + res_);
          // Seen when the first occupied voxel on the ray is the voxel itself (its entry face
          // lies within one voxel of its centre).
          if (hit >= 0.0 && hit >= dist - res_) {
            seen_[i] = 1;
            ++seen_count_;
            ++added;
          }
        }
      }
  return added;
}

}  // namespace slider::sim
