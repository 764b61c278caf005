#pragma once
// Viewpoint generation for one frontier cluster: template transform at the centroid along the
// dominant normal, collision check in the inflated map, ranking by observable frontier voxels.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slider/core/frontier.h"
#include "slider/core/occupancy_query.h"
#include "slider/core/viewpoint.h"
#include "slider/viewpoint/viewpoint_config.h"

namespace slider::viewpoint {

struct GenerationStats {
  std::size_t candidates = 0;         // template positions tried
  std::size_t in_collision = 0;       // rejected by the inflated map
  std::size_t low_gain = 0;           // rejected: fewer than min_gain visible voxels
  std::size_t outranked = 0;          // its rays stopped: it could not reach the k-th best gain
  std::size_t visibility_checks = 0;  // lineFree calls for voxel visibility
};

// Why a frontier cluster is unusable, or nullopt when it is well-formed.
[[nodiscard]] std::optional<std::string> checkCluster(const core::FrontierCluster& fc);

// Number of the (sampled) voxels of `fc` visible from `p_w` under the camera model, scaled to
// the full voxel count when sampled. `upper_bound_only` skips the line-of-sight test. With
// stop_below > 0 the rays stop once the gain cannot reach stop_below; a result under it is then
// a lower bound, one at or above it the exact gain.
[[nodiscard]] std::uint32_t observableVoxels(const core::FrontierCluster& fc, const core::Vec3& p_w,
                                             const ViewpointConfig& cfg, const core::OccupancyQuery& map,
                                             bool upper_bound_only, std::size_t* visibility_checks = nullptr,
                                             std::uint32_t stop_below = 0);

// The best `cfg.viewpoints_per_cluster` viewpoints of `fc`, best first (gain desc, then the
// template order). Empty when no candidate is collision-free with line of sight.
// Precondition: checkCluster(fc) == nullopt.
[[nodiscard]] std::vector<core::Viewpoint> generateViewpoints(const core::FrontierCluster& fc,
                                                              const ViewpointConfig& cfg,
                                                              const core::OccupancyQuery& map,
                                                              GenerationStats* stats = nullptr);

}  // namespace slider::viewpoint
