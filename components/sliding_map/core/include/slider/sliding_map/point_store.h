#pragma once
// LocalPointStore: the downsampled local point cloud T_lidar (paper Sec. IV-A) with an
// incremental kd-tree: insert (one point per leaf voxel, the first one kept), box delete when
// the window slides, radius and k-nearest search.
//
// Backends (chosen by config, benchmarked in bench/sliding_map_bench.cpp):
//   kNanoflann  : nanoflann 1.4.3 KDTreeSingleIndexDynamicAdaptor (logarithmic forest of
//                 static trees, lazy deletion); the store compacts and rebuilds when more
//                 points are deleted than alive.
//   kBruteForce : the same store searched linearly (the reference for tests and benchmarks).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "slider/core/geometry.h"

namespace slider::sliding_map {

using core::Aabb;
using core::Vec3f;

enum class PointStoreBackend : std::uint8_t { kNanoflann = 0, kBruteForce = 1 };

struct PointStoreConfig {
  double leaf_m = 0.1;                  // downsampling voxel edge (m), (0, 10]
  PointStoreBackend backend = PointStoreBackend::kNanoflann;
  std::size_t compact_min_deleted = 4096;  // compact once deleted >= max(this, alive); >= 1
  void validate() const;                // throws std::invalid_argument naming the field
};

struct PointStoreMemory {
  std::size_t points_bytes = 0;  // point array (alive + not yet compacted)
  std::size_t voxel_bytes = 0;   // downsampling voxel hash
  std::size_t index_bytes = 0;   // kd-tree (estimate from its containers)
  [[nodiscard]] std::size_t total() const { return points_bytes + voxel_bytes + index_bytes; }
};

class LocalPointStore {
 public:
  explicit LocalPointStore(const PointStoreConfig& config = {});
  ~LocalPointStore();
  LocalPointStore(LocalPointStore&&) noexcept;
  LocalPointStore& operator=(LocalPointStore&&) noexcept;
  LocalPointStore(const LocalPointStore&) = delete;
  LocalPointStore& operator=(const LocalPointStore&) = delete;

  // Inserts the points whose leaf voxel holds none yet; non-finite points are skipped.
  // Returns how many were added.
  std::size_t insert(const std::vector<Vec3f>& points);
  // Deletes every point outside / inside the box. Returns how many were deleted.
  std::size_t removeOutside(const Aabb& box_w);
  std::size_t removeInside(const Aabb& box_w);
  void clear();

  // Points within radius_m of q, nearest first.
  [[nodiscard]] std::vector<Vec3f> radiusSearch(const Vec3f& q, float radius_m) const;
  // The k nearest points of q, nearest first (fewer when the store holds fewer).
  [[nodiscard]] std::vector<Vec3f> nearestK(const Vec3f& q, std::size_t k) const;

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::vector<Vec3f> points() const;  // alive points, in no particular order
  [[nodiscard]] PointStoreMemory memoryBytes() const;
  [[nodiscard]] const PointStoreConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slider::sliding_map
