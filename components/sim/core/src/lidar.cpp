#include "slider/sim/lidar.h"

#include <cmath>
#include <stdexcept>

#include "slider/core/parallel.h"
#include "slider/sim/rng.h"

namespace slider::sim {

void LidarConfig::validate() const {
  if (points_per_scan < 1 || points_per_scan > 1'000'000)
    throw std::invalid_argument("LidarConfig.points_per_scan must be in [1, 1e6]");
  if (!(rate_hz > 0.0 && rate_hz <= 100.0)) throw std::invalid_argument("LidarConfig.rate_hz must be in (0, 100]");
  if (!(fov_min_deg >= -90.0 && fov_min_deg < fov_max_deg && fov_max_deg <= 90.0))
    throw std::invalid_argument("LidarConfig.fov_min_deg/fov_max_deg must satisfy -90 <= min < max <= 90");
  if (!(max_range_m > 0.0 && max_range_m <= 200.0)) throw std::invalid_argument("LidarConfig.max_range_m must be in (0, 200]");
  if (!(min_range_m >= 0.0 && min_range_m < max_range_m))
    throw std::invalid_argument("LidarConfig.min_range_m must be in [0, max_range_m)");
  if (!(range_noise_std_m >= 0.0 && range_noise_std_m <= 1.0))
    throw std::invalid_argument("LidarConfig.range_noise_std_m must be in [0, 1]");
  if (threads < 1 || threads > 16) throw std::invalid_argument("LidarConfig.threads must be in [1, 16]");
  if (!extrinsic_b.position.allFinite() || !extrinsic_b.orientation.coeffs().allFinite())
    throw std::invalid_argument("LidarConfig.extrinsic_b must be finite");
}

Lidar::Lidar(const LidarConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  cfg_.extrinsic_b.orientation.normalize();
  sin_min_ = std::sin(cfg_.fov_min_deg * M_PI / 180.0);
  sin_max_ = std::sin(cfg_.fov_max_deg * M_PI / 180.0);
}

Vec3 Lidar::direction(std::uint64_t k) const {
  // R2 sequence (Roberts 2018): alpha = (1/g, 1/g^2), g = plastic number. Uniform on the
  // spherical band: azimuth uniform, sin(elevation) uniform.
  constexpr double g = 1.32471795724474602596;
  constexpr double a1 = 1.0 / g, a2 = 1.0 / (g * g);
  const double kd = static_cast<double>(k % (1ull << 52));
  double u = 0.5 + a1 * kd, v = 0.5 + a2 * kd;
  u -= std::floor(u);
  v -= std::floor(v);
  const double az = 2.0 * M_PI * u;
  const double s = sin_min_ + (sin_max_ - sin_min_) * v;
  const double c = std::sqrt(std::max(0.0, 1.0 - s * s));
  return {c * std::cos(az), c * std::sin(az), s};
}

void Lidar::scanRange(const VoxelWorld& world, const core::Pose& sensor_w, std::uint64_t scan_index, int begin,
                      int end, std::vector<float>& out) const {
  const Eigen::Matrix3d R = sensor_w.orientation.toRotationMatrix();
  const Vec3 o = sensor_w.position;
  const std::uint64_t base = scan_index * static_cast<std::uint64_t>(cfg_.points_per_scan);
  // Per-chunk noise stream keyed by (seed, scan, chunk start): independent of thread count.
  Rng rng(mixSeed(mixSeed(cfg_.seed, scan_index), static_cast<std::uint64_t>(begin)));
  const bool noisy = cfg_.range_noise_std_m > 0.0;
  for (int i = begin; i < end; ++i) {
    const Vec3 d = R * direction(base + static_cast<std::uint64_t>(i));
    const double r = world.raycastDistance(o, d, cfg_.max_range_m);
    const double noise = noisy ? rng.gaussian() * cfg_.range_noise_std_m : 0.0;  // drawn per ray
    if (r < 0.0) continue;
    const double rn = r + noise;
    if (rn < cfg_.min_range_m || rn > cfg_.max_range_m) continue;
    const Vec3 p = o + d * rn;
    out.push_back(static_cast<float>(p.x()));
    out.push_back(static_cast<float>(p.y()));
    out.push_back(static_cast<float>(p.z()));
  }
}

core::LidarScan Lidar::scan(const VoxelWorld& world, const core::Pose& body_pose_w, core::TimeNs stamp_ns,
                            std::uint64_t scan_index, LidarScanStats* stats) const {
  core::LidarScan s;
  s.stamp_ns = stamp_ns;
  s.seq = static_cast<std::uint32_t>(scan_index);
  s.sensor_pose_w = body_pose_w * cfg_.extrinsic_b;
  s.max_range_m = static_cast<float>(cfg_.max_range_m);
  const int n = cfg_.points_per_scan;
  // Fixed chunking (independent of the thread count) keeps the output identical.
  constexpr int kChunk = 2500;
  const int chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<float>> parts(static_cast<std::size_t>(chunks));
  auto work = [&](int first_chunk, int step) {
    for (int c = first_chunk; c < chunks; c += step) {
      auto& part = parts[static_cast<std::size_t>(c)];
      part.reserve(static_cast<std::size_t>(kChunk) * 3);
      scanRange(world, s.sensor_pose_w, scan_index, c * kChunk, std::min(n, (c + 1) * kChunk), part);
    }
  };
  const int threads = std::max(1, std::min(cfg_.threads, chunks));
  core::runOnThreads(threads, [&](int t) { work(t, threads); });
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  s.xyz_w.reserve(total);
  for (const auto& p : parts) s.xyz_w.insert(s.xyz_w.end(), p.begin(), p.end());
  if (stats) {
    stats->rays = static_cast<std::size_t>(n);
    stats->returns = s.size();
  }
  return s;
}

}  // namespace slider::sim
