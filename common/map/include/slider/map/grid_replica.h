#pragma once
// GridReplica: an identical copy of the sliding_map grid, rebuilt from map/update samples
// (core::MapUpdate). Implements core::OccupancyQuery for the planning-side cores.
//
// Protocol (what sliding_map emits, what applyUpdate expects):
//   * every update carries seq (incremented by one per update, keyframes included), the
//     window (resolution, odd size, centre) and the inflation radius;
//   * keyframe: occupied_added is the full occupied set; the replica takes it (sliding to its
//     window and changing only the cells that differ, which ends where a reset would);
//   * delta: applied in this order: (1) slide the window to window_center_i (cells that leave
//     are cleared), (2) clear occupied_removed, (3) set occupied_added. All indices are global
//     and must lie inside the new window.
//   * a delta whose seq is not last_seq + 1, or a delta before any keyframe, returns
//     kNeedsKeyframe and the replica stops applying deltas (synced() == false) until the next
//     keyframe; the last good state stays queryable.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slider/core/map_update.h"
#include "slider/core/occupancy_query.h"
#include "slider/map/occupancy_grid.h"

namespace slider::map {

enum class UpdateStatus : std::uint8_t {
  kOk = 0,             // applied
  kNeedsKeyframe = 1,  // delta with a gap / before the first keyframe: not applied, wait for a keyframe
  kStale = 2,          // seq not newer than the last applied one: ignored
  kInvalid = 3,        // malformed (NaN, even size, array length % 3, index outside window, ...): ignored
};
const char* toString(UpdateStatus s);

struct ApplyResult {
  UpdateStatus status = UpdateStatus::kOk;
  std::string reason;          // why, when not kOk
  std::size_t cells_added = 0;    // cells whose state actually changed
  std::size_t cells_removed = 0;
  bool slid = false;
  [[nodiscard]] bool ok() const { return status == UpdateStatus::kOk; }
};

// Checks an update on its own (no sequence logic). Empty string when well formed.
std::string validateMapUpdate(const core::MapUpdate& u);

// What a replica keeps: the occupied cells and the inflated layer, or the occupied cells only
// (for a consumer that never asks about inflation: the frontier detector raycasts raw
// occupancy; counting the inflation kernel around every added and removed cell was 15 % of
// its process's CPU in the garage). An inflated query on an occupancy-only replica throws
// std::logic_error: it would otherwise answer with the bare occupancy.
enum class ReplicaLayers : std::uint8_t { kOccupancyAndInflation, kOccupancyOnly };

class GridReplica final : public core::OccupancyQuery {
 public:
  explicit GridReplica(ReplicaLayers layers = ReplicaLayers::kOccupancyAndInflation) : layers_(layers) {}

  ApplyResult applyUpdate(const core::MapUpdate& u);
  // A keyframe from ANOTHER numbering (the transient-local map/keyframe topic: the DDS writer
  // stamps its own per-topic seq). Resets to it and accepts as its successor the first delta
  // whose stamp is newer than the keyframe's (that delta's seq becomes the reference). A delta
  // lost right after it goes unnoticed until the next in-sequence keyframe on map/update.
  ApplyResult applyKeyframe(const core::MapUpdate& keyframe);

  // True after a keyframe and while every delta since then arrived in order.
  [[nodiscard]] bool synced() const { return synced_; }
  // True once any keyframe was applied (queries answer from the last good state).
  [[nodiscard]] bool hasMap() const { return grid_.has_value(); }
  [[nodiscard]] std::uint32_t lastSeq() const { return last_seq_; }
  [[nodiscard]] core::TimeNs lastStamp() const { return last_stamp_ns_; }

  // core::OccupancyQuery. Before the first keyframe everything is unknown (free), the window
  // is empty and resolution() is 0.1 (the MapUpdate default).
  [[nodiscard]] double resolution() const override;
  [[nodiscard]] bool inWindow(const Vec3& p_w) const override;
  [[nodiscard]] bool isOccupied(const Vec3& p_w) const override;
  [[nodiscard]] bool isInflated(const Vec3& p_w) const override;
  [[nodiscard]] bool lineFree(const Vec3& a_w, const Vec3& b_w, bool inflated) const override;
  [[nodiscard]] Aabb windowBounds() const override;
  // The cells of the interface's lattice (BoxLattice at the resolution), a column's z run at a time.
  [[nodiscard]] bool boxFree(const Aabb& b) const override;
  [[nodiscard]] std::optional<int> firstOccupiedInColumn(double x_w, double y_w, int k_from, int k_to) const override;

  // Index-level queries.
  [[nodiscard]] bool isOccupied(const Vec3i& idx_g) const { return grid_ && grid_->occupiedAt(idx_g); }
  [[nodiscard]] bool isInflated(const Vec3i& idx_g) const;
  [[nodiscard]] std::optional<RayHit> raycast(const Vec3& origin_w, const Vec3& dir_w, double max_range_m,
                                              bool inflated = false) const;
  [[nodiscard]] std::vector<Vec3i> occupiedIn(const Aabb& box_w) const;
  template <class Fn>
  void forEachOccupiedIn(const Aabb& box_w, Fn&& fn) const {
    if (grid_) grid_->forEachOccupiedIn(box_w, std::forward<Fn>(fn));
  }
  [[nodiscard]] std::vector<Vec3i> occupiedCells() const;
  [[nodiscard]] std::size_t occupiedCount() const { return grid_ ? grid_->occupiedCount() : 0; }
  [[nodiscard]] GridMemory memoryBytes() const { return grid_ ? grid_->memoryBytes() : GridMemory{}; }
  // The grid itself (nullptr before the first keyframe).
  [[nodiscard]] const OccupancyGrid* grid() const { return grid_ ? &*grid_ : nullptr; }

 private:
  void requireInflation(const char* query) const;

  ReplicaLayers layers_;
  double inflation_radius_m_ = 0.0;  // the map's (what its updates carry), kept or not
  std::optional<OccupancyGrid> grid_;
  bool synced_ = false;
  bool anchored_by_stamp_ = false;  // after applyKeyframe(): successor found by stamp
  std::uint32_t last_seq_ = 0;
  core::TimeNs last_stamp_ns_ = 0;
};

}  // namespace slider::map
