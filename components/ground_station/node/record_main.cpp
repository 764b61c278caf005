// slider_record: records a flight for the component benchmarks and the regression fixtures.
// Built on slider::node::Context, so with --lockstep it is a lockstep participant (the
// simulator waits for it: it never lags or drops a scan).
//
//   slider_record --out DIR [--scene NAME] [--domain N] [--clock sim|system] [--lockstep]
//                 [--no-scans] [--log-level L]
//
// Writes into DIR:
//   scans.slscan    lidar/points + the odom body pose at each scan's stamp
//                   (slider/frontier/scan_log.h)
//   clusters.fcrec  frontier/clusters deltas + the odom position at each delta
//                   (slider/viewpoint/delta_recording.h, text; a frontier/clusters_state
//                   sample that arrives before the first delta becomes the first step;
//                   steps before the first odometry wait for it and take its position)
//   map_odom.slmo   map/update samples + every odom sample (components/topology/bench/map_odom_log.h)
//   planning_status.csv  every planning/status sample, one row each (header: stamp_s, seq,
//                   state, has_goal, goal x/y/z/yaw, goal VC id, tour length, frontier
//                   clusters left, replans, failed replans, detail in double quotes): what
//                   the planner decided at each replan, beside the flight
// The planner bench rebuilds viewpoint/clusters and topology/graph by replaying
// clusters.fcrec + map_odom.slmo through the viewpoint and topology cores, so they are not
// recorded. Files are written as samples arrive; clusters.fcrec gets its closing 'end' line
// when the process stops (mission END, SIGINT/SIGTERM). A directory that cannot be created, a
// file that cannot be opened or a failed write (full disk) ends the process with one line
// on stderr and exit code 2.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "map_odom_log.h"
#include "slider/frontier/scan_log.h"
#include "slider/node/context.h"
#include "slider/viewpoint/delta_recording.h"

using namespace slider;
namespace t = slider::msg::topics;

namespace {

// A text file written as samples arrive: every write is checked, and a failed one (full disk)
// throws with the file's path.
class TextOut {
 public:
  explicit TextOut(const std::string& path) : path_(path), os_(path, std::ios::trunc) {
    if (!os_) throw std::runtime_error("cannot open '" + path + "' for writing: " + std::strerror(errno));
  }
  void write(const std::string& text) {
    os_ << text;
    check();
  }
  void close() {
    os_.flush();
    check();
    os_.close();
  }

 private:
  void check() {
    if (!os_) throw std::runtime_error("write failed on '" + path_ + "': " + std::strerror(errno));
  }
  std::string path_;
  std::ofstream os_;
};

// Appends DeltaRecording steps to a file as they arrive (the text format of
// delta_recording.h: header once, the step lines, 'end' at close).
class DeltaRecordingStream {
 public:
  DeltaRecordingStream(const std::string& path, const std::string& scene) : out_(path) {
    viewpoint::DeltaRecording header;
    header.scene = scene.empty() ? "unnamed" : scene;
    std::ostringstream ss;
    viewpoint::writeRecording(header, ss);
    std::string text = ss.str();
    text.erase(text.rfind("end\n"));  // header only; 'end' is written by close()
    out_.write(text + "# recorded by slider_record\n");
  }
  void append(const viewpoint::RecordedStep& step) {
    viewpoint::DeltaRecording one;
    one.steps.push_back(step);
    std::ostringstream ss;
    viewpoint::writeRecording(one, ss);
    const std::string text = ss.str();
    const auto b = text.find("\nstep ");
    const auto e = text.rfind("end\n");
    out_.write(text.substr(b + 1, e - b - 1));
    ++steps_;
  }
  void close() {
    if (closed_) return;
    closed_ = true;
    out_.write("end\n");
    out_.close();
  }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }

 private:
  TextOut out_;
  std::uint64_t steps_ = 0;
  bool closed_ = false;
};

// planning/status rows as they arrive: one CSV line per sample, `detail` quoted (a double
// quote in it doubled), so the file reads back with any CSV reader.
class StatusCsv {
 public:
  explicit StatusCsv(const std::string& path) : out_(path) {
    out_.write("stamp_s,seq,state,has_goal,goal_x_m,goal_y_m,goal_z_m,goal_yaw_rad,goal_vc_id,tour_vcs,"
               "frontier_clusters,replans,failed_replans,detail\n");
  }
  void write(const core::PlannerStatus& s) {
    std::string detail;
    for (char c : s.detail) detail += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    std::ostringstream row;
    row << std::setprecision(10) << core::toSec(s.stamp_ns) << ',' << s.seq << ',' << core::plannerStateName(s.state) << ','
        << (s.has_goal ? 1 : 0) << ',' << s.goal_w.x() << ',' << s.goal_w.y() << ',' << s.goal_w.z() << ',' << s.goal_yaw_rad
        << ',' << s.goal_cluster_id << ',' << s.tour.size() << ',' << s.remaining_frontier_clusters << ',' << s.replans << ','
        << s.failed_replans << ",\"" << detail << "\"\n";
    out_.write(row.str());
    ++rows_;
  }
  void close() { out_.close(); }
  [[nodiscard]] std::uint64_t rows() const { return rows_; }

 private:
  TextOut out_;
  std::uint64_t rows_ = 0;
};

class Recorder {
 public:
  Recorder(node::Context& ctx, const std::string& dir, const std::string& scene, bool scans) : ctx_(ctx) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create output directory '" + dir + "': " + ec.message());
    const std::filesystem::path base(dir);
    if (scans) scans_.emplace((base / "scans.slscan").string());
    clusters_.emplace((base / "clusters.fcrec").string(), scene);
    map_odom_.emplace((base / "map_odom.slmo").string());
    status_.emplace((base / "planning_status.csv").string());

    // Subscription order = delivery order for samples of equal stamp in lockstep: the odom of
    // a scan's stamp is seen before the scan.
    ctx.subscribe<t::Odom>([this](core::Odometry&& o) {
      guard("map_odom.slmo", [&] { map_odom_->write(o); });
      odom_ = o;
      ctx_.stats().add("record.odom");
      flushWaiting();
    });
    ctx.subscribe<t::MapUpdates>([this](core::MapUpdate&& u) {
      guard("map_odom.slmo", [&] { map_odom_->write(u); });
      ctx_.stats().add("record.map_updates");
    });
    if (scans) {
      ctx.subscribe<t::LidarPoints>([this](core::LidarScan&& s) {
        frontier::ScanRecord rec;
        rec.body_pose_w = odom_ ? odom_->pose_w : s.sensor_pose_w;
        if (!odom_) ctx_.stats().add("record.scans_without_odom");
        rec.scan = std::move(s);
        guard("scans.slscan", [&] { scans_->write(rec); });
        ctx_.stats().add("record.scans");
      });
    }
    ctx.subscribe<t::FrontierClusters>([this](core::FrontierClusterDelta&& d) {
      if (have_version_ && d.version <= version_) return;  // already in a full state
      appendStep(std::move(d));
      ctx_.stats().add("record.cluster_deltas");
    });
    ctx.subscribe<t::FrontierClustersState>([this](core::FrontierClusterDelta&& d) {
      // Only a late join needs it: the full state before any delta becomes the first step.
      if (have_version_) return;
      d.full_state = true;
      appendStep(std::move(d));
      ctx_.stats().add("record.cluster_full_states");
    });
    ctx.subscribe<t::PlanningStatus>([this](core::PlannerStatus&& s) {
      guard("planning_status.csv", [&] { status_->write(s); });
      ctx_.stats().add("record.planning_status");
    });
    ctx.onShutdown([this] { finish(); });
  }
  ~Recorder() {
    try {
      finish();
    } catch (const std::exception&) {
    }
  }

 private:
  // The text format holds no NaN: steps before the first odometry wait for it and get its
  // position (in lockstep the first odometry always comes first).
  void appendStep(core::FrontierClusterDelta&& d) {
    viewpoint::RecordedStep step;
    version_ = d.version;
    have_version_ = true;
    step.delta = std::move(d);
    if (!odom_) {
      waiting_.push_back(std::move(step));
      return;
    }
    step.robot_w = odom_->pose_w.position;
    guard("clusters.fcrec", [&] { clusters_->append(step); });
  }
  void flushWaiting() {
    for (auto& step : waiting_) {
      step.robot_w = odom_->pose_w.position;
      guard("clusters.fcrec", [&] { clusters_->append(step); });
    }
    waiting_.clear();
  }

  template <class Fn>
  void guard(const char* file, Fn&& fn) {
    if (failed_) return;
    try {
      fn();
    } catch (const std::exception& e) {
      failed_ = true;
      std::cerr << "slider_record: error: " << file << ": " << e.what() << std::endl;
      ctx_.requestStop(2);
    }
  }

  void finish() {
    if (finished_) return;
    finished_ = true;
    if (!waiting_.empty())
      slider::log::warn("{} frontier-cluster step(s) not recorded: no odometry arrived (robot position unknown)", waiting_.size());
    guard("clusters.fcrec", [&] { clusters_->close(); });
    guard("map_odom.slmo", [&] { map_odom_->close(); });
    if (scans_) guard("scans.slscan", [&] { scans_->close(); });
    guard("planning_status.csv", [&] { status_->close(); });
    slider::log::info("recorded {} scans, {} cluster steps, {} map updates, {} odom samples, {} planner statuses",
                      scans_ ? scans_->records() : 0, clusters_->steps(), map_odom_->mapRecords(), map_odom_->odomRecords(),
                      status_->rows());
  }

  node::Context& ctx_;
  std::optional<frontier::ScanLogWriter> scans_;
  std::optional<DeltaRecordingStream> clusters_;
  std::optional<bench::MapOdomLogWriter> map_odom_;
  std::optional<StatusCsv> status_;
  std::optional<core::Odometry> odom_;
  std::vector<viewpoint::RecordedStep> waiting_;
  std::uint64_t version_ = 0;
  bool have_version_ = false, failed_ = false, finished_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  node::takeStopSignals();
  CLI::App app{"slider_record: records lidar/points, odom, map/update, frontier/clusters and planning/status for the benchmarks"};
  node::NodeOptions o;
  o.name = "record";
  if (const char* d = std::getenv("SLIDER_DOMAIN")) o.domain = static_cast<std::uint32_t>(std::strtoul(d, nullptr, 10));
  std::string out, scene = "unnamed", clock = "system";
  bool no_scans = false, keep_running = false;
  app.add_option("--out", out, "output directory (created)")->required();
  app.add_option("--scene", scene, "scene name written into clusters.fcrec (e.g. the world)");
  app.add_option("--domain", o.domain, "DDS domain id (default $SLIDER_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--clock", clock, "mission clock: sim (sim/clock topic) or system")->check(CLI::IsMember({"sim", "system"}));
  app.add_flag("--lockstep", o.lockstep, "take part in lockstep simulation (needs --clock sim)");
  app.add_flag("--no-scans", no_scans, "do not write scans.slscan (the largest file)");
  app.add_flag("--keep-running", keep_running, "do not exit on mission END/ABORT");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (scene.find_first_of(" \t\n") != std::string::npos) {
    std::cerr << "slider_record: error: --scene must be one word (got '" << scene << "')" << std::endl;
    return 2;
  }
  o.sim_clock = clock == "sim";
  o.exit_on_mission_end = !keep_running;
  slider::log::init(o.name, o.log_level);
  std::unique_ptr<node::Context> ctx;
  std::unique_ptr<Recorder> rec;
  try {
    ctx = std::make_unique<node::Context>(o);
    rec = std::make_unique<Recorder>(*ctx, out, scene, !no_scans);
  } catch (const std::exception& e) {
    std::cerr << "slider_record: error: " << e.what() << std::endl;
    return 2;
  }
  slider::log::info("recording into {} (domain {}, clock {}{})", out, o.domain, clock, o.lockstep ? ", lockstep" : "");
  try {
    ctx->spin();
  } catch (const std::exception& e) {
    std::cerr << "slider_record: fatal: " << e.what() << std::endl;
    return 3;
  }
  rec.reset();
  return ctx->exitCode();
}
