#pragma once
// History-aware frontier detection and clustering (SLIDER paper Sec. IV-B, Algorithm 1).
//
// Per LiDAR scan:
//   1  P_upd, S_old = ObtainUpdatedPoints(P_k, M_obs)          voxelise, skip well-observed voxels
//   2  P_rem = UpdateObservationbyCur(P_upd, M_obs)            FoV + range at the current pose
//   3-8 for pt in P_rem: SearchLocalHistory / UpdateObservationbyHis / MarkPtFrontier
//   9  P_frt, B_upd = ObtainUpdateFrontier(P_rem, M_obs, S_old)
//   10 P_box = ResetOldFrtCluster(B_upd, L_clu)
//   11 P_old = ReCheckObservation(P_box, M_obs, M_hist, T_hist)
//   12 ClusterFrt(P_frt + P_old, L_clu)                         normal-aware region growing
// Two tiers: LiDAR-good but camera-poor voxels are camera frontiers, the rest LiDAR frontiers.
//
// The core is DDS-free and clock-free; occlusion raycasts go through core::OccupancyQuery
// (the replica of the sliding grid in the node, a test grid in unit tests).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

#include "slider/core/frontier.h"
#include "slider/core/occupancy_query.h"
#include "slider/core/sensor.h"
#include "slider/frontier/frontier_config.h"
#include "slider/frontier/observation_map.h"
#include "slider/frontier/pose_history.h"
#include "slider/frontier/sensor_model.h"

namespace slider::frontier {

// Counts per stage of one processScan() call.
struct FrontierStats {
  std::size_t input_points = 0;
  std::size_t dropped_nonfinite = 0;       // NaN/inf coordinates
  std::size_t dropped_out_of_range = 0;    // farther than max_range_m from the sensor
  std::size_t dropped_out_of_window = 0;   // outside the grid window
  std::size_t scan_voxels = 0;             // distinct 0.2 m voxels of the scan
  std::size_t skipped_well_observed = 0;   // scan voxels already good for LiDAR and camera
  std::size_t updated_voxels = 0;          // |P_upd|
  std::size_t old_voxels = 0;              // |S_old| (in M_obs before, not yet sufficient)
  std::size_t remaining_after_current = 0; // |P_rem|
  std::size_t history_candidates = 0;      // history poses examined (FoV/range)
  std::size_t history_raycasts = 0;        // occlusion raycasts against history poses
  std::size_t inferred_by_history = 0;     // P_rem voxels made (partly) good by a history pose
  std::size_t marked_frontier = 0;         // P_rem voxels left insufficient (MarkPtFrontier)
  std::size_t new_frontiers = 0;           // |P_frt| before ReCheck
  std::size_t resolved_frontiers = 0;      // clustered voxels that became good / changed tier
  std::size_t reset_clusters = 0;
  std::size_t grown_in_place = 0;          // new voxels attached to an existing cluster
  std::size_t box_voxels = 0;              // |P_box|
  std::size_t nearby_rechecked = 0;        // voxels of nearby clusters re-checked in place
  std::size_t nearby_resolved = 0;         // ... of which changed state
  std::size_t nearby_out_of_view = 0;      // ... not in the camera's range / FoV / facing limit
  std::size_t nearby_not_in_grid = 0;      // ... in view, but the map holds no surface there
  std::size_t nearby_occluded = 0;         // ... in view, the map's line to it blocked
  std::size_t nearby_readmitted = 0;       // nearby cluster voxels the window had dropped from M_obs, re-entered
  std::size_t readmitted_by_history = 0;   // ... of which a history pose observed well at once
  std::size_t rechecked_voxels = 0;        // P_box voxels re-evaluated near the robot
  std::size_t recheck_resolved = 0;        // ... of which became good
  std::size_t clustered_voxels = 0;        // voxels given to ClusterFrt
  std::size_t clusters_added = 0;
  std::size_t clusters_removed = 0;
  std::size_t clusters_modified = 0;
  std::size_t pending_voxels = 0;          // frontier voxels in groups below min_cluster_voxels
  std::size_t pruned_voxels = 0;           // M_obs voxels dropped because the window moved
  bool history_appended = false;
  bool rejected = false;                   // the whole scan was refused (bad pose); see reason
  const char* reject_reason = "";
};

struct FrontierMemory {
  std::size_t obs_map_bytes = 0;           // M_obs
  std::size_t hist_tree_bytes = 0;         // T_hist
  std::size_t hist_orientation_bytes = 0;  // M_hist
  std::size_t cluster_queue_bytes = 0;     // L_clu + voxel->cluster index + pending voxels
  [[nodiscard]] std::size_t envTotal() const { return obs_map_bytes + hist_tree_bytes + hist_orientation_bytes; }
  [[nodiscard]] std::size_t total() const { return envTotal() + cluster_queue_bytes; }
};

struct FrontierUpdate {
  core::FrontierClusterDelta delta;   // changes of L_clu caused by this scan
  FrontierStats stats;
};

class FrontierDetector {
 public:
  explicit FrontierDetector(const FrontierConfig& config);  // throws std::invalid_argument

  // Runs Algorithm 1 on one scan. `grid` provides the window bounds and occlusion raycasts.
  // After processing, the body pose of the scan is offered to the history.
  FrontierUpdate processScan(const core::LidarScan& scan, const core::OccupancyQuery& grid);

  // Offers an odometry body pose to the history (T_hist / M_hist) between scans.
  // Returns true when it was appended.
  bool addHistoryPose(const core::Pose& body_pose_w);

  // Every live cluster (full_state = true) for keyframes and late joiners.
  [[nodiscard]] core::FrontierClusterDelta fullState(core::TimeNs stamp_ns) const;
  // Takes over L_clu from a full state (a restarted node's own last frontier/clusters_state):
  // clusters keep their ids, new ids continue after the largest, the version goes on. Only
  // before the first scan (throws std::logic_error after; std::invalid_argument when `state`
  // is not a full state or holds a malformed cluster). M_obs and the history start empty: the
  // voxels of a restored cluster rejoin it when they are observed again.
  void restoreState(const core::FrontierClusterDelta& state);
  // Appends saved history poses (T_hist / M_hist, in their original order) before the first
  // scan (std::logic_error after); returns how many were taken (non-finite ones are skipped).
  std::size_t restoreHistory(const std::vector<core::Pose>& poses);

  [[nodiscard]] FrontierMemory memory() const;
  [[nodiscard]] const FrontierConfig& config() const { return cfg_; }
  [[nodiscard]] const ObservationMap& observationMap() const { return obs_; }
  [[nodiscard]] const PoseHistory& history() const { return hist_; }
  [[nodiscard]] std::size_t clusterCount() const { return clusters_.size(); }
  [[nodiscard]] const core::FrontierCluster* cluster(std::uint32_t id) const;
  [[nodiscard]] std::vector<std::uint32_t> clusterIds() const;
  // Tier of the cluster (or pending group) holding the voxel containing p_w; kNone if none.
  [[nodiscard]] FrontierTier frontierTierAt(const core::Vec3& p_w) const;
  [[nodiscard]] std::uint64_t version() const { return version_; }

 private:
  struct ScanVoxel {           // one voxel of the current scan
    VoxelKey key;
    ObsVoxel* obs;             // its M_obs entry (valid until the next emplace/prune: set after all inserts)
    core::Vec3 center;
    double min_range;          // nearest point of the scan in the voxel (m)
    int count;
  };
  struct FrtVoxel {            // a frontier voxel handed to ClusterFrt
    VoxelKey key;
    core::Vec3 center;
    core::Vec3 normal;
    FrontierTier tier;
  };
  struct Cluster {
    core::FrontierCluster fc;
    std::vector<VoxelKey> keys;
  };
  struct Pending {
    core::Vec3f normal;
    FrontierTier tier;
  };
  struct SensorPoses {
    core::Pose body, lidar, camera;
  };

  // --- Algorithm 1 steps --------------------------------------------------------------
  void ObtainUpdatedPoints(const core::LidarScan& scan, const core::Aabb& window, FrontierStats& st);
  void UpdateObservationbyCur(const SensorPoses& cur, FrontierStats& st);
  bool SearchLocalHistory(const core::Vec3& p_w, const ObsVoxel& v, std::vector<std::uint32_t>& out) const;
  bool UpdateObservationbyHis(const core::Vec3& p_w, ObsVoxel& v, const std::vector<std::uint32_t>& nbr,
                              const core::OccupancyQuery& grid, FrontierStats& st) const;
  static void MarkPtFrontier(ObsVoxel& v);
  core::Aabb ObtainUpdateFrontier(FrontierStats& st);
  void ResetOldFrtCluster(const core::Aabb& b_upd, FrontierStats& st);
  void ReCheckObservation(const SensorPoses& cur, const core::OccupancyQuery& grid, FrontierStats& st);
  void ClusterFrt(FrontierStats& st);
  void GrowClustersInPlace(FrontierStats& st);
  [[nodiscard]] bool nearbyCheckDue(const SensorPoses& cur);
  void ReadmitNearbyClusterVoxels(const SensorPoses& cur, const core::OccupancyQuery& grid, FrontierStats& st);
  void RecheckNearbyClusters(const SensorPoses& cur, const core::OccupancyQuery& grid, FrontierStats& st);
  template <typename F>
  void forEachNearbyCameraVoxel(const core::Vec3& camera_pos_w, F&& f) const;

  // --- helpers ------------------------------------------------------------------------
  [[nodiscard]] SensorPoses posesFromLidar(const core::Pose& lidar_w) const;
  [[nodiscard]] SensorPoses posesFromBody(const core::Pose& body_w) const;
  void estimateNormal(const ScanVoxel& sv, const core::Vec3& sensor_pos, ObsVoxel& v) const;
  void evaluateHistory(VoxelKey key, ObsVoxel& v, const core::OccupancyQuery& grid, FrontierStats& st);
  [[nodiscard]] FrontierTier tierOf(const ObsVoxel& v, const core::Vec3& center) const;
  // Why a voxel re-checked against the current pose did or did not improve.
  enum class RaycastOutcome { kOutOfView, kNotInGrid, kOccluded, kImproved };
  RaycastOutcome evaluateCurrentWithRaycast(const SensorPoses& cur, const core::Vec3& c, ObsVoxel& v,
                                            const core::OccupancyQuery& grid) const;
  [[nodiscard]] bool surfaceInGrid(const core::Vec3& c, const core::OccupancyQuery& grid) const;
  void removeVoxelsFromClusters(FrontierStats& st);
  void eraseCluster(std::uint32_t id, bool to_pending);
  void rebuildClusterSummary(Cluster& c) const;
  std::uint32_t createCluster(const std::vector<const FrtVoxel*>& members, FrontierTier tier);

  FrontierConfig cfg_;
  // Surfaces below this height can never be LiDAR-good from a viewpoint (lowest_view_height_m).
  double lidar_floor_z_m_ = 0.0;
  VoxelGridSpec spec_;
  SensorModel lidar_model_, camera_model_;
  ObservationMap obs_;                                   // M_obs
  PoseHistory hist_;                                     // T_hist + M_hist
  std::map<std::uint32_t, Cluster> clusters_;            // L_clu (ordered by id)
  std::unordered_map<VoxelKey, std::uint32_t> owner_;    // clustered voxel -> cluster id
  std::unordered_map<VoxelKey, Pending> pending_;        // frontier voxels in too-small groups
  std::uint32_t next_cluster_id_ = 1;
  std::uint64_t version_ = 0;
  std::uint32_t seq_ = 0;
  bool processed_scan_ = false;
  std::optional<core::Aabb> last_window_;
  std::optional<core::Pose> last_nearby_check_;

  // Per-scan scratch (kept to avoid reallocations).
  struct ScanCell {
    VoxelKey key;
    std::uint32_t count;
    float min_range;
    double s[3];   // sum of (p - centre)
    double ss[6];  // sum of outer products of (p - centre): xx xy xz yy yz zz
  };
  void growCells(std::size_t cap);
  std::vector<core::Vec3i> offsets_;                     // clustering neighbourhood (voxel offsets)
  std::vector<ScanCell> cells_;                          // open-addressing table of the scan
  std::vector<std::uint32_t> cell_gen_;
  std::uint32_t gen_ = 0;
  std::vector<std::uint32_t> cell_list_;                 // occupied slots in insertion order
  std::vector<ScanVoxel> upd_;                           // P_upd
  std::vector<ScanVoxel> nearby_changed_;                // voxels changed by RecheckNearbyClusters
  bool nearby_due_ = false;                              // the robot moved enough for the nearby re-check
  std::vector<VoxelKey> readmitted_changed_;             // re-admitted voxels the history changed
  std::vector<std::uint8_t> upd_old_;                    // S_old membership per P_upd entry
  std::vector<std::uint8_t> inserted_;                   // per scan cell: new in M_obs (ObtainUpdatedPoints scratch)
  std::vector<std::size_t> rem_;                         // P_rem (indices into upd_)
  std::vector<FrtVoxel> frt_;                            // P_frt (+ P_old)
  std::vector<FrtVoxel> box_;                            // P_box
  std::unordered_map<std::uint32_t, std::vector<VoxelKey>> to_remove_;  // cluster -> resolved voxels
  std::vector<std::uint32_t> changed_ids_, removed_ids_;
  mutable std::vector<std::uint32_t> nbr_scratch_;
  const ScanCell* findCell(VoxelKey key) const;
};

}  // namespace slider::frontier
