#pragma once
// M_obs: the local observation-quality map (paper Table I, M^obs_rc). A hash map from a
// 0.2 m voxel id to the voxel's LiDAR and camera observation state. In F_local it holds
// only voxels inside the sliding window (prune() drops the rest when the window moves);
// in F_global it is never pruned.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "slider/core/geometry.h"

namespace slider::frontier {

// Voxel ids: signed integer voxel coordinates packed into 64 bits (21 bits per axis,
// +-2^20 voxels = +-209 km at 0.2 m).
using VoxelKey = std::uint64_t;

struct VoxelGridSpec {
  double size_m = 0.2;
  [[nodiscard]] core::Vec3i index(const core::Vec3& p_w) const {
    return {static_cast<int>(std::floor(p_w.x() / size_m)), static_cast<int>(std::floor(p_w.y() / size_m)),
            static_cast<int>(std::floor(p_w.z() / size_m))};
  }
  [[nodiscard]] core::Vec3 center(const core::Vec3i& idx) const {
    return (idx.cast<double>() + core::Vec3::Constant(0.5)) * size_m;
  }
  [[nodiscard]] core::Vec3 center(VoxelKey key) const { return center(unpack(key)); }
  static VoxelKey pack(const core::Vec3i& idx) {
    constexpr std::uint64_t kMask = (1ULL << 21) - 1;
    constexpr int kOffset = 1 << 20;
    return ((static_cast<std::uint64_t>(idx.x() + kOffset) & kMask) << 42) |
           ((static_cast<std::uint64_t>(idx.y() + kOffset) & kMask) << 21) |
           (static_cast<std::uint64_t>(idx.z() + kOffset) & kMask);
  }
  static core::Vec3i unpack(VoxelKey key) {
    constexpr std::uint64_t kMask = (1ULL << 21) - 1;
    constexpr int kOffset = 1 << 20;
    return {static_cast<int>((key >> 42) & kMask) - kOffset, static_cast<int>((key >> 21) & kMask) - kOffset,
            static_cast<int>(key & kMask) - kOffset};
  }
  // True when the index is representable (|i| < 2^20 on every axis).
  static bool representable(const core::Vec3i& idx) {
    constexpr int kLimit = (1 << 20) - 1;
    return (idx.array().abs() < kLimit).all();
  }
};

// Frontier tier recorded for a voxel: what L_clu (or the pending pool) currently holds it as.
enum class FrontierTier : std::uint8_t { kNone = 0, kLidar = 1, kCamera = 2 };

// Observation state of one voxel for one sensor.
enum class Quality : std::uint8_t {
  kPoor = 0,      // seen, not (yet) sufficiently observed; not yet judged this scan (S_old)
  kGood = 1,      // sufficiently observed (in FoV, visible, within the good range)
  kFrontier = 2,  // judged insufficient by the current pose and the history: a frontier
};

struct ObsVoxel {
  core::Vec3f normal = core::Vec3f::UnitZ();  // unit surface normal, oriented towards the sensor
  float lidar_dist_m = kNever;   // best (smallest) LiDAR observation distance so far (m)
  float camera_dist_m = kNever;  // best camera observation distance (in FoV, visible) so far (m)
  std::uint32_t hist_checked = 0;  // history poses [0, hist_checked) already tested for this voxel
  Quality lidar = Quality::kPoor;
  Quality camera = Quality::kPoor;
  std::uint8_t normal_support = 0;  // scan points behind the normal estimate (saturates at 255)
  FrontierTier recorded = FrontierTier::kNone;  // tier under which L_clu / pending holds it
  static constexpr float kNever = std::numeric_limits<float>::infinity();
  [[nodiscard]] bool wellObserved() const { return lidar == Quality::kGood && camera == Quality::kGood; }
};

class ObservationMap {
 public:
  using Map = std::unordered_map<VoxelKey, ObsVoxel>;

  ObsVoxel* find(VoxelKey key) {
    auto it = map_.find(key);
    return it == map_.end() ? nullptr : &it->second;
  }
  [[nodiscard]] const ObsVoxel* find(VoxelKey key) const {
    auto it = map_.find(key);
    return it == map_.end() ? nullptr : &it->second;
  }
  // Inserts a default voxel if absent; returns it and whether it was inserted.
  std::pair<ObsVoxel*, bool> emplace(VoxelKey key) {
    auto [it, inserted] = map_.try_emplace(key);
    return {&it->second, inserted};
  }
  // Removes every voxel whose centre lies outside `bounds`; returns how many were removed.
  std::size_t prune(const core::Aabb& bounds, const VoxelGridSpec& spec);
  [[nodiscard]] std::size_t size() const { return map_.size(); }
  [[nodiscard]] const Map& voxels() const { return map_; }
  // Heap bytes: nodes (key + value + next pointer + cached hash, rounded) and the bucket array.
  [[nodiscard]] std::size_t memoryBytes() const;

 private:
  Map map_;
};

}  // namespace slider::frontier
