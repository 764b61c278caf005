// slider_viewpoint: frontier/clusters (+ frontier/clusters_state for catch-up), odom and the
// map (map/update + map/keyframe into a GridReplica) -> viewpoint/clusters (full state,
// transient-local, versioned).
//
// Every FC delta runs one ViewpointCore update (stage viewpoint.update = Can.). Between deltas,
// a timer re-runs the update with an empty delta once the robot has moved `min_move_m`, so the
// VCs near the robot are reset and the robot VC follows the robot.
#include <cmath>
#include <string>
#include <utility>

#include "slider/map/grid_replica.h"
#include "slider/node/context.h"
#include "slider/viewpoint/viewpoint_core.h"

namespace slider::viewpoint {

class ViewpointNode {
 public:
  explicit ViewpointNode(node::Context& ctx) : ctx_(ctx) {
    auto c = ctx.config();
    auto cam = c.section("camera");
    cam.get("range_m", cfg_.camera_range_m, {0.1, 50.0}, "m");
    cam.get("fov_min_deg", cfg_.fov_min_deg, {-90.0, 90.0}, "deg");
    cam.get("fov_max_deg", cfg_.fov_max_deg, {-90.0, 90.0}, "deg");
    cam.get("require_facing", cfg_.require_facing);
    auto tpl = c.section("template");
    tpl.get("distances_m", cfg_.distances_m);
    tpl.get("azimuth_offsets_deg", cfg_.azimuth_offsets_deg);
    tpl.get("height_offsets_m", cfg_.height_offsets_m);
    tpl.get("min_height_m", cfg_.min_height_m, {-1000.0, 1000.0}, "m");
    tpl.get("max_height_m", cfg_.max_height_m, {-1000.0, 1000.0}, "m");
    std::uint32_t samples = static_cast<std::uint32_t>(cfg_.max_gain_samples);
    std::uint32_t per_cluster = static_cast<std::uint32_t>(cfg_.viewpoints_per_cluster);
    tpl.get("max_gain_samples", samples, {1u, 1'000'000u}, "voxels");
    tpl.get("min_gain", cfg_.min_gain, {1u, 1'000'000u}, "voxels");
    tpl.get("viewpoints_per_cluster", per_cluster, {1u, 64u});
    cfg_.max_gain_samples = samples;
    cfg_.viewpoints_per_cluster = per_cluster;
    auto cl = c.section("clustering");
    std::string mode = "incremental";
    cl.getChoice("mode", mode, {"incremental", "recluster"});
    cfg_.mode = mode == "recluster" ? ClusteringMode::kRecluster : ClusteringMode::kIncremental;
    cl.get("r_vc_m", cfg_.r_vc_m, {0.1, 100.0}, "m");
    cl.get("r_nbr_m", cfg_.r_nbr_m, {0.0, 100.0}, "m");
    cl.get("mutual_visibility", cfg_.mutual_visibility);
    c.get("threads", cfg_.threads, {1, 8});  // the node's map is a GridReplica: const queries from several threads
    c.get("update_period_s", update_period_s_, {0.01, 60.0}, "s");
    c.get("min_move_m", min_move_m_, {0.0, 100.0}, "m");
    cfg_.validate();
    core_.emplace(cfg_);

    out_ = &ctx.advertise<msg::topics::ViewpointClusters>();
    ctx.subscribe<msg::topics::MapUpdates>([this](core::MapUpdate&& u) { onMap(u); });
    // map/keyframe by stamp (applyKeyframe): a restarted sliding_map numbers map/update from 1
    // again, which applyUpdate() would ignore as stale until it passed the old numbering.
    ctx.subscribe<msg::topics::MapKeyframe>([this](core::MapUpdate&& u) { onMap(u, true); });
    ctx.subscribe<msg::topics::Odom>([this](core::Odometry&& o) {
      robot_ = o.pose_w.position;
      have_robot_ = true;
      last_odom_stamp_ = o.stamp_ns;
    });
    ctx.subscribe<msg::topics::FrontierClusters>([this](core::FrontierClusterDelta&& d) { onDelta(d); });
    ctx.subscribe<msg::topics::FrontierClustersState>([this](core::FrontierClusterDelta&& d) {
      d.full_state = true;  // the state topic always carries every live cluster
      onDelta(d);
    });
    ctx.every(update_period_s_, [this](node::TimeNs) {
      if (!have_robot_ || !std::isfinite(updated_at_.x()) || (robot_ - updated_at_).norm() < min_move_m_) return;
      core::FrontierClusterDelta empty;
      empty.stamp_ns = last_odom_stamp_;
      empty.version = last_version_;
      onDelta(empty);
    });
  }

 private:
  void onMap(const core::MapUpdate& u, bool state_topic = false) {
    const auto r = [&] {
      auto t = ctx_.stats().time("viewpoint.map_apply");   // the replica's update (inflation included)
      return state_topic ? replica_.applyKeyframe(u) : replica_.applyUpdate(u);
    }();
    if (!r.ok()) ctx_.stats().add(std::string("map.") + map::toString(r.status));
  }

  void onDelta(const core::FrontierClusterDelta& d) {
    const core::Vec3 robot = have_robot_ ? robot_ : core::Vec3::Constant(std::nan(""));
    ViewpointUpdateStats st;
    {
      auto t = ctx_.stats().time("viewpoint.update");
      st = core_->update(d, robot, replica_);
    }
    last_version_ = d.version;
    updated_at_ = robot;
    auto& s = ctx_.stats();
    s.add("viewpoint.dropped_invalid_clusters", st.dropped_invalid);
    s.add("viewpoint.duplicate_ids", st.duplicate_ids);
    s.add("viewpoint.unknown_removed", st.unknown_removed);
    s.add("viewpoint.viewpoints_generated", st.viewpoints_generated);
    s.add("viewpoint.vcs_reset", st.vcs_reset);
    s.add("viewpoint.vcs_extended", st.vcs_extended);
    s.add("viewpoint.vcs_created", st.vcs_created);
    if (!st.robot_position_valid) s.add("viewpoint.no_robot_position");
    s.set("viewpoint.live_clusters", st.live_clusters);
    s.set("viewpoint.unreachable_clusters", st.unreachable_clusters);
    s.set("viewpoint.total_vcs", st.total_vcs);
    out_->write(core_->clusterSet(d.stamp_ns));
  }

  node::Context& ctx_;
  ViewpointConfig cfg_;
  std::optional<ViewpointCore> core_;
  map::GridReplica replica_;
  dds::Writer<msg::topics::ViewpointClusters>* out_ = nullptr;
  core::Vec3 robot_ = core::Vec3::Zero();
  bool have_robot_ = false;
  core::TimeNs last_odom_stamp_ = 0;
  core::Vec3 updated_at_ = core::Vec3::Constant(std::nan(""));
  std::uint64_t last_version_ = 0;
  double update_period_s_ = 0.5;
  double min_move_m_ = 1.0;
};

}  // namespace slider::viewpoint

int main(int argc, char** argv) { return slider::node::run<slider::viewpoint::ViewpointNode>(argc, argv, "viewpoint"); }
