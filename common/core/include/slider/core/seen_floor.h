#pragma once
// SeenFloor: per map column, the lowest height the LiDAR's beams have reached so far.
//
// The sliding map has two states (occupied / unknown) and unknown is free, so a trajectory
// may descend into space no ray ever crossed. With a MID360-like LiDAR (vertical FoV
// [-7, 52] deg) that space is a cone under the robot: a drone at 2.5 m sees the floor only
// from 20 m away. Descending into it is how the stack hit parked car roofs, a bush top and
// a branch (session-3 runs). SeenFloor keeps, for each column of column_m x column_m, the
// lowest height a beam of some sensor pose q passed over it: without a map, the cone
// q.z - tan(-min_elevation) * (horizontal distance) within range_m; with the map as occluder
// (addSensorPose(q, &map), the default in the planner), azimuth_rays rays per pose march
// outward and every occupied cell below the sensor raises the lowest beam that passes it
// (the ground, a bush, a log: beyond them the floor is their top, not the cone), an occupied
// cell at the sensor's height ends the ray (nothing behind a trunk is claimed), and a column
// crossed by any ended ray is not claimed by that pose at all. A robot centre less than
// clearance_m above its column's floor (the robot radius: the body's bottom stays in swept
// space) is in space never swept (FlightEnvelopeQuery treats it as obstacle).
//
// Conservative per column: the claim is the highest beam height over the column (the cone:
// its nearest point to q) and a column counts only when all of it lies within range_m.
// Obstacles the map does not hold do not occlude (a branch hit once, hits_to_occupy 2).
// Tiles of 16 x 16 columns in a hash. The floor must only claim what the map still knows:
// the sliding map forgets the cells that leave its window, so forgetOutside(window) forgets
// those columns too (else a robot back in an area swept minutes ago would descend into
// space whose obstacles the map no longer holds). Inside the window a floor only goes down.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "slider/core/geometry.h"

namespace slider::core {

class OccupancyQuery;

struct SeenFloorConfig {
  bool enabled = false;
  double column_m = 0.5;           // (0.05, 5]: column edge
  double range_m = 13.0;           // (0, 100]: sensor range
  double min_elevation_deg = -7.0; // [-89, 0]: lowest beam of the sensor
  double clearance_m = 0.3;        // [-10, 10]: how far above the floor the robot centre must stay (< 0: below)
  int azimuth_rays = 720;          // [8, 7200]: rays per pose of the occluded sweep (0.5 deg: 0.11 m apart at 13 m)
  void validate() const;           // throws std::invalid_argument naming the field
};

class SeenFloor {
 public:
  static constexpr int kTile = 16;  // columns per tile edge

  explicit SeenFloor(const SeenFloorConfig& cfg);
  // Sweeps the beams of a sensor at sensor_w; occluders (may be null: the bare cone) are the
  // map's occupied cells. Throws std::invalid_argument when not finite.
  void addSensorPose(const Vec3& sensor_w, const OccupancyQuery* occluders = nullptr);
  // Forgets every column not entirely inside the xy extent of box_w (e.g. the map window).
  void forgetOutside(const Aabb& box_w);
  // Lowest swept height in the column holding (x, y); +infinity if never swept.
  [[nodiscard]] float floorAt(double x, double y) const;
  // True when a robot centre at p_w is at least clearance_m above its column's floor.
  [[nodiscard]] bool allows(const Vec3& p_w) const {
    return p_w.z() - cfg_.clearance_m >= static_cast<double>(floorAt(p_w.x(), p_w.y()));
  }
  [[nodiscard]] const SeenFloorConfig& config() const { return cfg_; }
  [[nodiscard]] std::size_t tiles() const { return tiles_.size(); }
  [[nodiscard]] std::size_t bytes() const;

 private:
  using Tile = std::array<float, kTile * kTile>;
  [[nodiscard]] static std::int64_t tileKey(std::int64_t tx, std::int64_t ty) {
    return (tx << 32) ^ (ty & 0xffffffffLL);
  }
  // Floor division: the tile holding column c (negative columns included).
  [[nodiscard]] static std::int64_t tileOf(std::int64_t c) { return c >= 0 ? c / kTile : -((-c + kTile - 1) / kTile); }
  // True when all of column (cx, cy) lies within range_m of q (horizontally).
  [[nodiscard]] bool withinRange(std::int64_t cx, std::int64_t cy, const Vec3& q) const;
  // The floor of column (cx, cy), its tile created (all +infinity) when new.
  float& slot(std::int64_t cx, std::int64_t cy);
  [[nodiscard]] std::int64_t column(double v) const { return static_cast<std::int64_t>(std::floor(v / cfg_.column_m)); }

  void sweepCone(const Vec3& q);
  void sweepOccluded(const Vec3& q, const OccupancyQuery& occ);
  void lowerBodyColumn(const Vec3& q);

  SeenFloorConfig cfg_;
  double slope_ = 0.0;  // tan(-min_elevation)
  // Scratch of the occluded sweep: per column of the pose's square, the claim and whether an
  // ended ray crossed it.
  std::vector<float> claim_;
  std::vector<std::uint8_t> shadow_;
  std::unordered_map<std::int64_t, Tile> tiles_;
  // Last tile looked up (queries come in runs along a trajectory).
  mutable std::int64_t last_key_ = std::numeric_limits<std::int64_t>::min();
  mutable const Tile* last_tile_ = nullptr;
};

}  // namespace slider::core
