// slider_topology: viewpoint/clusters, odom and the map (map/update + map/keyframe into a
// GridReplica) -> topology/graph (full state, transient-local, versioned).
//
// A timer (update_period_s) runs one TopologyCore update (stage topology.update = Topo.) with
// the robot position, the newest VC set (if a new one arrived) and the box of the cells that
// became occupied since the previous update; the graph is published when its version changed.
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "slider/map/grid_replica.h"
#include "slider/node/context.h"
#include "slider/topology/topology_core.h"

namespace slider::topology {

class TopologyNode {
 public:
  explicit TopologyNode(node::Context& ctx) : ctx_(ctx) {
    auto c = ctx.config();
    std::uint32_t rays = static_cast<std::uint32_t>(cfg_.refine_rays);
    std::uint32_t neighbors = static_cast<std::uint32_t>(cfg_.max_neighbors);
    std::uint32_t expansions = static_cast<std::uint32_t>(cfg_.astar_max_expansions);
    std::uint32_t links = static_cast<std::uint32_t>(cfg_.query_max_links);
    auto r = c.section("refine");
    r.get("rays", rays, {4u, 4096u});
    r.get("range_m", cfg_.refine_range_m, {0.01, 20.0}, "m");
    r.get("step_m", cfg_.refine_step_m, {0.01, 1.0}, "m");
    auto n = c.section("nodes");
    n.get("merge_radius_m", cfg_.merge_radius_m, {0.0, 20.0}, "m");
    n.get("odom_spacing_m", cfg_.odom_spacing_m, {0.01, 100.0}, "m");
    n.get("min_height_m", cfg_.min_height_m, {-1000.0, 1000.0}, "m");
    n.get("max_height_m", cfg_.max_height_m, {-1000.0, 1000.0}, "m");
    auto e = c.section("edges");
    e.get("connect_radius_m", cfg_.connect_radius_m, {0.01, 100.0}, "m");
    e.get("max_neighbors", neighbors, {1u, 256u});
    e.get("k_rate", cfg_.k_rate, {1.0, 10.0});
    e.get("max_edge_length_m", cfg_.max_edge_length_m, {0.01, 100.0}, "m");
    e.get("astar_step_m", cfg_.astar_step_m, {0.01, 2.0}, "m");
    e.get("astar_box_margin_m", cfg_.astar_box_margin_m, {0.0, 50.0}, "m");
    e.get("astar_max_expansions", expansions, {1u, 10'000'000u});
    e.get("skip_if_connected", cfg_.skip_if_connected);
    auto q = c.section("query");
    q.get("radius_m", cfg_.query_radius_m, {0.01, 100.0}, "m");
    q.get("max_links", links, {1u, 256u});
    c.get("update_period_s", update_period_s_, {0.01, 60.0}, "s");
    cfg_.refine_rays = rays;
    cfg_.max_neighbors = neighbors;
    cfg_.astar_max_expansions = expansions;
    cfg_.query_max_links = links;
    cfg_.validate();
    core_.emplace(cfg_);

    out_ = &ctx.advertise<msg::topics::TopologyGraph>();
    ctx.subscribe<msg::topics::MapUpdates>([this](core::MapUpdate&& u) { onMap(u); });
    // map/keyframe by stamp (applyKeyframe): a restarted sliding_map numbers map/update from 1
    // again, which applyUpdate() would ignore as stale until it passed the old numbering.
    ctx.subscribe<msg::topics::MapKeyframe>([this](core::MapUpdate&& u) { onMap(u, true); });
    ctx.subscribe<msg::topics::Odom>([this](core::Odometry&& o) {
      robot_ = o.pose_w.position;
      stamp_ = o.stamp_ns;
      have_robot_ = true;
    });
    ctx.subscribe<msg::topics::ViewpointClusters>([this](core::ViewpointClusterSet&& s) {
      clusters_ = std::move(s);
      new_clusters_ = true;
    });
    ctx.every(update_period_s_, [this](node::TimeNs now) { step(now); });
  }

 private:
  void onMap(const core::MapUpdate& u, bool state_topic = false) {
    const auto r = [&] {
      auto t = ctx_.stats().time("topology.map_apply");   // the replica's update (inflation included)
      return state_topic ? replica_.applyKeyframe(u) : replica_.applyUpdate(u);
    }();
    if (!r.ok()) {
      ctx_.stats().add(std::string("map.") + map::toString(r.status));
      return;
    }
    if (u.keyframe) {
      full_recheck_ = true;  // everything in the window may have changed
      return;
    }
    for (std::size_t i = 0; i + 2 < u.occupied_added.size(); i += 3) {
      const core::Vec3 p = (core::Vec3(u.occupied_added[i], u.occupied_added[i + 1], u.occupied_added[i + 2]).array() + 0.5) *
                           u.resolution_m;
      changed_.extend(p);
    }
    inflation_m_ = u.inflation_radius_m;
  }

  void step(node::TimeNs now) {
    if (!have_robot_ && !new_clusters_) return;
    TopologyInput in;
    in.robot_w = have_robot_ ? robot_ : core::Vec3::Constant(std::nan(""));
    in.clusters = new_clusters_ ? &clusters_ : nullptr;
    if (!full_recheck_) {
      core::Aabb box = changed_;
      if (!box.empty()) {
        box.min -= core::Vec3::Constant(inflation_m_);
        box.max += core::Vec3::Constant(inflation_m_);
      }
      in.map_changed_w = box;  // empty: no new obstacle, no edge re-check
    }
    TopologyStats st;
    {
      auto t = ctx_.stats().time("topology.update");
      st = core_->update(in, replica_);
    }
    new_clusters_ = false;
    full_recheck_ = false;
    changed_ = core::Aabb{};
    auto& s = ctx_.stats();
    s.add("topology.dropped_invalid", st.dropped_invalid);
    s.add("topology.rejected_in_collision", st.rejected_in_collision);
    s.add("topology.nodes_added", st.nodes_added);
    s.add("topology.nodes_removed", st.nodes_removed);
    s.add("topology.edges_added", st.edges_added);
    s.add("topology.edges_pruned", st.edges_pruned);
    s.add("topology.edges_repaired", st.edges_repaired);
    s.set("topology.total_nodes", st.total_nodes);
    s.set("topology.total_edges", st.total_edges);
    if (core_->version() != published_version_ || published_version_ == 0) {
      out_->write(core_->graph(have_robot_ ? stamp_ : now));
      published_version_ = core_->version();
    }
  }

  node::Context& ctx_;
  TopologyConfig cfg_;
  std::optional<TopologyCore> core_;
  map::GridReplica replica_;
  dds::Writer<msg::topics::TopologyGraph>* out_ = nullptr;
  core::ViewpointClusterSet clusters_;
  bool new_clusters_ = false;
  core::Vec3 robot_ = core::Vec3::Zero();
  core::TimeNs stamp_ = 0;
  bool have_robot_ = false;
  core::Aabb changed_;
  bool full_recheck_ = true;
  double inflation_m_ = 0.0;
  double update_period_s_ = 0.2;
  std::uint64_t published_version_ = 0;
};

}  // namespace slider::topology

int main(int argc, char** argv) { return slider::node::run<slider::topology::TopologyNode>(argc, argv, "topology"); }
