// slider_ground_station: mission control, health, metrics, live status and the run report.
//
//   slider_ground_station --clock sim --set ground_station.run_dir=runs/<run-id>
//                         --set ground_station.run_label=<variant>          # monitor a mission, write the report
//   slider_ground_station --set ground_station.command=abort   # one-shot: send a command, exit
//
// Adapter only: every figure comes from ground_station_core. Inputs are fed into the core as
// they arrive; a 10 Hz timer runs end-of-mission detection and health; the status line is
// printed every status_period_s. At the end of the mission (detected here, or END / ABORT
// from anyone) the report is written, END is published and the process exits 0; when a
// component of mission.abort_on_lost is flagged lost, ABORT is published and it exits 3.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <unistd.h>

#include "slider/ground_station/health_monitor.h"
#include "slider/ground_station/metrics.h"
#include "slider/ground_station/mission_monitor.h"
#include "slider/ground_station/report_writer.h"
#include "slider/ground_station/status_line.h"
#include "slider/ground_station/supervisor_log.h"
#include "slider/node/context.h"

namespace slider::ground_station {

namespace topics = msg::topics;

namespace {

core::MissionCommandKind parseCommand(const std::string& s) {
  if (s == "start") return core::MissionCommandKind::kStart;
  if (s == "pause") return core::MissionCommandKind::kPause;
  if (s == "resume") return core::MissionCommandKind::kResume;
  if (s == "return_home") return core::MissionCommandKind::kReturnHome;
  if (s == "abort") return core::MissionCommandKind::kAbort;
  return core::MissionCommandKind::kEnd;
}

TargetSource parseSource(const std::string& s) {
  if (s == "perception") return TargetSource::kPerception;
  if (s == "either") return TargetSource::kEither;
  return TargetSource::kGeometric;
}

core::TimeNs wallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

class GroundStationNode {
 public:
  explicit GroundStationNode(node::Context& ctx) : ctx_(ctx) {
    auto c = ctx.config();
    c.get("run_dir", run_dir_);
    c.get("run_label", run_label_);
    c.get("scene", scene_);
    c.get("git_commit", git_commit_);
    c.getChoice("command", command_, {"", "start", "pause", "resume", "return_home", "abort", "end"});
    c.get("command_reason", command_reason_);
    c.get("command_linger_s", command_linger_s_, {0.1, 30.0}, "s");
    c.get("status_period_s", status_period_s_, {0.0, 3600.0}, "s");
    c.get("write_report", write_report_);
    // The supervisor's restarts.log files read into the report; default: the launch scripts'
    // places under run_dir (logs/, logs/companion/, logs/ground_station/).
    c.get("restart_logs", restart_logs_);

    auto m = c.section("mission");
    m.get("time_limit_s", mission_cfg_.time_limit_s, {0.0, 1e7}, "s");
    m.get("end_on_planner_finished", mission_cfg_.end_on_planner_finished);
    m.get("planner_finished_hold_s", mission_cfg_.planner_finished_hold_s, {0.0, 600.0}, "s");
    m.get("min_mission_time_s", mission_cfg_.min_mission_time_s, {0.0, 600.0}, "s");
    m.get("end_on_all_targets_found", mission_cfg_.end_on_all_targets_found);
    std::string source = "geometric";
    m.getChoice("target_source", source, {"geometric", "perception", "either"});
    mission_cfg_.target_source = parseSource(source);
    m.get("match_tolerance_m", mission_cfg_.match_tolerance_m, {1e-3, 100.0}, "m");
    m.get("expected_targets", mission_cfg_.expected_targets, {0u, 100000u}, "");
    m.get("auto_start", mission_cfg_.auto_start);
    mission_cfg_.validate();
    // Components whose loss (health: no diag/stats for lost_timeout_s, or never seen that
    // long when expected) aborts the mission: a search whose planner is gone is no measurement.
    m.get("abort_on_lost", abort_on_lost_);
    for (const auto& n : abort_on_lost_)
      if (n.empty()) throw std::invalid_argument("ground_station.mission.abort_on_lost: empty component name");

    auto h = c.section("health");
    h.get("lost_timeout_s", health_cfg_.lost_timeout_s, {0.05, 600.0}, "s");
    h.get("expected_components", health_cfg_.expected_components);
    health_cfg_.validate();

    auto mt = c.section("metrics");
    std::vector<std::string> stage_columns;
    for (const auto& sc : metrics_cfg_.stage_columns) stage_columns.push_back(sc.stage + "=" + sc.column);
    mt.get("stage_columns", stage_columns);   // "stage=column" pairs
    metrics_cfg_.stage_columns.clear();
    for (const auto& s : stage_columns) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
        throw std::invalid_argument("ground_station.metrics.stage_columns: '" + s + "' is not stage=column");
      metrics_cfg_.stage_columns.push_back({s.substr(0, eq), s.substr(eq + 1)});
    }
    metrics_cfg_.match_tolerance_m = mission_cfg_.match_tolerance_m;
    mt.get("max_plausible_speed_mps", metrics_cfg_.max_plausible_speed_mps, {1e-3, 1000.0}, "m/s");
    mt.get("trajectory_sample_s", metrics_cfg_.trajectory_sample_s, {0.0, 60.0}, "s");
    mt.get("series_sample_s", metrics_cfg_.series_sample_s, {0.0, 600.0}, "s");
    metrics_cfg_.validate();

    auto r = c.section("report");
    r.get("plot_width_px", report_cfg_.plot_width_px, {400, 8000}, "px");
    r.get("plot_height_px", report_cfg_.plot_height_px, {300, 8000}, "px");
    r.get("histogram_bins", report_cfg_.histogram_bins, {2, 500}, "");
    r.get("plots", report_cfg_.plots);

    if (git_commit_.empty())
      if (const char* g = std::getenv("SLIDER_GIT_COMMIT")) git_commit_ = g;
    const std::filesystem::path rd(run_dir_);
    run_id_ = rd.filename().string();
    report_cfg_.runs_dir = rd.has_parent_path() ? rd.parent_path() : std::filesystem::path(".");
    report_cfg_.validate();
    if (write_report_ && command_.empty()) ReportWriter::validateRunId(run_id_);

    config_json_ = nlohmann::json{{"run_dir", run_dir_},
                                  {"run_label", run_label_},
                                  {"scene", scene_},
                                  {"mission",
                                   {{"time_limit_s", mission_cfg_.time_limit_s},
                                    {"end_on_planner_finished", mission_cfg_.end_on_planner_finished},
                                    {"planner_finished_hold_s", mission_cfg_.planner_finished_hold_s},
                                    {"min_mission_time_s", mission_cfg_.min_mission_time_s},
                                    {"end_on_all_targets_found", mission_cfg_.end_on_all_targets_found},
                                    {"target_source", source},
                                    {"match_tolerance_m", mission_cfg_.match_tolerance_m},
                                    {"auto_start", mission_cfg_.auto_start}}},
                                  {"health", {{"lost_timeout_s", health_cfg_.lost_timeout_s}}},
                                  {"metrics", {{"stage_columns", stage_columns}}},
                                  {"config_files", ctx.options().config_files}}
                       .dump();

    commands_ = &ctx.advertise<topics::MissionCommands>();
    if (!command_.empty()) {   // one-shot operator command
      startOneShot();
      return;
    }
    mission_ = std::make_unique<MissionMonitor>(mission_cfg_);
    health_ = std::make_unique<HealthMonitor>(health_cfg_);
    metrics_ = std::make_unique<MetricsAccumulator>(metrics_cfg_);
    status_ = &ctx.advertise<topics::MissionStatusTopic>();

    ctx.countReceivedBytes();  // per-topic input in the report: what a split deployment's link carries
    ctx.subscribe<topics::Odom>([this](core::Odometry&& o) { metrics_->onOdometry(o); });
    ctx.subscribe<topics::DiagStats>([this](core::ComponentStats&& s) {
      if (s.component == ctx_.name()) return;   // our own stats: not a monitored component
      metrics_->onStats(s);
      for (const auto& e : health_->onStats(s, wallNs())) logEvent(e);
    });
    ctx.subscribe<topics::SimTruth>([this](core::GroundTruth&& g) {
      mission_->onGroundTruth(g);
      metrics_->onGroundTruth(g);
    });
    ctx.subscribe<topics::TargetDetections>([this](core::TargetList&& l) {
      mission_->onTargets(l);
      metrics_->onTargets(l);
    });
    ctx.subscribe<topics::PlanningStatus>([this](core::PlannerStatus&& p) { mission_->onPlannerStatus(p); });
    ctx.subscribe<topics::FrontierClustersState>([this](core::FrontierClusterDelta&& d) { applyFrontiers(d); });
    ctx.subscribe<topics::FrontierClusters>([this](core::FrontierClusterDelta&& d) { applyFrontiers(d); });
    ctx.onMissionCommand([this](const core::MissionCommand& cmd) { onCommand(cmd); });
    ctx.onShutdown([this] { finish("shutdown"); });
    ctx.every(0.1, [this](node::TimeNs now) { tick(now); });
    ctx.setState(core::ComponentState::kRunning);
  }

 private:
  void startOneShot() {
    core::MissionCommand cmd;
    cmd.command = parseCommand(command_);
    cmd.issuer = "operator";
    cmd.reason = command_reason_;
    // Give discovery time to match the readers, then write, then linger so they get it.
    ctx_.every(0.2, [this, cmd](node::TimeNs now) mutable {
      const core::TimeNs wall = wallNs();
      if (oneshot_start_ns_ == 0) oneshot_start_ns_ = wall;
      const double age_s = core::toSec(wall - oneshot_start_ns_);
      if (!oneshot_sent_ && age_s >= 0.5) {
        cmd.stamp_ns = now;
        commands_->write(cmd);
        oneshot_sent_ = true;
        std::cout << "sent mission/command " << command_ << std::endl;
      }
      if (oneshot_sent_ && age_s >= 0.5 + command_linger_s_) ctx_.requestStop(0);
    });
  }

  void logEvent(const HealthEvent& e) {
    if (e.kind == HealthEventKind::kLost || e.kind == HealthEventKind::kRestarted || e.kind == HealthEventKind::kRecovered)
      std::cerr << "\n[health] " << e.component << " " << toString(e.kind) << ": " << e.detail << std::endl;
  }

  void applyFrontiers(const core::FrontierClusterDelta& d) {
    if (d.full_state) frontiers_.clear();
    for (const auto id : d.removed) frontiers_.erase(id);
    for (const auto& f : d.changed) frontiers_[f.id] = f;
  }

  void publishStatus(core::TimeNs now) {
    core::MissionStatus s = mission_->status(now);
    s.seq = status_seq_++;
    status_->write(s);
    metrics_->onMissionStatus(s);
  }

  void send(const std::vector<core::MissionCommand>& cmds) {
    for (const auto& c : cmds) commands_->write(c);
  }

  void onCommand(const core::MissionCommand& cmd) {
    if (!mission_ || cmd.issuer == mission_cfg_.issuer) return;   // our own echo
    const core::TimeNs now = ctx_.now();
    const CommandResult r = mission_->handleCommand(cmd, now);
    std::cerr << "\n[mission] " << toString(cmd.command) << " from " << cmd.issuer << ": "
              << (r.accepted ? "accepted" : "rejected (" + r.reason + ")") << std::endl;
    if (!r.accepted) return;
    publishStatus(now);
    // On END / ABORT the report is written before the command is echoed (the runtime then
    // stops this process, exit 0).
    if (mission_->ended()) finish("mission command");
    send(r.to_send);
  }

  void tick(core::TimeNs now) {
    const auto cmds = mission_->update(now);
    if (!mission_wall_start_ && mission_->status(now).state != core::MissionState::kWaiting)
      mission_wall_start_ = std::chrono::steady_clock::now();
    if (!cmds.empty()) publishStatus(now);
    for (const auto& e : health_->update(wallNs())) {
      logEvent(e);
      if (e.kind == HealthEventKind::kLost && !mission_->ended() &&
          std::find(abort_on_lost_.begin(), abort_on_lost_.end(), e.component) != abort_on_lost_.end())
        abortOnLost(e, now);
    }
    if (status_period_s_ > 0.0 && core::toSec(now - last_status_line_ns_) >= status_period_s_) {
      last_status_line_ns_ = now;
      publishStatus(now);
      StatusLineOptions opt;
      opt.color = ::isatty(STDOUT_FILENO) != 0;
      const core::MissionStatus ms = mission_->status(now);
      LiveMetrics live = metrics_->live();
      if (ms.state != core::MissionState::kWaiting)
        live.mission_time_s = core::toSec((mission_->ended() ? ms.ended_ns : now) - ms.started_ns);
      std::cout << "\r" << formatStatusLine(ms, live, health_->components(), wallNs(), opt)
                << "\033[K" << std::flush;
    }
    if (mission_->ended()) finish("mission ended");   // report first, then END to everyone
    send(cmds);
    if (mission_->ended()) ctx_.requestStop(aborted_on_lost_ ? kExitComponentLost : 0);
  }

  // Aborts the mission for a lost component (mission.abort_on_lost): the report says which
  // and why, ABORT goes to everyone, and the process exits kExitComponentLost.
  void abortOnLost(const HealthEvent& e, core::TimeNs now) {
    core::MissionCommand c;
    c.stamp_ns = now;
    c.command = core::MissionCommandKind::kAbort;
    c.issuer = "health";
    c.reason = e.component + " lost (" + e.detail + ")";
    const CommandResult r = mission_->handleCommand(c, now);
    if (!r.accepted) return;
    aborted_on_lost_ = true;
    std::cerr << "\n[mission] aborted: " << c.reason << std::endl;
    publishStatus(now);
    finish("component lost");
    send(r.to_send);
  }

  // Writes the report once.
  void finish(const char* why) {
    if (done_ || !mission_) return;
    done_ = true;
    const core::TimeNs now = ctx_.now();
    metrics_->onMissionStatus(mission_->status(now));
    std::cout << std::endl;
    if (!write_report_) return;
    ReportInput in;
    in.run_id = run_id_;
    in.method = run_label_;
    in.scene = scene_;
    in.git_commit = git_commit_;
    in.config_json = config_json_;
    in.metrics = metrics_->snapshot(now);
    in.health = health_->components();
    in.health_events = health_->events();
    for (const auto& [id, f] : frontiers_) in.frontiers.push_back(f);
    std::vector<std::filesystem::path> logs(restart_logs_.begin(), restart_logs_.end());
    if (logs.empty()) logs = defaultRestartLogs(run_dir_);
    in.supervisor = readRestartLogs(logs);
    in.traffic = ctx_.receivedTraffic();
    in.traffic_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_wall_).count();
    if (mission_wall_start_)
      in.mission_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - *mission_wall_start_).count();
    for (const auto& b : in.supervisor.bad_lines) std::cerr << "[report] restarts.log: " << b << std::endl;
    try {
      const ReportFiles files = ReportWriter{report_cfg_}.write(in);
      std::cout << "[report] (" << why << ") " << files.markdown.string() << ", " << files.plots.size() << " plots"
                << std::endl;
    } catch (const std::exception& e) {
      std::cerr << "[report] failed: " << e.what() << std::endl;
      ctx_.stats().add("report.failures");
    }
  }

  static constexpr int kExitComponentLost = 3;
  node::Context& ctx_;
  std::vector<std::string> abort_on_lost_;
  bool aborted_on_lost_ = false;
  std::chrono::steady_clock::time_point started_wall_ = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> mission_wall_start_;   // first tick past kWaiting
  std::string run_dir_ = "runs/manual";
  std::string run_label_ = "SLIDER";
  std::string scene_;
  std::string git_commit_;
  std::string command_;
  std::string command_reason_;
  double command_linger_s_ = 1.5;
  double status_period_s_ = 1.0;
  bool write_report_ = true;
  std::vector<std::string> restart_logs_;
  std::string run_id_;
  std::string config_json_;
  MissionConfig mission_cfg_;
  HealthConfig health_cfg_;
  MetricsConfig metrics_cfg_;
  ReportConfig report_cfg_;
  std::unique_ptr<MissionMonitor> mission_;
  std::unique_ptr<HealthMonitor> health_;
  std::unique_ptr<MetricsAccumulator> metrics_;
  std::map<std::uint32_t, core::FrontierCluster> frontiers_;
  dds::Writer<topics::MissionCommands>* commands_ = nullptr;
  dds::Writer<topics::MissionStatusTopic>* status_ = nullptr;
  std::uint32_t status_seq_ = 0;
  core::TimeNs last_status_line_ns_ = 0;
  core::TimeNs oneshot_start_ns_ = 0;
  bool oneshot_sent_ = false;
  bool done_ = false;
};

}  // namespace slider::ground_station

int main(int argc, char** argv) {
  return slider::node::run<slider::ground_station::GroundStationNode>(argc, argv, "ground_station");
}
