#pragma once
// Sensor-side domain types: odometry, LiDAR scans, camera images.
#include <cstdint>
#include <string>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

// Vehicle state estimate, body frame in world frame.
struct Odometry {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  Pose pose_w;                         // T_world_body
  Vec3 velocity_w = Vec3::Zero();      // m/s, world frame
  Vec3 angular_velocity_b = Vec3::Zero();  // rad/s, body frame
  bool operator==(const Odometry&) const = default;
};

// One LiDAR sweep. Points are in the WORLD frame (already motion-compensated / transformed
// with the sensor pose at the stamp), flat: x0 y0 z0 x1 y1 z1 ... (metres, float32).
// sensor_pose_w is the pose of the sensor origin at the stamp (used for raycasting and
// FoV checks downstream).
struct LidarScan {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  Pose sensor_pose_w;
  float max_range_m = 0.0f;            // returns beyond this are not reported
  std::vector<float> xyz_w;            // 3 * num_points floats
  [[nodiscard]] std::size_t size() const { return xyz_w.size() / 3; }
  [[nodiscard]] Vec3f point(std::size_t i) const { return {xyz_w[3 * i], xyz_w[3 * i + 1], xyz_w[3 * i + 2]}; }
  bool operator==(const LidarScan&) const = default;
};

// Pinhole intrinsics (pixels).
struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  bool operator==(const PinholeIntrinsics&) const = default;
};

// One image of one face of the omnidirectional camera. Camera frame: x right, y down,
// z forward (optical axis), the usual OpenCV convention.
struct CameraImage {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  std::uint8_t camera_id = 0;
  std::uint32_t width = 0, height = 0;
  std::string encoding = "mono8";      // "mono8" only for now
  PinholeIntrinsics intrinsics;
  Pose extrinsic_b;                    // T_body_camera
  Pose body_pose_w;                    // T_world_body at the stamp (ground truth in sim)
  std::vector<std::uint8_t> data;      // row-major, width*height bytes for mono8
  bool operator==(const CameraImage&) const = default;
};

}  // namespace slider::core
