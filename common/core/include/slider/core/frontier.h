#pragma once
// Frontier clusters (FC): groups of insufficiently observed surface voxels. Global and
// persistent: they live on outside the sliding window until observed.
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

enum class FrontierType : std::uint8_t {
  kLidar = 0,   // not observed well by the LiDAR (beyond r_lidar, out of FoV or occluded)
  kCamera = 1,  // LiDAR-good but not seen by the camera within r_camera
};

struct FrontierCluster {
  std::uint32_t id = 0;                // unique, never reused within a mission
  FrontierType type = FrontierType::kLidar;
  Vec3 centroid_w = Vec3::Zero();      // m
  Vec3 normal_w = Vec3::UnitX();       // dominant outward surface normal (unit)
  Aabb box_w;                          // AABB of the voxel centres
  std::vector<float> voxels_w;         // flat x y z voxel centres (m, world)
  std::vector<float> normals_w;        // flat nx ny nz per voxel (unit), same length as voxels_w
  [[nodiscard]] std::size_t size() const { return voxels_w.size() / 3; }
  bool operator==(const FrontierCluster&) const = default;
};

// One change of the global cluster queue L_clu.
struct FrontierClusterDelta {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  std::uint64_t version = 0;           // increments on every change of L_clu
  bool full_state = false;             // true: `changed` holds every live cluster; drop all others
  std::vector<FrontierCluster> changed;   // added or modified clusters, by id
  std::vector<std::uint32_t> removed;     // ids no longer alive
  std::uint32_t total_clusters = 0;    // live clusters after this delta
  bool operator==(const FrontierClusterDelta&) const = default;
};

}  // namespace slider::core
