#pragma once
// Omnidirectional camera as `faces` pinhole cameras around the body z axis (face k looks
// along body yaw k*360/faces deg). Camera frame: x right, y down, z forward (OpenCV); the
// extrinsic of face k is T_body_camera. With the defaults (4 faces of 640x1080, fx = fy = 320)
// the union of the faces covers 360 deg x [-50, 50] deg (the height is set so that even the
// face edges reach +-50 deg).
//
// Rendering is CPU ray casting through the VoxelWorld: surfaces are shaded by their face
// normal (fixed sun + ambient), a coarse albedo pattern, and distance fog; targets are
// planar squares at their position facing along their normal, textured with the real
// tag36h11 bit pattern (apriltag_to_image).
#include <cstdint>
#include <vector>

#include "slider/core/sensor.h"
#include "slider/sim/targets.h"
#include "slider/sim/voxel_world.h"

namespace slider::sim {

struct CameraConfig {
  int faces = 4;                     // pinhole faces around z, [1, 8]; hfov = 360/faces deg
  int width = 640;                   // px per face, [16, 4096]
  int height = 1080;                 // px per face, [16, 4096]
  double rate_hz = 2.0;              // images per second (used by the Simulator), (0, 60]
  // Edge of the tag's black square (m), (0, 5]. The rendered square is 10/8 of it (the
  // tag36h11 image includes a one-cell white border). Default 0.4 m: 25.6 px at 5 m with
  // fx = 320 (>= 24 px needed at decimate 2, >= 14 px at decimate 1).
  double tag_edge_m = 0.4;
  double max_render_range_m = 40.0;  // beyond: sky/fog shade (m), (0, 500]
  int threads = 1;                   // render threads (rows split), [1, 16]
  // Surfaces are ray cast once per shading_step x shading_step pixels (tags always per
  // pixel), [1, 8]. 2 = a quarter of the rays; 1 = every pixel.
  int shading_step = 2;
  core::Vec3 offset_b = core::Vec3::Zero();  // camera centre in the body frame (m)
  double vfov_min_deg = -50.0;       // the observation model's vertical FoV (deg)
  double vfov_max_deg = 50.0;
  void validate() const;
};

class CameraRig {
 public:
  explicit CameraRig(const CameraConfig& cfg);   // validates cfg, caches the tag patterns
  [[nodiscard]] const CameraConfig& config() const { return cfg_; }
  [[nodiscard]] int faceCount() const { return cfg_.faces; }
  [[nodiscard]] core::PinholeIntrinsics intrinsics() const { return K_; }
  [[nodiscard]] core::Pose extrinsic(int face) const;   // T_body_camera of a face
  // Renders one face. face in [0, faces). Throws std::out_of_range on a bad face.
  [[nodiscard]] core::CameraImage renderFace(const VoxelWorld& world, const std::vector<Target>& targets,
                                             const core::Pose& body_pose_w, int face, core::TimeNs stamp_ns = 0,
                                             std::uint32_t seq = 0) const;
  [[nodiscard]] std::vector<core::CameraImage> renderAll(const VoxelWorld& world, const std::vector<Target>& targets,
                                                         const core::Pose& body_pose_w, core::TimeNs stamp_ns = 0,
                                                         std::uint32_t seq = 0) const;
  // tag36h11 pattern of an id (10x10, 0 black / 255 white), row 0 = top.
  [[nodiscard]] const std::vector<std::uint8_t>& tagPattern(int id) const;
  static constexpr int kTagCells = 10;

 private:
  CameraConfig cfg_;
  core::PinholeIntrinsics K_;
  std::vector<std::vector<std::uint8_t>> patterns_;
};

}  // namespace slider::sim
