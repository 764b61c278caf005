#pragma once
// Targets: AprilTags (tag36h11) fixed on obstacle surfaces, each reachable from the start.
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/sim/world.h"

namespace slider::sim {

// Free-space connectivity from the start on a coarse lattice. A lattice point is traversable
// when the box of +-(robot_radius + 0.05 m) around it holds no occupied voxel; moving between
// 6-neighbours (step <= 2*(robot_radius+0.05)) is then collision-free for a sphere of
// robot_radius. Built once per world by BFS from the start.
class Reachability {
 public:
  Reachability(const World& world, double robot_radius_m = 0.3, double step_m = 0.5);
  [[nodiscard]] bool reachable(const Vec3& p_w) const;   // nearest lattice point reachable
  [[nodiscard]] std::size_t reachableCount() const { return reachable_count_; }
  [[nodiscard]] std::size_t latticeSize() const { return flags_.size(); }
  // Reachable share of the lattice (the flight volume), [0, 1]; 0 for an empty lattice.
  [[nodiscard]] double reachableShare() const {
    return flags_.empty() ? 0.0 : static_cast<double>(reachable_count_) / static_cast<double>(flags_.size());
  }
  [[nodiscard]] double step() const { return step_; }
  [[nodiscard]] std::size_t memoryBytes() const { return flags_.capacity(); }

 private:
  [[nodiscard]] Vec3 point(int i, int j, int k) const { return origin_ + Vec3(i, j, k) * step_; }
  Vec3 origin_;
  double step_;
  int n_[3] = {0, 0, 0};
  std::vector<std::uint8_t> flags_;  // 0 blocked / unknown, 1 free, 2 reachable
  std::size_t reachable_count_ = 0;
};

struct TargetConfig {
  int count = 16;                    // number of targets, [0, 587] (tag36h11 has 587 ids)
  std::uint64_t seed = 7;            // placement seed
  int first_tag_id = 0;              // ids first_tag_id .. first_tag_id+count-1, [0, 586]
  double min_height_m = 0.6;         // tag centre height band (m, world z) ...
  double max_height_m = 25.0;        // ... clipped to the flight volume minus 0.3 m
  double min_separation_m = 6.0;     // m between targets, [0, 100]; relaxed if placement stalls
  double max_normal_z = 0.5;         // |n_z| limit: tags go on (near-)vertical surfaces, [0, 1]
  double surface_offset_m = 0.01;    // tag centre in front of the voxel face (m), [0, 0.1]
  double robot_radius_m = 0.3;       // for the reachability test (m), (0, 2]
  void validate() const;
};

struct Target {
  std::int32_t tag_id = 0;
  Vec3 position_w = Vec3::Zero();    // tag centre on the surface (m)
  Vec3 normal_w = Vec3::UnitX();     // outward unit normal
  bool operator==(const Target&) const = default;
};

// Outward surface normal at an occupied voxel from the occupancy gradient of its 5x5x5
// neighbourhood; zero when undefined (voxel buried or isolated).
Vec3 surfaceNormal(const VoxelWorld& g, const Vec3i& voxel);

// Places cfg.count targets (throws std::runtime_error if the world has too few candidate
// surfaces). Each target: on an occupied voxel with a free voxel just in front along the
// normal, in the height band, and a reachable lattice point 0.6-2.5 m in front of it with
// line of sight to the tag.
std::vector<Target> placeTargets(const World& world, const Reachability& reach, const TargetConfig& cfg);

}  // namespace slider::sim
