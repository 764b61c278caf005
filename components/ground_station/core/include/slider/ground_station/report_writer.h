#pragma once
// Writes a run report into <runs_dir>/<run_id>/:
//   report.json   every figure, the time series, the config used and the git commit
//                 (schema "slider.run_report/1", see README.md)
//   report.md     Table II / III / IV rows in the paper's layout, stage timings, targets,
//                 safety, health and restarts, input-quality counters, the plots
//   top_view.png, coverage.png, memory.png, timing_<stage>.png   (OpenCV plots)
#include <filesystem>
#include <string>
#include <vector>

#include "slider/core/diag.h"
#include "slider/core/frontier.h"
#include "slider/ground_station/health_monitor.h"
#include "slider/ground_station/metrics.h"
#include "slider/ground_station/supervisor_log.h"

namespace slider::ground_station {

struct ReportConfig {
  std::filesystem::path runs_dir = "runs";   // parent of the run directories
  int plot_width_px = 1200;                  // every plot's width, px. Range [400, 8000]
  int plot_height_px = 800;                  // every plot's height, px. Range [300, 8000]
  int histogram_bins = 30;                   // timing histogram bins. Range [2, 500]
  bool plots = true;                         // draw the PNG plots
  // Only stages with a column mapping get a timing plot (true), or every stage (false).
  bool plot_mapped_stages_only = true;
  std::size_t max_health_events_md = 50;     // events listed in report.md (all are in JSON). [0, 1e6]
  void validate() const;
};

struct ReportInput {
  std::string run_id;                  // directory name: [A-Za-z0-9._-]+, not "." / ".."
  std::string method = "SLIDER";       // method / config label (compare_runs column)
  std::string scene;                   // world name, e.g. "forest"
  std::string git_commit;
  std::string config_json = "{}";      // the configuration used, as JSON object text
  RunMetrics metrics;
  std::vector<ComponentHealth> health;
  std::vector<HealthEvent> health_events;
  std::vector<core::FrontierCluster> frontiers;   // final frontier clusters (for the top view)
  // The launch scripts' restarts.log files (readRestartLogs); no file read = count unknown.
  SupervisorLog supervisor;
  std::vector<core::TopicTraffic> traffic;   // per subscribed topic; empty = not counted
  double traffic_wall_s = 0.0;         // wall-clock seconds the counts cover
  double mission_wall_s = kNaN;        // wall-clock seconds from the mission start to its end
};

struct ReportFiles {
  std::filesystem::path dir, json, markdown;
  std::vector<std::filesystem::path> plots;
};

class ReportWriter {
 public:
  explicit ReportWriter(ReportConfig config);
  // Creates the directory (and parents) and writes every file. Throws std::invalid_argument
  // for a bad run id / config_json, std::runtime_error when a file cannot be written.
  ReportFiles write(const ReportInput& input) const;

  // The documents alone (no files). `plots` are file names relative to the run directory.
  [[nodiscard]] std::string toJson(const ReportInput& input, const std::vector<std::string>& plots) const;
  [[nodiscard]] std::string toMarkdown(const ReportInput& input, const std::vector<std::string>& plots) const;
  [[nodiscard]] const ReportConfig& config() const { return cfg_; }

  static void validateRunId(const std::string& run_id);
  // File name of the timing plot of one stage: timing_<component>_<stage>.png, sanitised.
  static std::string timingPlotName(const StageSummary& s);

 private:
  ReportConfig cfg_;
};

}  // namespace slider::ground_station
