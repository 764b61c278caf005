// frontier node: lidar/points + odom + map/update -> frontier/clusters (deltas) and
// frontier/clusters_state (full state, transient-local). See ../README.md.
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>

#include "frontier_config_reader.h"
#include "slider/frontier/frontier_detector.h"
#include "slider/map/grid_replica.h"
#include "slider/node/context.h"
#include "slider/node/log.h"
#include "slider/viewpoint/delta_recording.h"

namespace slider::frontier {

class FrontierNode {
 public:
  explicit FrontierNode(node::Context& ctx) : ctx_(ctx) {
    auto c = ctx.config();
    readDetectorConfig(c, cfg_);
    c.get("full_state_period_s", full_state_period_s_, {0.1, 600.0}, "s");
    c.get("max_pending_scans", max_pending_, {1, 100}, "scans");
    auto ck = c.section("checkpoint");
    ck.get("file", checkpoint_file_);
    ck.get("period_s", checkpoint_period_s_, {0.1, 3600.0}, "s");
    cfg_.validate();
    core_.emplace(cfg_);

    deltas_ = &ctx.advertise<msg::topics::FrontierClusters>();
    state_ = &ctx.advertise<msg::topics::FrontierClustersState>();
    ctx.subscribe<msg::topics::MapUpdates>([this](core::MapUpdate&& u) { onMap(u); });
    // map/keyframe by stamp (applyKeyframe): a restarted sliding_map numbers map/update from 1
    // again, which applyUpdate() would ignore as stale until it passed the old numbering.
    ctx.subscribe<msg::topics::MapKeyframe>([this](core::MapUpdate&& u) { onMap(u, true); });
    ctx.subscribe<msg::topics::Odom>([this](core::Odometry&& o) {
      if (core_->addHistoryPose(o.pose_w)) ctx_.stats().add("frontier.history_from_odom");
    });
    ctx.subscribe<msg::topics::LidarPoints>([this](core::LidarScan&& s) { onScan(std::move(s)); });
    ctx.every(full_state_period_s_, [this](node::TimeNs now) { state_->write(core_->fullState(last_stamp_ ? last_stamp_ : now)); });
    restoreCheckpoint();
    if (!checkpoint_file_.empty()) ctx.every(checkpoint_period_s_, [this](node::TimeNs now) { writeCheckpoint(now); });
  }

 private:
  // Lockstep rule (b): a scan is processed once the map update built from it (same or later
  // stamp) has been applied, so the grid holds the scan's obstacles regardless of arrival order.
  void onMap(const core::MapUpdate& u, bool state_topic = false) {
    const auto r = [&] {
      auto t = ctx_.stats().time("frontier.map_apply");   // the replica's update (occupancy only)
      return state_topic ? replica_.applyKeyframe(u) : replica_.applyUpdate(u);
    }();
    if (!r.ok()) ctx_.stats().add(std::string("frontier.map_") + map::toString(r.status));
    drain();
  }

  // Checkpoint of L_clu (checkpoint.file): written every checkpoint.period_s (to a temporary
  // file, then renamed: a kill mid-write leaves the previous one), read at start-up. A DDS
  // transient-local sample lives in its writer, so it dies with the process; the file is
  // what lets a restarted frontier keep its cluster ids and the clusters outside the window.
  void restoreCheckpoint() {
    if (checkpoint_file_.empty() || !std::filesystem::exists(checkpoint_file_)) return;
    try {
      const viewpoint::DeltaRecording rec = viewpoint::loadRecording(checkpoint_file_);
      if (rec.steps.size() != 1) throw std::runtime_error(checkpoint_file_ + ": expected one full-state step");
      core_->restoreState(rec.steps.front().delta);
      ctx_.stats().add("frontier.restored_clusters", rec.steps.front().delta.changed.size());
      log::info("frontier: restored {} clusters (version {}) from checkpoint {}", rec.steps.front().delta.changed.size(),
                rec.steps.front().delta.version, checkpoint_file_);
    } catch (const std::exception& e) {
      ctx_.stats().add("frontier.checkpoint_rejected");
      log::warn("frontier: checkpoint not used, starting empty: {}", e.what());
    }
    restoreHistory();
  }

  // The history (T_hist / M_hist) only grows, so its checkpoint is append-only:
  // <checkpoint.file>.hist, one pose per line "x y z qw qx qy qz". At start-up every complete
  // line is restored; the file is cut after the last good line (a kill mid-write leaves a
  // partial one), a malformed line is reported with file:line and ends the restore there.
  void restoreHistory() {
    const std::string path = checkpoint_file_ + ".hist";
    std::ifstream is(path);
    if (!is) return;
    std::vector<core::Pose> poses;
    std::string line;
    std::uintmax_t good_bytes = 0;
    for (int lineno = 1; std::getline(is, line); ++lineno) {
      if (is.eof()) {  // no newline after it: cut short by a kill
        log::warn("frontier: {}:{}: incomplete last line dropped", path, lineno);
        break;
      }
      std::istringstream ls(line);
      double x, y, z, qw, qx, qy, qz;
      if (!(ls >> x >> y >> z >> qw >> qx >> qy >> qz)) {
        ctx_.stats().add("frontier.checkpoint_rejected");
        log::warn("frontier: {}:{}: malformed history pose, history restored up to the line before", path, lineno);
        break;
      }
      poses.push_back(core::Pose{core::Vec3(x, y, z), core::Quat(qw, qx, qy, qz)});
      good_bytes += line.size() + 1;
    }
    is.close();
    std::error_code ec;
    std::filesystem::resize_file(path, good_bytes, ec);
    const std::size_t n = core_->restoreHistory(poses);
    hist_written_ = core_->history().size();
    ctx_.stats().add("frontier.restored_history_poses", n);
    log::info("frontier: restored {} history poses from {}", n, path);
  }

  void writeCheckpoint(node::TimeNs now) {
    if (checkpoint_file_.empty() || !processed_any_) return;
    auto t = ctx_.stats().time("frontier.checkpoint");
    viewpoint::DeltaRecording rec;
    rec.scene = "frontier checkpoint";
    viewpoint::RecordedStep step;
    step.delta = core_->fullState(last_stamp_ ? last_stamp_ : now);
    rec.steps.push_back(std::move(step));
    const PoseHistory& h = core_->history();
    if (h.size() > hist_written_) {
      std::ofstream hs(checkpoint_file_ + ".hist", std::ios::app);
      hs << std::setprecision(9);
      for (std::size_t i = hist_written_; i < h.size(); ++i) {
        const core::Vec3 p = h.position(static_cast<std::uint32_t>(i));
        const core::Quat q = h.orientation(static_cast<std::uint32_t>(i));
        hs << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
      }
      hs.flush();
      if (hs) {
        hist_written_ = h.size();
      } else {
        ctx_.stats().add("frontier.checkpoint_failed");
      }
    }
    const std::string tmp = checkpoint_file_ + ".tmp";
    try {
      viewpoint::saveRecording(rec, tmp);
      std::filesystem::rename(tmp, checkpoint_file_);
    } catch (const std::exception& e) {
      ctx_.stats().add("frontier.checkpoint_failed");
      log::warn("frontier: checkpoint {} not written: {}", checkpoint_file_, e.what());
    }
  }

  void onScan(core::LidarScan&& s) {
    pending_.push_back(std::move(s));
    while (static_cast<int>(pending_.size()) > max_pending_) {
      process(pending_.front());  // the map is late: process against what we have
      pending_.pop_front();
      ctx_.stats().add("frontier.scans_without_map");
    }
    drain();
  }

  void drain() {
    while (!pending_.empty() && replica_.hasMap() && replica_.lastStamp() >= pending_.front().stamp_ns) {
      process(pending_.front());
      pending_.pop_front();
    }
  }

  void process(const core::LidarScan& scan) {
    processed_any_ = true;
    FrontierUpdate up;
    {
      auto t = ctx_.stats().time("frontier.detect");
      up = core_->processScan(scan, replica_);
    }
    auto& s = ctx_.stats();
    const FrontierStats& st = up.stats;
    if (st.rejected) {
      s.add("frontier.rejected_scans");
      return;
    }
    ctx_.setState(replica_.hasMap() ? core::ComponentState::kRunning : core::ComponentState::kDegraded);
    s.add("frontier.dropped_nonfinite_points", st.dropped_nonfinite);
    s.add("frontier.dropped_out_of_range_points", st.dropped_out_of_range);
    s.add("frontier.dropped_out_of_window_points", st.dropped_out_of_window);
    s.set("frontier.updated_voxels", st.updated_voxels);
    s.set("frontier.remaining_after_current", st.remaining_after_current);
    s.set("frontier.inferred_by_history", st.inferred_by_history);
    s.add("frontier.camera_recheck_resolved", st.nearby_resolved);
    s.add("frontier.camera_recheck_out_of_view", st.nearby_out_of_view);
    s.add("frontier.camera_recheck_not_in_grid", st.nearby_not_in_grid);
    s.add("frontier.camera_recheck_occluded", st.nearby_occluded);
    s.add("frontier.camera_recheck_readmitted", st.nearby_readmitted);
    s.add("frontier.camera_recheck_readmitted_by_history", st.readmitted_by_history);
    s.set("frontier.new_frontiers", st.new_frontiers);
    s.set("frontier.reset_clusters", st.reset_clusters);
    s.set("frontier.live_clusters", up.delta.total_clusters);
    const FrontierMemory m = core_->memory();
    s.setBytes("frontier.m_obs", m.obs_map_bytes);
    s.setBytes("frontier.t_hist", m.hist_tree_bytes);
    s.setBytes("frontier.m_hist", m.hist_orientation_bytes);
    s.setBytes("frontier.env_total", m.envTotal());
    s.setBytes("frontier.l_clu", m.cluster_queue_bytes);
    last_stamp_ = scan.stamp_ns;
    if (!up.delta.changed.empty() || !up.delta.removed.empty()) deltas_->write(up.delta);
  }

  node::Context& ctx_;
  FrontierConfig cfg_;
  std::optional<FrontierDetector> core_;
  map::GridReplica replica_{map::ReplicaLayers::kOccupancyOnly};  // the detector raycasts raw occupancy only
  std::deque<core::LidarScan> pending_;
  dds::Writer<msg::topics::FrontierClusters>* deltas_ = nullptr;
  dds::Writer<msg::topics::FrontierClustersState>* state_ = nullptr;
  double full_state_period_s_ = 1.0;
  int max_pending_ = 4;
  core::TimeNs last_stamp_ = 0;
  bool processed_any_ = false;
  std::string checkpoint_file_;
  double checkpoint_period_s_ = 5.0;
  std::size_t hist_written_ = 0;  // history poses already in <checkpoint.file>.hist
};

}  // namespace slider::frontier

int main(int argc, char** argv) { return slider::node::run<slider::frontier::FrontierNode>(argc, argv, "frontier"); }
