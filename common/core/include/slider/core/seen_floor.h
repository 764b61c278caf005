#pragma once
// SeenFloor: per map column, the lowest height the LiDAR's field of view has reached so far.
//
// The sliding map has two states (occupied / unknown) and unknown is free, so a trajectory
// may descend into space no ray ever crossed. With a MID360-like LiDAR (vertical FoV
// [-7, 52] deg) that space is a cone under the robot: a drone at 2.5 m sees the floor only
// from 20 m away. Descending into it is how the stack hit parked car roofs, a bush top and
// a branch (session-3 runs). SeenFloor keeps, for each column of column_m x column_m, the
// lowest point of the sensor's downward cone, min over sensor poses q with the column inside
// range_m of q, of q.z - tan(-min_elevation) * (horizontal distance). A robot centre less than
// clearance_m above its column's floor (the robot radius: the body's bottom stays in swept
// space) is in space never swept by the FoV (FlightEnvelopeQuery treats it as obstacle).
//
// Conservative per column: the distance used is the column's nearest point to q (highest
// cone point in the column) and a column counts only when all of it lies within range_m.
// Occlusion is not modelled (a column behind a trunk counts as swept): the guard bounds the
// FoV's geometry, not what the rays actually reached. Tiles of 16 x 16 columns in a hash.
// The floor must only claim what the map still knows: the sliding map forgets the cells that
// leave its window, so forgetOutside(window) forgets those columns too (else a robot back in
// an area swept minutes ago would descend into space whose obstacles the map no longer holds:
// forest seed 1, a collision at z 1.26 m in a 23 deg descent, session 5). Inside the window a
// floor only goes down.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "slider/core/geometry.h"

namespace slider::core {

struct SeenFloorConfig {
  bool enabled = false;
  double column_m = 0.5;           // (0.05, 5]: column edge
  double range_m = 13.0;           // (0, 100]: sensor range
  double min_elevation_deg = -7.0; // [-89, 0]: lowest beam of the sensor
  double clearance_m = 0.3;        // [-10, 10]: how far above the floor the robot centre must stay (< 0: below)
  void validate() const;           // throws std::invalid_argument naming the field
};

class SeenFloor {
 public:
  static constexpr int kTile = 16;  // columns per tile edge

  explicit SeenFloor(const SeenFloorConfig& cfg);
  // Sweeps the cone of a sensor at sensor_w. Throws std::invalid_argument when not finite.
  void addSensorPose(const Vec3& sensor_w);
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
  // The floor of column (cx, cy), its tile created (all +infinity) when new.
  float& slot(std::int64_t cx, std::int64_t cy);
  [[nodiscard]] std::int64_t column(double v) const { return static_cast<std::int64_t>(std::floor(v / cfg_.column_m)); }

  SeenFloorConfig cfg_;
  double slope_ = 0.0;  // tan(-min_elevation)
  std::unordered_map<std::int64_t, Tile> tiles_;
  // Last tile looked up (queries come in runs along a trajectory).
  mutable std::int64_t last_key_ = std::numeric_limits<std::int64_t>::min();
  mutable const Tile* last_tile_ = nullptr;
};

}  // namespace slider::core
