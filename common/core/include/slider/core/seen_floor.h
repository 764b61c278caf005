#pragma once
// SeenFloor: per map column, the span of heights the LiDAR's beams have swept: from the
// lowest beam that passed over it up to the highest.
//
// The sliding map has two states (occupied / unknown) and unknown is free, so a trajectory
// may descend into space no ray ever crossed. With a MID360-like LiDAR (vertical FoV
// [-7, 52] deg) that space is a cone under the robot: a drone at 2.5 m sees the floor only
// from 20 m away. Descending into it is how the stack hit parked car roofs, a bush top and
// a branch (session-3 runs). SeenFloor keeps, for each column of column_m x column_m, the
// lowest height a beam of some sensor pose q passed over it: without a map, the cone
// q.z - tan(-min_elevation) * (horizontal distance) within range_m; with the map as occluder
// (addSensorPose(q, &map), the default in the planner), azimuth_rays rays per pose march
// outward and every occupied cell below the sensor raises the lowest beam to pass one cell
// over it (the ground, a bush, a log, a roof: beyond them the floor is their top plus a cell,
// not the cone; the cell is the inflation's: campus seed 1, 521 s, the body's bottom sank
// 0.02 m into a roof whose cells the map held only here and there), an occupied
// cell at the sensor's height ends the ray (nothing behind a trunk is claimed, or with
// level_behind_occluders only the pose's level), and a column crossed by any ended ray is not
// claimed by that pose at all. A robot whose bottom (centre
// - clearance_m, the robot radius) lies outside the span of any column its horizontal disc
// of that radius touches reaches into space never swept
// (FlightEnvelopeQuery treats it as obstacle): the body must not reach into a wall's column
// below the wall's top (campus seed 1, 31.7 s: the centre's column was swept to the ground,
// the wall 0.3 m beside it never below the roof).
//
// Conservative per column: the claim is the highest beam height over the column (the cone:
// its nearest point to q) and a column counts only when all of it lies within range_m.
// A pose's claim is a span, [lowest beam, highest beam (max_elevation_deg)] over the column:
// the floor swept from a pose under a tree crown does not hold at the crown's height (campus
// seed 1, 330 s: a claim from 1.1 m let the robot descend onto a crown's shoulder at 8.1 m).
// The robot's bottom must lie inside the span; above the bottom, unknown is free. The map
// occludes the upward beams too: every occupied cell above the sensor lowers the highest beam
// to pass a cell under its bottom (campus seed 1, 53.9 s: poses at 5.5-7.2 m under a crown
// claimed its unseen side up to 15 m and the robot, descending beside it, hit it). The sweep
// asks the map a column range per ray step (OccupancyQuery::firstOccupiedInColumn).
// Obstacles the map does not hold do not occlude (a branch hit once, hits_to_occupy 2), but
// behind an occupied cell a ray passed over (as deep under it as the lowest beam can still
// descend) no claim goes under the cell's top + occluder_margin_m (floor_behind_occluders): a flat roof is met only at
// the -7 deg beam's grazing incidence and seldom makes a cell, its wall does (campus seed 1,
// 1364 s: claims 0.5 m into a roof at 9.0 m the map did not hold, its wall it held to 8.9 m).
// Nor does any claim of a sweep go under the top of the lowest occupied cell it met under the
// sensor (floor_at_lowest_surface): a ground met at grazing incidence is in the map only here
// and there, and between its cells the beams went on under it (forest seed 1, 466.9 s).
// Tiles of 16 x 16 columns in a hash. The floor must only claim what the map still knows:
// the sliding map forgets the cells that leave its window, so forgetOutside(window) forgets
// those columns too (else a robot back in an area swept minutes ago would descend into
// space whose obstacles the map no longer holds). Inside the window a span only widens,
// except when a pose's span does not overlap it (then the pose's replaces it).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <unordered_map>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

class OccupancyQuery;

struct SeenFloorConfig {
  bool enabled = false;
  double column_m = 0.5;           // (0.05, 5]: column edge
  double range_m = 13.0;           // (0, 100]: sensor range
  double min_elevation_deg = -7.0; // [-89, 0]: lowest beam of the sensor
  double max_elevation_deg = 52.0; // (0, 89]: highest beam of the sensor (the span's top; 89: unlimited in practice)
  double clearance_m = 0.3;        // [-10, 10]: how far above the floor the robot centre must stay (< 0: below)
  int azimuth_rays = 720;          // [8, 7200]: rays per pose of the occluded sweep (0.5 deg: 0.11 m apart at 13 m)
  int threads = 1;                 // [1, 8]: threads of the occluded sweep (the result is the same with any count)
  double sweep_delay_s = 1.0;      // [0, 10]: addPose sweeps a pose's beams this late (the body at once)
  bool floor_behind_occluders = true;  // behind an occupied cell a ray passed over, no claim under its top + occluder_margin_m
  double occluder_margin_m = 0.2;  // [0, 5]
  // No claim of an occluded sweep under the top of the lowest occupied map cell the sweep met
  // under the sensor (of each column it asked, the highest under the sensor's cell): beams do
  // not pass through the ground, but a ground met at grazing incidence is only here and there
  // in the map (2 hits per cell), and the sweep's beams went on under it where it was not
  // (forest seed 1, 466.9 s: claims at -0.68 m, 11 m from a pose at 0.75 m, and the robot
  // flew into the ground at 4.5 m/s).
  bool floor_at_lowest_surface = true;
  // Behind an occupied cell at the sensor's height (a trunk, a wall: the ray ends there) the
  // rest of the ray claims the pose's level, [z - clearance_m, z], instead of nothing: the
  // robot may pass behind it at the height it looked from (the body's bottom no lower than
  // the sensor's z - clearance_m), never lower. Off: nothing behind it is claimed by that pose.
  // A column also crossed by a ray that saw its floor keeps the higher (the level's) floor.
  bool level_behind_occluders = false;
  void validate() const;           // throws std::invalid_argument naming the field
};

class SeenFloor {
 public:
  static constexpr int kTile = 16;  // columns per tile edge

  explicit SeenFloor(const SeenFloorConfig& cfg);
  // Sweeps the beams of a sensor at sensor_w; occluders (may be null: the bare cone) are the
  // map's occupied cells. Throws std::invalid_argument when not finite.
  void addSensorPose(const Vec3& sensor_w, const OccupancyQuery* occluders = nullptr);
  // The body was at body_w: the columns its disc touches are swept from body_w.z -
  // clearance_m to body_w.z + clearance_m (addSensorPose does this for its pose too). For a
  // caller that sweeps poses late (after the map has taken in their scans). Throws
  // std::invalid_argument when not finite.
  void addBody(const Vec3& body_w);
  // A pose stamped stamp_ns: the body at once, the beams once sweep_delay_s old (when the map
  // holds what that pose's scan hit: swept at once, the beams pass through the occluders its
  // own scan hit, 2 hits occupy and map updates lag; campus seed 1, 89 s, claims under a roof
  // first seen that instant). Poses older than the delay are swept now, then the body again
  // (a late sweep must not replace the current body's span). A stamp before the previous one
  // (a restarted clock) drops the waiting poses. on_swept (may be empty) is called with each
  // waiting pose right after its beams are swept (tools that trace which pose claimed what).
  // Throws std::invalid_argument when not finite.
  void addPose(TimeNs stamp_ns, const Vec3& sensor_w, const OccupancyQuery* occluders = nullptr,
               const std::function<void(TimeNs, const Vec3&)>& on_swept = {});
  [[nodiscard]] std::size_t pendingPoses() const { return pending_.size(); }
  // Forgets every column not entirely inside the xy extent of box_w (e.g. the map window).
  void forgetOutside(const Aabb& box_w);
  // The swept span of the column holding (x, y): its floor (+infinity if never swept) and
  // its top (-infinity if never swept).
  [[nodiscard]] float floorAt(double x, double y) const { return spanAt(x, y).lo; }
  [[nodiscard]] float topAt(double x, double y) const { return spanAt(x, y).hi; }
  // True when the body's bottom (p_w.z - clearance_m) lies inside the swept span of every
  // column the body's horizontal disc (radius clearance_m) touches: beside a wall the body
  // reaches into the wall's column, which no beam crossed below the roof.
  [[nodiscard]] bool allows(const Vec3& p_w) const;
  // allows(p) for every p of the lattice over b at step (BoxLattice, both faces included),
  // without a disc per point: the columns of the union of the points' discs are found per
  // axis (the lattice is a product, so the nearest point to a column is), each looked up once.
  [[nodiscard]] bool allowsBox(const Aabb& b, double step) const;
  [[nodiscard]] const SeenFloorConfig& config() const { return cfg_; }
  [[nodiscard]] std::size_t tiles() const { return tiles_.size(); }
  [[nodiscard]] std::size_t bytes() const;

 private:
  // One swept height interval per column: [lo, hi], empty when lo > hi.
  struct Span {
    float lo = std::numeric_limits<float>::infinity();
    float hi = -std::numeric_limits<float>::infinity();
  };
  using Tile = std::array<Span, kTile * kTile>;
  [[nodiscard]] Span spanAt(double x, double y) const;
  // The intersection of the spans of every column the body disc at (x, y) touches.
  [[nodiscard]] Span discSpan(double x, double y) const;
  // Merges a pose's span into a column: the union when they overlap, else the pose's (it
  // holds the pose's height; a single interval cannot keep both).
  static void merge(Span& s, float lo, float hi);
  [[nodiscard]] static std::int64_t tileKey(std::int64_t tx, std::int64_t ty) {
    return (tx << 32) ^ (ty & 0xffffffffLL);
  }
  // Floor division: the tile holding column c (negative columns included).
  [[nodiscard]] static std::int64_t tileOf(std::int64_t c) { return c >= 0 ? c / kTile : -((-c + kTile - 1) / kTile); }
  // True when all of column (cx, cy) lies within range_m of q (horizontally).
  [[nodiscard]] bool withinRange(std::int64_t cx, std::int64_t cy, const Vec3& q) const;
  // The span of column (cx, cy), its tile created (all empty) when new.
  Span& slot(std::int64_t cx, std::int64_t cy);
  // The top of the span a pose at q sweeps over column (cx, cy): its highest beam at the
  // column's nearest point, capped by the range at its farthest (conservative over the column).
  [[nodiscard]] float spanTop(std::int64_t cx, std::int64_t cy, const Vec3& q) const;
  [[nodiscard]] std::int64_t column(double v) const { return static_cast<std::int64_t>(std::floor(v / cfg_.column_m)); }

  void sweepCone(const Vec3& q);
  void sweepOccluded(const Vec3& q, const OccupancyQuery& occ);
  // Calls f(cx, cy) for every column the body disc at p_w touches (radius max(clearance_m, 0);
  // its own column always); stops early when f returns false, and returns false then.
  template <class F>
  bool forEachBodyColumn(const Vec3& p_w, F&& f) const;

  SeenFloorConfig cfg_;
  double slope_ = 0.0;     // tan(-min_elevation)
  double slope_up_ = 0.0;  // tan(max_elevation)
  // Per map column of the pose's square (index floor(x / resolution)), this pose's answers:
  // the highest occupied cell at or below the sensor's and the lowest above it (INT_MIN /
  // INT_MAX: none); valid when generation matches (no clearing per pose).
  struct ColumnMemo {
    int below = 0, above = 0;
    std::uint32_t generation = 0;
  };
  // Scratch of the occluded sweep, one per thread (each sweeps its share of the azimuth rays;
  // the shares are merged by max / min / or, which do not depend on the order): per column of
  // the pose's square, the claim and whether an ended ray crossed it; the map column answers.
  struct SweepScratch {
    std::vector<float> claim;      // the span's floor
    std::vector<float> claim_top;  // the span's top (where the map lowers the highest beam)
    std::vector<std::uint8_t> shadow;
    std::vector<ColumnMemo> memo;
    std::uint32_t generation = 0;
    int lowest_below = 0;  // the lowest of the asked columns' highest occupied cells under the sensor
  };
  std::vector<SweepScratch> scratch_;
  [[nodiscard]] std::size_t scratchBytes() const;
  std::unordered_map<std::int64_t, Tile> tiles_;
  std::deque<std::pair<TimeNs, Vec3>> pending_;  // poses of addPose waiting for sweep_delay_s
  // Last tile looked up (queries come in runs along a trajectory).
  mutable std::int64_t last_key_ = std::numeric_limits<std::int64_t>::min();
  mutable const Tile* last_tile_ = nullptr;
  // Last body-disc query: the touched columns (their range and which of them the disc
  // reaches) and the intersection of their spans. Queries come in runs from the same spot
  // (a box's cells, a segment's samples): the disc's columns are looked up once per run.
  struct DiscKey {
    std::int64_t x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    std::uint64_t mask = 0;
    bool operator==(const DiscKey&) const = default;
  };
  mutable DiscKey last_disc_;
  mutable Span last_disc_span_;
  mutable bool last_disc_valid_ = false;
  // Scratch of allowsBox: per column of an axis, the least squared distance to a lattice point.
  mutable std::vector<double> box_dx2_, box_dy2_;
  void invalidateCaches();
};

}  // namespace slider::core
