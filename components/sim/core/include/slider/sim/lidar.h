#pragma once
// LiDAR modelled on the Livox MID360: 360 deg horizontal, [-7, 52] deg vertical, a
// non-repetitive pattern (an R2 low-discrepancy sequence whose index keeps running from scan
// to scan, so consecutive scans sample different directions and the coverage of the FoV
// keeps densifying), points_per_scan rays per scan, max range, Gaussian range noise.
#include <cstdint>
#include <vector>

#include "slider/core/sensor.h"
#include "slider/sim/voxel_world.h"

namespace slider::sim {

struct LidarConfig {
  int points_per_scan = 20000;       // rays per scan (200k pts/s at 10 Hz), [1, 1e6]
  double rate_hz = 10.0;             // scans per second, (0, 100]
  double fov_min_deg = -7.0;         // vertical FoV lower edge (deg, sensor frame), [-90, 90)
  double fov_max_deg = 52.0;         // vertical FoV upper edge (deg), (fov_min, 90]
  double min_range_m = 0.1;          // blind zone (m), [0, max_range)
  double max_range_m = 13.0;         // no returns beyond (m), (0, 200]
  double range_noise_std_m = 0.02;   // Gaussian range noise sigma (m), [0, 1]; 0 = exact
  std::uint64_t seed = 11;           // noise seed
  int threads = 2;                   // worker threads inside scan(), [1, 16] (output independent of it)
  core::Pose extrinsic_b;            // T_body_lidar (default: at the body origin, aligned)
  void validate() const;
};

struct LidarScanStats {
  std::size_t rays = 0;
  std::size_t returns = 0;           // rays that hit within [min, max] range
};

class Lidar {
 public:
  explicit Lidar(const LidarConfig& cfg);  // validates cfg
  [[nodiscard]] const LidarConfig& config() const { return cfg_; }
  // Direction of ray k of the endless pattern in the sensor frame (unit).
  [[nodiscard]] Vec3 direction(std::uint64_t k) const;
  // One scan from the body pose at stamp t. The pattern index and the noise stream are
  // functions of scan_index (normally t / period), so a scan is a pure function of
  // (world, pose, scan_index): repeatable in any call order.
  core::LidarScan scan(const VoxelWorld& world, const core::Pose& body_pose_w, core::TimeNs stamp_ns,
                       std::uint64_t scan_index, LidarScanStats* stats = nullptr) const;

 private:
  void scanRange(const VoxelWorld& world, const core::Pose& sensor_w, std::uint64_t scan_index, int begin, int end,
                 std::vector<float>& out) const;
  LidarConfig cfg_;
  double sin_min_, sin_max_;
};

}  // namespace slider::sim
