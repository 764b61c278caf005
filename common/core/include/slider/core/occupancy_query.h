#pragma once
// The read-only map interface that planning-side cores (viewpoint, topology, planner) use.
// Implemented by slider::map::GridReplica (the replica of the sliding_map grid) and by
// simple grids in tests. Unknown space is free (optimistic paradigm).
#include "slider/core/geometry.h"

namespace slider::core {

class OccupancyQuery {
 public:
  virtual ~OccupancyQuery() = default;
  [[nodiscard]] virtual double resolution() const = 0;
  // True when p lies inside the current local window.
  [[nodiscard]] virtual bool inWindow(const Vec3& p_w) const = 0;
  // Occupied cell (raw obstacle). Outside the window: false (unknown = free).
  [[nodiscard]] virtual bool isOccupied(const Vec3& p_w) const = 0;
  // Occupied after inflation by the robot radius: the collision test for the robot centre.
  [[nodiscard]] virtual bool isInflated(const Vec3& p_w) const = 0;
  // Line of sight from a to b through raw occupied cells (false when a cell on the segment,
  // excluding the end cell, is occupied). inflated=true tests the inflated layer instead.
  [[nodiscard]] virtual bool lineFree(const Vec3& a_w, const Vec3& b_w, bool inflated) const = 0;
  // Window bounds in metres (world frame).
  [[nodiscard]] virtual Aabb windowBounds() const = 0;
};

}  // namespace slider::core
