#pragma once
// SlidingMap: the robot-centred ring-buffer occupancy grid of ROG-Map (paper Sec. IV-A,
// M_rc^vox) plus the local point store T_lidar. Two states (occupied / unknown), hit
// counting, optional miss counting by raycasting, inflation by the robot radius. The grid
// itself is slider::map::OccupancyGrid, the same class every GridReplica holds; takeUpdate()
// emits the core::MapUpdate that makes a replica identical (see grid_replica.h for the
// protocol).
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "slider/core/map_update.h"
#include "slider/core/sensor.h"
#include "slider/map/occupancy_grid.h"
#include "slider/sliding_map/point_store.h"

namespace slider::sliding_map {

using core::Vec3;
using core::Vec3i;

struct SlidingMapConfig {
  double resolution_m = 0.1;            // cell edge (m), (0, 1]
  Vec3 window_size_m = Vec3(30, 30, 8); // window edge per axis (m), >= resolution; rounded to an odd
                                        // cell count 2*round(size/(2*res))+1 (30 m -> 301 cells)
  double inflation_radius_m = 0.4;      // robot radius 0.3 + one cell (m), [0, 2.4] and <= 25 cells
  double slide_threshold_m = 1.0;       // re-centre when the robot is farther than this from the
                                        // window centre (m), (0, half the smallest window edge]
  int hits_to_occupy = 2;               // scans that must hit a cell before it is occupied, [1, 15]
  int misses_to_clear = 0;              // 0: no raycasting, cells leave only by sliding (default;
                                        // see README for the measured cost). > 0: a cell hit to
                                        // saturation is cleared after this many scans whose rays
                                        // pass through it, [0, 16]
  double min_range_m = 0.2;             // points closer to the sensor are dropped (m), [0, max_range_m)
  double max_range_m = 13.0;            // points farther are dropped (m), (0, 200]; the scan's own
                                        // max_range_m applies too when > 0
  bool point_store_enabled = true;      // keep the downsampled local point store
  // Keep the store's points when the window slides away (EPIC-like global point store: grows
  // with the flight; the grid still slides). Default false: T_lidar is pruned to the window.
  bool point_store_global = false;
  PointStoreConfig point_store;         // see point_store.h
  void validate() const;                // throws std::invalid_argument naming the field
  [[nodiscard]] Vec3i windowCells() const;
};

struct ScanInsertStats {
  bool rejected = false;          // sensor pose not finite: nothing inserted
  std::string reason;             // why rejected
  std::size_t points_in = 0;
  std::size_t points_used = 0;    // hit a cell inside the window
  std::size_t dropped_nan = 0;
  std::size_t dropped_too_close = 0;
  std::size_t dropped_out_of_range = 0;
  std::size_t dropped_out_of_window = 0;
  std::size_t cells_hit = 0;      // distinct cells hit by this scan
  std::size_t cells_missed = 0;   // distinct cells passed by rays (miss counting only)
  std::size_t cells_occupied = 0; // cells that became occupied
  std::size_t cells_cleared = 0;  // cells cleared by misses
  std::size_t points_stored = 0;  // added to the point store
  bool slid = false;
};

struct SlideStats {
  bool slid = false;
  std::size_t cells_cleared = 0;   // occupied cells that left the window
  std::size_t points_removed = 0;  // from the point store
};

struct SlidingMapMemory {
  std::size_t occupancy_bytes = 0;   // occupied bit field
  std::size_t inflation_bytes = 0;   // inflation counts
  std::size_t counters_bytes = 0;    // hit/miss counters
  std::size_t changes_bytes = 0;     // change set pending for the next update
  PointStoreMemory point_store;
  [[nodiscard]] std::size_t gridTotal() const { return occupancy_bytes + inflation_bytes + counters_bytes + changes_bytes; }
  [[nodiscard]] std::size_t total() const { return gridTotal() + point_store.total(); }
};

class SlidingMap {
 public:
  explicit SlidingMap(const SlidingMapConfig& config);  // validates; throws std::invalid_argument

  // Re-centres the window on p when p is farther than slide_threshold_m from the centre (the
  // first call always centres). Non-finite p: ignored.
  SlideStats updatePosition(const Vec3& p_w);
  // Slides to the sensor position, then counts hits (and misses) of the scan's points.
  ScanInsertStats insertScan(const core::LidarScan& scan);
  // The cells whose state changed since the previous update plus the window, or the full
  // occupied set (keyframe). Increments seq; the change set starts empty again.
  core::MapUpdate takeUpdate(core::TimeNs stamp_ns, bool keyframe);

  [[nodiscard]] const map::OccupancyGrid& grid() const { return grid_; }
  [[nodiscard]] const map::SlidingIndex& index() const { return grid_.index(); }
  [[nodiscard]] const LocalPointStore& pointStore() const { return store_; }
  [[nodiscard]] const SlidingMapConfig& config() const { return config_; }
  [[nodiscard]] std::size_t pendingChanges() const { return changes_.size(); }
  [[nodiscard]] std::uint32_t nextSeq() const { return seq_; }
  [[nodiscard]] SlidingMapMemory memoryBytes() const;

 private:
  static constexpr std::uint8_t kHitFlag = 0x80;
  static constexpr std::uint8_t kMissFlag = 0x40;
  static constexpr std::uint8_t kStoredFlag = 0x20;  // the point store holds a point of this cell
  static constexpr std::uint8_t kCountMask = 0x1F;

  void noteChange(const Vec3i& idx_g, bool was_occupied);
  SlideStats slideTo(const Vec3i& center_g);

  SlidingMapConfig config_;
  map::OccupancyGrid grid_;
  std::vector<std::uint8_t> counters_;          // per slot: count | hit/miss flag of this scan
  std::uint8_t count_cap_ = 0;
  std::unordered_map<std::uint64_t, bool> changes_;  // packed idx_g -> occupied at the last update
  std::vector<std::uint32_t> touched_;          // slots flagged by the current scan
  std::vector<Vec3f> store_batch_;
  LocalPointStore store_;
  bool store_filter_ = false;                   // leaf == resolution: kStoredFlag pre-filter
  std::uint32_t seq_ = 0;
  bool positioned_ = false;
};

}  // namespace slider::sliding_map
