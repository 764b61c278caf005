#pragma once
// Viewpoints and viewpoint clusters (VC).
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

struct Viewpoint {
  Vec3 position_w = Vec3::Zero();      // m
  double yaw_rad = 0.0;                // heading that faces the cluster
  std::uint32_t cluster_id = 0;        // frontier cluster it observes
  std::uint32_t gain = 0;              // observable frontier voxels of that cluster
  bool operator==(const Viewpoint&) const = default;
};

// A group of mutually visible viewpoints within r_vc of its centre.
struct ViewpointCluster {
  std::uint32_t id = 0;
  Vec3 center_w = Vec3::Zero();
  std::vector<std::uint32_t> frontier_ids;   // FCs covered by this VC
  std::vector<Viewpoint> viewpoints;         // best viewpoint of each FC, same order as frontier_ids
  bool operator==(const ViewpointCluster&) const = default;
};

// Full state of the VC set (transient-local: a restarted planner catches up from one sample).
struct ViewpointClusterSet {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  std::uint64_t version = 0;
  std::uint64_t frontier_version = 0;        // FC version this set was built from
  std::vector<ViewpointCluster> clusters;
  bool operator==(const ViewpointClusterSet&) const = default;
};

}  // namespace slider::core
