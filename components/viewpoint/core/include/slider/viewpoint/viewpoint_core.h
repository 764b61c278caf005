#pragma once
// Viewpoint core: keeps its own copy of the live frontier clusters (FC), their best viewpoints
// and the viewpoint clusters (VC), updated incrementally per paper Sec. IV-C:
//   1. apply the FC delta; generate viewpoints for every added / changed FC;
//   2. reset VCs that hold removed or changed FC ids, and VCs centred within r_nbr of the robot;
//   3. the robot position seeds the first new VC as a virtual viewpoint;
//   4. extend the remaining (old) VCs with the pending viewpoints (within r_vc of the centre and
//      mutually visible), first fit in VC creation order;
//   5. cluster what is left into new VCs (robot VC first, then new VCs in creation order, else
//      a new VC seeded at the viewpoint);
//   6. inter-cluster costs are computed only for pairs that involve a new VC.
// Pending viewpoints are always processed in FC-id order, so the result is deterministic.
// A VC's centre is its seed (the robot position for the robot VC, else its first viewpoint);
// every member lies within r_vc of it. Each FC takes part with its best viewpoint.
// ClusteringMode::kRecluster instead regenerates the viewpoints of every live FC in the map
// window and re-clusters everything from scratch at every update (Star-Searcher style).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

#include "slider/core/frontier.h"
#include "slider/core/occupancy_query.h"
#include "slider/core/viewpoint.h"
#include "slider/viewpoint/viewpoint_config.h"
#include "slider/viewpoint/viewpoint_generator.h"

namespace slider::viewpoint {

// Travel cost from one VC centre to another (may be asymmetric). Default: Euclidean distance.
using ClusterCostFn = std::function<double(const core::Vec3& from_w, const core::Vec3& to_w)>;

struct ViewpointUpdateStats {
  // input
  std::size_t clusters_added = 0;       // new FC ids
  std::size_t clusters_changed = 0;     // known FC ids with new content
  std::size_t clusters_removed = 0;     // removed (or dropped by a full-state delta)
  std::size_t dropped_invalid = 0;      // corrupt FCs dropped (NaN, empty, bad sizes)
  std::size_t duplicate_ids = 0;        // an id given twice in one delta (the last one wins)
  std::size_t unknown_removed = 0;      // removal of an id that was not live
  bool robot_position_valid = true;     // false: NaN robot position, nothing reset by distance
  // viewpoint generation
  std::size_t clusters_evaluated = 0;   // FCs whose viewpoints were (re)generated
  std::size_t viewpoints_generated = 0; // valid viewpoints kept
  std::size_t clusters_without_viewpoint = 0;  // evaluated FCs with no valid viewpoint
  GenerationStats generation;
  // clustering
  std::size_t vcs_reset = 0;            // VCs dissolved (invalid / changed FC, near robot, or all)
  std::size_t vcs_reset_near_robot = 0;
  std::size_t vcs_extended = 0;         // old VCs that took at least one new viewpoint
  std::size_t vcs_created = 0;          // new VCs (the robot VC counts when it holds an FC)
  std::size_t viewpoints_clustered = 0; // viewpoints placed in this update
  std::size_t visibility_checks = 0;    // lineFree calls of the clustering step
  std::size_t cost_evaluations = 0;     // calls of the cost function
  // state after the update
  std::size_t live_clusters = 0;        // FCs held
  std::size_t unreachable_clusters = 0; // FCs held with no valid viewpoint (in no VC)
  std::size_t total_vcs = 0;
};

class ViewpointCore {
 public:
  explicit ViewpointCore(ViewpointConfig cfg, ClusterCostFn cost = {});  // validates cfg

  // Applies one FC delta with the robot at `robot_w` (may be NaN: no distance reset).
  ViewpointUpdateStats update(const core::FrontierClusterDelta& delta, const core::Vec3& robot_w,
                              const core::OccupancyQuery& map);

  // Full state for viewpoint/clusters, VCs sorted by id (VCs without FC are omitted).
  [[nodiscard]] core::ViewpointClusterSet clusterSet(core::TimeNs stamp_ns) const;

  // Cost from VC `from` to VC `to` (nullopt for unknown ids).
  [[nodiscard]] std::optional<double> clusterCost(std::uint32_t from, std::uint32_t to) const;
  // The VC seeded by the robot position in the last update (it may hold no FC).
  [[nodiscard]] std::optional<std::uint32_t> robotClusterId() const { return robot_vc_; }
  // The best few viewpoints of a live FC, best first (empty if none / unknown id).
  [[nodiscard]] const std::vector<core::Viewpoint>& viewpointsOf(std::uint32_t fc_id) const;
  // FC ids held without any valid viewpoint, ascending.
  [[nodiscard]] std::vector<std::uint32_t> unreachableClusters() const;
  [[nodiscard]] std::size_t liveClusters() const { return fcs_.size(); }
  [[nodiscard]] std::uint64_t version() const { return version_; }
  [[nodiscard]] const ViewpointConfig& config() const { return cfg_; }

 private:
  struct FcState {
    core::FrontierCluster fc;
    std::vector<core::Viewpoint> viewpoints;  // best first
  };
  struct Vc {
    std::uint32_t id = 0;
    core::Vec3 center_w = core::Vec3::Zero();
    bool robot_seeded = false;
    std::vector<std::uint32_t> fc_ids;
    std::vector<core::Viewpoint> viewpoints;  // best viewpoint per FC, same order
    std::size_t slot = 0;                     // row/column in the cost matrix
  };
  using CellKey = std::int64_t;

  // Generates the viewpoints of every listed FC (on cfg.threads threads) and counts them.
  void generateFor(const std::vector<FcState*>& fcs, const core::OccupancyQuery& map, ViewpointUpdateStats& stats);
  void dissolve(std::uint32_t vc_id, std::vector<std::uint32_t>& pending);
  bool canJoin(const Vc& vc, const core::Viewpoint& vp, const core::OccupancyQuery& map, ViewpointUpdateStats& stats) const;
  void join(Vc& vc, std::uint32_t fc_id, const core::Viewpoint& vp);
  Vc& createVc(const core::Vec3& seed_w, bool robot_seeded);
  [[nodiscard]] CellKey cellOf(const core::Vec3& p) const;
  [[nodiscard]] std::vector<std::uint32_t> candidateVcs(const core::Vec3& p) const;  // ascending id
  void updateCosts(const std::vector<std::uint32_t>& new_vcs, ViewpointUpdateStats& stats);
  [[nodiscard]] double cost(const core::Vec3& a, const core::Vec3& b) const;

  ViewpointConfig cfg_;
  ClusterCostFn cost_fn_;
  std::map<std::uint32_t, FcState> fcs_;            // live FCs by id
  std::map<std::uint32_t, Vc> vcs_;                 // by id = creation order
  std::unordered_map<std::uint32_t, std::uint32_t> fc_to_vc_;
  std::unordered_map<CellKey, std::vector<std::uint32_t>> vc_grid_;  // VC centres hashed by r_vc cells
  std::optional<std::uint32_t> robot_vc_;
  std::uint32_t next_vc_id_ = 1;
  std::uint64_t version_ = 0;
  std::uint64_t frontier_version_ = 0;
  // Dense cost matrix over slots (float keeps it small); free slots are recycled.
  std::vector<float> costs_;
  std::size_t cost_dim_ = 0;
  std::vector<std::size_t> free_slots_;
  std::size_t next_slot_ = 0;
};

}  // namespace slider::viewpoint
