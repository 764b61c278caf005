#pragma once
// The read-only map interface that planning-side cores (viewpoint, topology, planner) use.
// Implemented by slider::map::GridReplica (the replica of the sliding_map grid) and by
// simple grids in tests. Unknown space is free (optimistic paradigm).
#include <algorithm>
#include <cmath>
#include <optional>

#include "slider/core/geometry.h"
#include "slider/core/seen_floor.h"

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
  // True when no cell touching box b (both faces included) is inflated: the planner's
  // corridor and guide-path test. This default samples isInflated on a lattice at
  // resolution() (both faces included); a map that stores its columns contiguously answers
  // it a column at a time (map::GridReplica). A non-finite box is not free.
  [[nodiscard]] virtual bool boxFree(const Aabb& b) const {
    if (!b.min.allFinite() || !b.max.allFinite()) return false;
    const BoxLattice l(b, resolution());
    for (int i = 0; i <= l.n[0]; ++i)
      for (int j = 0; j <= l.n[1]; ++j)
        for (int k = 0; k <= l.n[2]; ++k)
          if (isInflated(Vec3(l.at(0, i), l.at(1, j), l.at(2, k)))) return false;
    return true;
  }
  // The column of cells holding (x_w, y_w), from height cell k_from to k_to inclusive (k:
  // floor(z / resolution()); either direction): the first raw occupied cell met, or nullopt.
  // The seen floor's sweep asks this per ray step; a map that stores its columns contiguously
  // answers it a word at a time (map::GridReplica), this default a cell at a time.
  [[nodiscard]] virtual std::optional<int> firstOccupiedInColumn(double x_w, double y_w, int k_from, int k_to) const {
    const double res = resolution();
    const int step = k_to >= k_from ? 1 : -1;
    for (int k = k_from;; k += step) {
      if (isOccupied(Vec3(x_w, y_w, (static_cast<double>(k) + 0.5) * res))) return k;
      if (k == k_to) return std::nullopt;
    }
  }
};

// The flight envelope over another map, for the robot centre: space below min_z_m or above
// max_z_m (a geofence in height) and, when a SeenFloor is given, points whose body bottom
// lies outside the span the LiDAR's FoV has swept in the columns the body touches count as
// inflated obstacle, so every planner query (guide path, corridor, dense trajectory check,
// inflated line of sight) keeps the robot inside both. Raw occupancy and raw line of sight
// (visibility) are the base map's. Why: the LiDAR's vertical FoV (-7 deg) leaves the cone
// under the robot unseen and unknown is free, so without them a trajectory may sag into a
// floor (garage, seed 1: collision at z = 0.18 m) or onto a roof or bush top never seen.
class FlightEnvelopeQuery final : public OccupancyQuery {
 public:
  FlightEnvelopeQuery(const OccupancyQuery& base, double min_z_m, double max_z_m, const SeenFloor* floor = nullptr)
      : base_(&base), floor_(floor), min_z_(min_z_m), max_z_(max_z_m) {}
  [[nodiscard]] bool inBand(const Vec3& p_w) const { return p_w.z() >= min_z_ && p_w.z() <= max_z_; }
  [[nodiscard]] bool inEnvelope(const Vec3& p_w) const { return inBand(p_w) && (floor_ == nullptr || floor_->allows(p_w)); }
  [[nodiscard]] double resolution() const override { return base_->resolution(); }
  [[nodiscard]] bool inWindow(const Vec3& p_w) const override { return base_->inWindow(p_w); }
  [[nodiscard]] bool isOccupied(const Vec3& p_w) const override { return base_->isOccupied(p_w); }
  [[nodiscard]] bool isInflated(const Vec3& p_w) const override { return !inEnvelope(p_w) || base_->isInflated(p_w); }
  // The band is convex in z: a segment stays inside when both ends do (the end cell is
  // excluded from the obstacle test, as in the base map, but not from the envelope). The
  // seen floor is not convex: sampled along the segment at a quarter column.
  [[nodiscard]] bool lineFree(const Vec3& a_w, const Vec3& b_w, bool inflated) const override {
    if (inflated) {
      if (!inBand(a_w) || !inBand(b_w)) return false;
      if (floor_ != nullptr) {
        const double step = 0.25 * floor_->config().column_m;
        const int n = std::max(1, static_cast<int>(std::ceil((b_w - a_w).norm() / step)));
        for (int i = 0; i <= n; ++i)
          if (!floor_->allows(a_w + (b_w - a_w) * (static_cast<double>(i) / n))) return false;
      }
    }
    return base_->lineFree(a_w, b_w, inflated);
  }
  [[nodiscard]] Aabb windowBounds() const override { return base_->windowBounds(); }
  // The band is convex in z: it holds for the box when it holds at its bottom and top. The
  // floor holds on the lattice the default samples (SeenFloor::allowsBox). Then the base
  // map's box test.
  [[nodiscard]] bool boxFree(const Aabb& b) const override {
    if (!b.min.allFinite() || !b.max.allFinite()) return false;
    if (!inBand(b.min) || !inBand(b.max)) return false;
    if (floor_ != nullptr && !floor_->allowsBox(b, resolution())) return false;
    return base_->boxFree(b);
  }
  [[nodiscard]] std::optional<int> firstOccupiedInColumn(double x_w, double y_w, int k_from, int k_to) const override {
    return base_->firstOccupiedInColumn(x_w, y_w, k_from, k_to);
  }
  [[nodiscard]] double minZ() const { return min_z_; }
  [[nodiscard]] double maxZ() const { return max_z_; }

 private:
  const OccupancyQuery* base_;
  const SeenFloor* floor_;
  double min_z_, max_z_;
};

}  // namespace slider::core
