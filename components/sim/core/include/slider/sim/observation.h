#pragma once
// The paper's geometric observation model (ground truth, never available on a real drone):
// - a target is SEEN when it is inside the omni camera FoV (360 deg x [vfov_min, vfov_max]),
//   within r_good, in line of sight, and facing the camera (angle between its normal and the
//   direction to the camera <= max_view_angle);
// - COVERAGE is the fraction of target-relevant surface voxels (occupied, with a free
//   6-neighbour, centre inside the flight volume, above the ground layer) that the camera
//   has seen within r_camera with line of sight (and inside the FoV).
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"
#include "slider/sim/targets.h"
#include "slider/sim/world.h"

namespace slider::sim {

struct ObservationConfig {
  double r_good_m = 5.0;             // target detection range (m), (0, 50]
  double r_camera_m = 5.0;           // coverage range (m), (0, 50]
  double max_view_angle_deg = 75.0;  // normal vs direction-to-camera limit (deg), (0, 90]
  double vfov_min_deg = -50.0;       // camera vertical FoV (deg, body frame), [-90, 90)
  double vfov_max_deg = 50.0;        // (vfov_min, 90]
  double bucket_m = 2.0;             // surface-voxel bucket edge for coverage queries (m), [0.5, 20]
  void validate() const;
};

// The model's tests in their order; a view stops at the first it fails.
enum class ViewTest { kRange, kFov, kFacing, kBlocked, kVisible };
struct TargetView {
  ViewTest result = ViewTest::kRange;  // the first test failed, or kVisible
  double distance_m = 0.0;             // camera to target
  double blocked_in_front_m = -1.0;    // kBlocked: how far in front of the target the line met a voxel
};
// The view of a target at (p, n) from a camera with body yaw-only orientation (FoV test in the
// body frame) under cfg: within r_good (unless check_range is false), inside the vertical FoV,
// facing the camera, line of sight in world (the line is cast only when the others pass).
TargetView viewTarget(const VoxelWorld& world, const ObservationConfig& cfg, const core::Pose& camera_w, const Vec3& p_w,
                      const Vec3& n_w, bool check_range = true);
// True when the target is seen: viewTarget(...).result == kVisible.
bool targetVisible(const VoxelWorld& world, const ObservationConfig& cfg, const core::Pose& camera_w, const Vec3& p_w,
                   const Vec3& n_w);

// Incremental coverage of the target-relevant surface.
class CoverageTracker {
 public:
  CoverageTracker(const World& world, const ObservationConfig& cfg);
  // Marks the surface voxels seen from the camera pose; returns how many were new.
  std::size_t observe(const VoxelWorld& grid, const core::Pose& camera_w);
  [[nodiscard]] std::size_t surfaceVoxels() const { return seen_.size(); }
  [[nodiscard]] std::size_t seenVoxels() const { return seen_count_; }
  [[nodiscard]] double coverage() const {
    return seen_.empty() ? 0.0 : static_cast<double>(seen_count_) / static_cast<double>(seen_.size());
  }
  [[nodiscard]] std::size_t memoryBytes() const;
  [[nodiscard]] std::size_t raysLastObserve() const { return rays_last_; }
  // Surface voxel centres (for pictures / tests).
  [[nodiscard]] Vec3 voxelCenter(std::size_t i) const;
  [[nodiscard]] bool seen(std::size_t i) const { return seen_[i] != 0; }

 private:
  [[nodiscard]] Vec3i voxelIndex(std::size_t i) const {
    return {voxel_idx_[3 * i], voxel_idx_[3 * i + 1], voxel_idx_[3 * i + 2]};
  }
  ObservationConfig cfg_;
  Vec3 origin_ = Vec3::Zero();
  double res_ = 0.1;
  Vec3i bucket_dims_ = Vec3i::Zero();
  int bucket_vox_ = 20;                         // voxels per bucket edge
  std::vector<std::uint32_t> bucket_begin_;     // CSR: bucket b holds voxels [begin[b], begin[b+1])
  std::vector<std::uint16_t> voxel_idx_;        // 3 per surface voxel: grid ix, iy, iz
  std::vector<std::uint8_t> seen_;
  std::size_t seen_count_ = 0;
  std::size_t rays_last_ = 0;
  Aabb grid_bounds_;
};

}  // namespace slider::sim
