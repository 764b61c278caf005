#pragma once
// Deltas and keyframes of the robot-centred sliding occupancy grid (two states: occupied /
// unknown). Cells are addressed by GLOBAL integer index: idx_g = floor(p_w / resolution).
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

struct MapUpdate {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  bool keyframe = false;               // true: occupied_added is the full occupied set
  double resolution_m = 0.1;
  Vec3i window_size_i = Vec3i::Zero(); // cells per axis (odd)
  Vec3i window_center_i = Vec3i::Zero();  // global index of the window centre cell
  double inflation_radius_m = 0.0;
  std::vector<std::int32_t> occupied_added;    // flat x y z global indices
  std::vector<std::int32_t> occupied_removed;  // flat x y z global indices
  bool operator==(const MapUpdate&) const = default;
};

}  // namespace slider::core
