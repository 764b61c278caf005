// slider_planner: viewpoint/clusters + topology/graph + map (map/update + map/keyframe into a
// GridReplica) + odom -> planning/trajectory + planning/status.
//
// A timer (replan_period_s) runs one replan: global selection (stage planner.select = Sel.)
// and local planning (stage planner.local). A map update that blocks the trajectory being
// flown triggers an immediate replan. mission/command PAUSE brakes and holds, RESUME goes on,
// RETURN_HOME flies to the first odometry position (kept in home_file across restarts).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "slider/core/occupancy_query.h"
#include "slider/core/seen_floor.h"
#include "slider/map/grid_replica.h"
#include "slider/node/log.h"
#include "slider/node/context.h"
#include "slider/planner/planner.h"
#include "planner_config.h"

namespace slider::planner {

class PlannerNode {
 public:
  explicit PlannerNode(node::Context& ctx) : ctx_(ctx) {
    auto c = ctx.config();
    c.get("replan_period_s", replan_period_s_, {0.01, 10.0}, "s");
    c.get("replan_deviation_m", cfg_.replan_deviation_m, {0.01, 10.0}, "m");
    c.get("max_stuck_replans", cfg_.max_stuck_replans, {1, 1000}, "replans");
    c.get("progress_timeout_s", cfg_.progress_timeout_s, {0.0, 600.0}, "s");
    c.get("progress_min_m", cfg_.progress_min_m, {0.01, 10.0}, "m");
    c.get("fly_through", cfg_.fly_through);
    auto band = c.section("flight_band");
    band.get("min_z_m", band_min_z_, {-1e4, 1e4}, "m");
    band.get("max_z_m", band_max_z_, {-1e4, 1e4}, "m");
    if (!(band_min_z_ < band_max_z_)) {
      throw std::invalid_argument("planner.flight_band: min_z_m (" + std::to_string(band_min_z_) +
                                  ") must be below max_z_m (" + std::to_string(band_max_z_) + ")");
    }
    auto sf = c.section("seen_floor");
    core::SeenFloorConfig sf_cfg;
    sf.get("enabled", sf_cfg.enabled);
    sf.get("column_m", sf_cfg.column_m, {0.05, 5.0}, "m");
    sf.get("range_m", sf_cfg.range_m, {0.1, 100.0}, "m");
    sf.get("min_elevation_deg", sf_cfg.min_elevation_deg, {-89.0, 0.0}, "deg");
    sf.get("max_elevation_deg", sf_cfg.max_elevation_deg, {0.001, 89.0}, "deg");
    sf.get("clearance_m", sf_cfg.clearance_m, {-10.0, 10.0}, "m");
    sf.get("sweep_period_s", sweep_period_s_, {0.0, 10.0}, "s");
    sf.get("sweep_delay_s", sf_cfg.sweep_delay_s, {0.0, 10.0}, "s");
    sf.get("floor_behind_occluders", sf_cfg.floor_behind_occluders);
    sf.get("occluder_margin_m", sf_cfg.occluder_margin_m, {0.0, 5.0}, "m");
    sf.get("floor_at_lowest_surface", sf_cfg.floor_at_lowest_surface);
    sf.get("level_behind_occluders", sf_cfg.level_behind_occluders);
    sf.get("forget_outside_window", forget_outside_window_);
    sf.get("occluded_by_map", floor_occluded_);
    sf.get("azimuth_rays", sf_cfg.azimuth_rays, {8, 7200});
    sf.get("threads", sf_cfg.threads, {1, 8});
    if (sf_cfg.enabled) seen_floor_.emplace(sf_cfg);
    map_ = core::FlightEnvelopeQuery(replica_, band_min_z_, band_max_z_, seen_floor_ ? &*seen_floor_ : nullptr);
    c.get("home_file", home_file_);
    readLocalConfig(c, cfg_.local);
    readSelectionConfig(c, cfg_.local, cfg_.selector, paths_cfg_);
    cfg_.validate();
    paths_cfg_.validate();
    planner_.emplace(cfg_);
    paths_.emplace(&map_, paths_cfg_);

    traj_out_ = &ctx.advertise<msg::topics::PlanningTrajectory>();
    status_out_ = &ctx.advertise<msg::topics::PlanningStatus>();
    ctx.subscribe<msg::topics::MapUpdates>([this](core::MapUpdate&& u) { onMap(u); });
    // map/keyframe by stamp (applyKeyframe): a restarted sliding_map numbers map/update from 1
    // again, which applyUpdate() would ignore as stale until it passed the old numbering.
    ctx.subscribe<msg::topics::MapKeyframe>([this](core::MapUpdate&& u) { onMap(u, true); });
    ctx.subscribe<msg::topics::Odom>([this](core::Odometry&& o) { onOdom(std::move(o)); });
    ctx.subscribe<msg::topics::ViewpointClusters>([this](core::ViewpointClusterSet&& s) {
      clusters_ = std::move(s);
      have_clusters_ = true;
    });
    ctx.subscribe<msg::topics::TopologyGraph>([this](core::TopoGraph&& g) {
      try {
        auto t = ctx_.stats().time("planner.graph_update");  // carries the kept path rows (README)
        paths_->setGraph(g);
      } catch (const std::invalid_argument&) {
        ctx_.stats().add("planner.dropped_bad_graph");
        paths_->setGraph(core::TopoGraph{});
      }
    });
    ctx.onMissionCommand([this](const core::MissionCommand& m) {
      if (m.command == core::MissionCommandKind::kPause) paused_ = true;
      if (m.command == core::MissionCommandKind::kResume) { paused_ = false; returning_ = false; }
      if (m.command == core::MissionCommandKind::kReturnHome) { returning_ = true; paused_ = false; }
    });
    ctx.every(replan_period_s_, [this](node::TimeNs now) { replan(now); });
  }

 private:
  void onMap(const core::MapUpdate& u, bool state_topic = false) {
    // A restarted sliding_map numbers map/update from 1 again and starts with an empty window:
    // what the old map had seen is gone, so the seen floor (what the map has had in view) is
    // cleared too, or the planner would descend into space the new map has not seen.
    if (!state_topic) {
      if (have_map_seq_ && u.seq + 10 < last_map_seq_ && seen_floor_) {
        const core::SeenFloorConfig cfg = seen_floor_->config();
        seen_floor_.emplace(cfg);
        have_sweep_ = false;
        ctx_.stats().add("planner.seen_floor_resets");
        log::warn("planner: map/update numbering restarted ({} -> {}): sliding_map restarted, seen floor cleared",
                  last_map_seq_, u.seq);
      }
      last_map_seq_ = u.seq;
      have_map_seq_ = true;
    }
    const auto r = [&] {
      auto t = ctx_.stats().time("planner.map_apply");   // the replica's update (inflation included)
      return state_topic ? replica_.applyKeyframe(u) : replica_.applyUpdate(u);
    }();
    if (!r.ok()) {
      ctx_.stats().add(std::string("map.") + map::toString(r.status));
      return;
    }
    // What left the map's window is unknown again: so is its floor (off by default, see
    // config/planner.yaml).
    if (seen_floor_ && forget_outside_window_) seen_floor_->forgetOutside(replica_.windowBounds());
    if (have_traj_ && planner_->isBlocked(current_, map_, ctx_.now())) {
      ctx_.stats().add("planner.blocked_replans");
      replan(ctx_.now());
    }
  }

  void onOdom(core::Odometry&& o) {
    if (!core::allFinite(o.pose_w.position)) {
      ctx_.stats().add("planner.rejected_input");
      return;
    }
    if (!have_home_) setHome(o.pose_w.position);
    // A stamp that went back (a restarted simulator's clock) sweeps at once instead of
    // waiting until the clock passes the old stamp.
    const node::TimeNs since = o.stamp_ns - last_sweep_ns_;
    if (seen_floor_ && (!have_sweep_ || since < 0 || since >= static_cast<node::TimeNs>(sweep_period_s_ * 1e9))) {
      auto t = ctx_.stats().time("planner.seen_floor");
      // The body now, the beams sweep_delay_s late (SeenFloor::addPose).
      seen_floor_->addPose(o.stamp_ns, o.pose_w.position, floor_occluded_ ? &replica_ : nullptr);
      last_sweep_ns_ = o.stamp_ns;
      have_sweep_ = true;
      ctx_.stats().setBytes("planner.seen_floor", seen_floor_->bytes());
    }
    odom_ = std::move(o);
    have_odom_ = true;
  }

  // Home = the first odometry position of the mission. With home_file set, a restarted planner
  // takes it from the file its first process wrote (RETURN_HOME must not fly to where the
  // restart happened); a missing file is written, a malformed one is reported and replaced.
  void setHome(const core::Vec3& first_w) {
    have_home_ = true;
    home_ = first_w;
    if (home_file_.empty()) return;
    if (std::filesystem::exists(home_file_)) {
      std::ifstream in(home_file_);
      core::Vec3 h;
      std::string extra;
      if (in >> h.x() >> h.y() >> h.z() && !(in >> extra) && core::allFinite(h)) {
        home_ = h;
        log::info("planner: home ({:.2f}, {:.2f}, {:.2f}) restored from {}", h.x(), h.y(), h.z(), home_file_);
        return;
      }
      ctx_.stats().add("planner.home_file_rejected");
      log::warn("planner: home file {} is not 'x y z' (finite), replacing it with the first odometry position", home_file_);
    }
    const std::string tmp = home_file_ + ".tmp";
    {
      std::ofstream out(tmp);
      out.precision(17);
      out << home_.x() << ' ' << home_.y() << ' ' << home_.z() << '\n';
      if (!out.flush()) {
        log::warn("planner: home file {} not written", tmp);
        return;
      }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, home_file_, ec);
    if (ec) log::warn("planner: home file {} not written: {}", home_file_, ec.message());
  }

  void replan(node::TimeNs now) {
    if (!have_odom_) return;
    PlannerInput in;
    in.now_ns = now;
    in.odometry = odom_;
    in.clusters = &clusters_;
    in.paths = &*paths_;
    in.map = &map_;
    in.current = have_traj_ ? &current_ : nullptr;
    PlannerOutput out;
    try {
      if (paused_) {
        auto t = ctx_.stats().time("planner.local");
        PlanStart s;
        s.position_w = odom_.pose_w.position;
        s.velocity_w = odom_.velocity_w;
        s.yaw_rad = odom_.pose_w.yaw();
        if (have_traj_ && now >= current_.start_time_ns) s = PlanStart::from(current_.evaluate(now));
        auto br = planner_->localPlanner().brake(s, in.current, map_, now);
        out.trajectory = std::move(br.trajectory);
        out.status.state = core::PlannerState::kPaused;
        out.status.detail = "paused by mission command";
      } else if (returning_) {
        auto t = ctx_.stats().time("planner.local");
        out = planner_->planToGoal(in, home_, odom_.pose_w.yaw());
      } else {
        if (!have_clusters_) return;  // nothing to select from yet (idle)
        {
          auto t = ctx_.stats().time("planner.select");
          out = planner_->selectGoal(in);
        }
        auto t = ctx_.stats().time("planner.local");
        out = planner_->planSelected(in, std::move(out));
      }
    } catch (const std::invalid_argument& e) {
      ctx_.stats().add("planner.rejected_input");  // e.g. NaN odometry: keep the last trajectory
      return;
    }
    auto& st = ctx_.stats();
    const SelectionStats& sel = out.selection.stats;
    if (sel.previous_reached) st.add("planner.goal_reached");
    if (sel.previous_gone) st.add("planner.goal_cluster_gone");
    if (out.selection.has_goal && !sel.kept_previous) st.add("planner.goal_new");
    if (out.braking) st.add("planner.braking_replans");
    if (out.status.state == core::PlannerState::kStuck) st.add("planner.stuck_replans");
    if (out.status.detail.find("abandoned") != std::string::npos) st.add("planner.goal_abandoned");
    st.add("planner.astar_expansions", static_cast<std::uint64_t>(out.local.astar_expansions));
    st.set("planner.corridor_boxes", static_cast<std::uint64_t>(out.local.corridor_boxes));
    st.set("planner.refine_iterations", static_cast<std::uint64_t>(out.local.refine_iterations));
    if (out.local.failure != LocalFailure::kNone) st.add(std::string("planner.failed.") + toString(out.local.failure));
    if (out.local.corridor_relaxed && out.local_success) st.add("planner.corridor_relaxed");
    if (out.local.optimized && out.local_success) st.add("planner.optimized");  // flown outside the corridor, densely checked
    const PathRowStats& rows = paths_->rowStats();
    st.set("planner.path_rows_computed", rows.computed);
    st.set("planner.path_rows_reused", rows.reused);
    st.set("planner.path_rows_carried", rows.carried);
    st.set("planner.path_rows_repaired", rows.repaired);
    st.set("planner.path_rows_dropped", rows.dropped);
    st.setBytes("planner.graph_paths", paths_->memoryBytes());
    out.trajectory.stamp_ns = now;
    out.trajectory.seq = seq_;
    out.status.stamp_ns = now;
    out.status.seq = seq_++;
    current_ = out.trajectory;
    have_traj_ = true;
    traj_out_->write(out.trajectory);
    status_out_->write(out.status);
  }

  node::Context& ctx_;
  PlannerConfig cfg_;
  TopoGraphPathsConfig paths_cfg_;
  std::optional<Planner> planner_;
  map::GridReplica replica_;
  // What the planner sees: the replica inside the flight envelope (flight_band.min_z_m/max_z_m
  // and, with seen_floor.enabled, the swept floor of the LiDAR's FoV).
  double band_min_z_ = -1e4, band_max_z_ = 1e4;
  std::optional<core::SeenFloor> seen_floor_;
  double sweep_period_s_ = 0.1;
  bool forget_outside_window_ = false;
  bool floor_occluded_ = true;  // the map's occupied cells occlude the sweep
  node::TimeNs last_sweep_ns_ = 0;
  bool have_sweep_ = false;
  std::uint32_t last_map_seq_ = 0;  // last map/update seq (a restarted sliding_map starts again at 1)
  bool have_map_seq_ = false;
  core::FlightEnvelopeQuery map_{replica_, -1e4, 1e4};
  std::optional<TopoGraphPaths> paths_;
  dds::Writer<msg::topics::PlanningTrajectory>* traj_out_ = nullptr;
  dds::Writer<msg::topics::PlanningStatus>* status_out_ = nullptr;
  core::ViewpointClusterSet clusters_;
  bool have_clusters_ = false;
  core::Odometry odom_;
  bool have_odom_ = false;
  core::Vec3 home_ = core::Vec3::Zero();
  bool have_home_ = false;
  std::string home_file_;
  core::Trajectory current_;
  bool have_traj_ = false;
  bool paused_ = false, returning_ = false;
  double replan_period_s_ = 0.1;
  std::uint32_t seq_ = 0;
};

}  // namespace slider::planner

int main(int argc, char** argv) { return slider::node::run<slider::planner::PlannerNode>(argc, argv, "planner"); }
