#pragma once
// Run metrics in the paper's layout (Table II: exploration time, flight distance, average
// velocity, Topo./Can./Sel. times, completeness; Table III: memory per structure and per
// process; Table IV: frontier-detection time per scan) plus safety counters and time series.
//
// Stage timings → columns. Every component reports per-stage timings in diag/stats
// (core::StageTiming: count and mean over the whole run). A column's "time per update" is the
// sum of the run means of the stages mapped to it. Default mapping (MetricsConfig::stage_columns,
// config so node authors can match their stage names):
//
//   | stage name (StageTiming::name) | column   | paper                                   |
//   |--------------------------------|----------|-----------------------------------------|
//   | "topology.update"              | topo     | Table II Topo. Tm. (s)                  |
//   | "viewpoint.update"             | can      | Table II Can. Tm. (s) (viewpoints + VC)  |
//   | "planner.select"               | sel      | Table II Sel. Tm. (s)                   |
//   | "frontier.detect"              | frontier | Table IV frontier detection per scan (ms)|
//
// A stage may also be named "<component>/<stage>" in the mapping to match one component only.
// Counters that restart (the component restarted) are folded: totals carry over restarts.
//
// Memory structures → Table III columns (MetricsConfig::memory_columns): a structure
// (core::ComponentStats::memory_bytes entry) matches a column pattern when the pattern equals
// its name or "<component>/<name>". Default:
//
//   | column     | structures matched (docs/node_howto.md names) | env |
//   |------------|-----------------------------------------------|-----|
//   | Obs. Map   | frontier.m_obs    (M_obs)                     | yes |
//   | Hist. Tree | frontier.t_hist   (T_hist)                    | yes |
//   | Ori. Map   | frontier.m_hist   (M_hist)                    | yes |
//   | Map Tree   | sliding_map.point_store                       | no  |
//   | Rog Map    | sliding_map.grid                              | no  |
//
// Env. Total = sum of the env columns, Mem. Total = sum of all columns (as the paper), each
// the sum of the per-structure peaks (an upper bound of the peak of the sum). The per-process
// RSS peaks are reported separately.
//
// Only samples inside the mission (MissionStatus started_ns .. ended_ns) are integrated into
// distance; stats and truth are taken whenever they arrive (they are cumulative).
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "slider/core/diag.h"
#include "slider/core/mission.h"
#include "slider/core/sensor.h"
#include "slider/core/targets.h"
#include "slider/core/truth.h"
#include "slider/ground_station/target_matching.h"

namespace slider::ground_station {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct StageColumn {
  std::string stage;   // StageTiming::name, or "<component>/<name>"
  std::string column;  // "topo", "can", "sel", "frontier" (or any other label: reported as is)
};

struct MemoryColumn {
  std::string label;                     // e.g. "Obs. Map"
  std::vector<std::string> structures;   // names or "<component>/<name>"
  bool env = false;                      // part of Env. Total
};

struct MetricsConfig {
  std::vector<StageColumn> stage_columns = {{"topology.update", "topo"},
                                            {"viewpoint.update", "can"},
                                            {"planner.select", "sel"},
                                            {"frontier.detect", "frontier"}};
  std::vector<MemoryColumn> memory_columns = {{"Obs. Map", {"frontier.m_obs"}, true},
                                              {"Hist. Tree", {"frontier.t_hist"}, true},
                                              {"Ori. Map", {"frontier.m_hist"}, true},
                                              {"Map Tree", {"sliding_map.point_store"}, false},
                                              {"Rog Map", {"sliding_map.grid"}, false}};
  // Perceived target counts when its id matches a truth target within this distance, m. (0, 100].
  double match_tolerance_m = 0.5;
  // An odometry step implying a higher speed is a jump (reset / teleport): not integrated,
  // counted, m/s. Range (0, 1000].
  double max_plausible_speed_mps = 50.0;
  // Trajectory points: the first odometry sample of each bin of this much sim time, bins from
  // time 0 (distance uses every sample); 0 = every sample. s, [0, 60].
  double trajectory_sample_s = 0.1;
  // Minimum time between stored coverage / targets-found points, s. Range [0, 600].
  double series_sample_s = 0.5;
  // Hard cap on the points of any one time series (further points are dropped and counted).
  // Range [10, 1e7].
  std::size_t max_series_points = 200000;
  void validate() const;
};

struct StageSeriesPoint {
  double t_s = 0;          // mission time since the start, s (RunMetrics; negative before it)
  std::uint64_t count = 0; // cumulative over restarts
  double mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0, last_ms = 0;
  double cpu_mean_ms = 0;  // thread CPU time per sample, run mean over restarts
};

struct StageSummary {
  std::string component, stage, column;   // column empty when unmapped
  std::uint64_t count = 0;                 // samples over the run (all restarts)
  double mean_ms = kNaN;                   // run mean over all restarts (wall clock)
  double cpu_mean_ms = kNaN;               // run mean of the timing thread's CPU time over all restarts
  double p50_ms = kNaN, p95_ms = kNaN;     // from the latest sample (current process)
  double max_ms = kNaN;                    // max over the run
  double sampled_std_ms = kNaN;            // std of the last_ms values seen in the stats samples
  std::uint32_t restarts = 0;              // times the counter went back (folded)
  std::vector<double> samples_ms;          // last_ms of every stats sample that had a new sample
  std::vector<StageSeriesPoint> series;
};

// In RunMetrics every series time t_s is mission time since the mission start, s (negative
// before it; absolute mission time when the mission never started).
struct ValuePoint {
  double t_s = 0;
  double value = 0;
};

struct MemoryStructure {
  std::string component, name;
  std::uint64_t peak_bytes = 0, last_bytes = 0;
  std::vector<ValuePoint> series;   // bytes
};

struct ProcessMemory {
  std::string component;
  std::uint64_t peak_rss_bytes = 0, last_rss_bytes = 0;
  double peak_cpu_percent = 0.0;
  // CPU time from the core::kProcessCpuMsCounter counter (restarts folded in), s: over the whole
  // run, and the part reported by samples stamped inside the mission. NaN = never reported.
  double cpu_s = kNaN, mission_cpu_s = kNaN;
  std::vector<ValuePoint> series;   // RSS bytes
};

// A diag/stats counter at the end of the run; a restarted component's processes added up.
struct CounterSummary {
  std::string component, name;
  std::uint64_t value = 0;
  std::uint32_t processes = 1;   // processes of the component that reported it
};

struct MemoryColumnSummary {
  std::string label;
  bool env = false;
  bool present = false;               // at least one structure matched
  std::uint64_t peak_bytes = 0, last_bytes = 0;
  std::vector<std::string> matched;   // "<component>/<name>"
};

struct TargetsFoundPoint {
  double t_s = 0;
  std::size_t geometric = 0, perception = 0;
};

struct TrajectoryPoint {
  double t_s = 0;
  core::Vec3 position_w = core::Vec3::Zero();
  double speed_mps = 0;
};

struct MetricsInputStats {
  std::uint64_t odom_samples = 0, odom_non_finite = 0, odom_out_of_order = 0, odom_jumps = 0;
  std::uint64_t stats_samples = 0, stats_dropped_no_name = 0, stats_non_finite = 0;
  std::uint64_t truth_samples = 0, truth_out_of_order = 0, truth_non_finite = 0;
  std::uint64_t target_lists = 0, target_lists_out_of_order = 0;
  std::uint64_t series_points_dropped = 0;   // over max_series_points
};

// Everything the report needs. NaN = no data (written as null / "-").
struct RunMetrics {
  core::MissionState mission_state = core::MissionState::kWaiting;
  bool mission_started = false, mission_ended = false;
  double started_s = kNaN, ended_s = kNaN;   // absolute mission time, s
  std::string end_reason;

  // Table II
  double exploration_time_s = kNaN;
  double flight_distance_m = 0.0;            // integrated odometry
  double flight_distance_truth_m = kNaN;     // sim truth over the same span
  double average_velocity_mps = kNaN;
  double max_speed_odom_mps = 0.0;
  double topo_time_s = kNaN, can_time_s = kNaN, sel_time_s = kNaN;   // wall clock per update
  double topo_cpu_s = kNaN, can_cpu_s = kNaN, sel_cpu_s = kNaN;      // thread CPU time per update
  std::map<std::string, double> column_mean_ms;       // every mapped column with data (wall clock)
  std::map<std::string, double> column_cpu_mean_ms;   // the same columns, thread CPU time
  std::size_t targets_total = 0, found_geometric = 0, found_perception = 0, false_positives = 0;
  double completeness_geometric = kNaN, completeness_perception = kNaN;   // [0, 1]
  double first_target_geometric_s = kNaN, last_target_geometric_s = kNaN;    // since start
  double first_target_perception_s = kNaN, last_target_perception_s = kNaN;

  // Table IV (frontier detection per scan)
  double frontier_mean_ms = kNaN, frontier_std_ms = kNaN, frontier_p50_ms = kNaN, frontier_p95_ms = kNaN,
         frontier_max_ms = kNaN;
  std::uint64_t frontier_count = 0;

  // Safety / truth
  std::uint32_t collisions = 0, velocity_violations = 0, acceleration_violations = 0;
  double truth_max_speed_mps = kNaN;
  double coverage = kNaN;                     // [0, 1], latest
  core::Aabb world_bounds_w;

  // Table III
  std::vector<MemoryColumnSummary> memory_columns;
  std::uint64_t env_total_peak_bytes = 0, mem_total_peak_bytes = 0, process_rss_total_peak_bytes = 0;
  std::vector<MemoryStructure> structures;
  std::vector<ProcessMemory> processes;
  std::vector<CounterSummary> counters;   // by component, then name (core::kProcessCpuMsCounter: see processes)

  std::vector<StageSummary> stages;
  std::vector<ValuePoint> coverage_series;    // fraction
  std::vector<TargetsFoundPoint> targets_series;
  std::vector<TrajectoryPoint> trajectory;
  std::vector<core::TargetTruth> truth_targets;
  std::vector<DetectionMatch> detections;
  MetricsInputStats input;
};

// Cheap figures for the live status line.
struct LiveMetrics {
  double mission_time_s = 0.0;     // since start (0 before)
  double coverage = kNaN;
  std::size_t targets_total = 0, found_geometric = 0, found_perception = 0;
  double distance_m = 0.0;
  double speed_mps = 0.0;
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(MetricsConfig config);

  void onMissionStatus(const core::MissionStatus& status);
  void onOdometry(const core::Odometry& odom);
  void onStats(const core::ComponentStats& stats);
  void onGroundTruth(const core::GroundTruth& truth);
  void onTargets(const core::TargetList& targets);

  [[nodiscard]] LiveMetrics live() const;
  // The full figures as of `now_ns` (mission time; used for the exploration time of a
  // mission that has not ended).
  [[nodiscard]] RunMetrics snapshot(core::TimeNs now_ns) const;
  [[nodiscard]] const MetricsInputStats& inputStats() const { return in_; }
  [[nodiscard]] const MetricsConfig& config() const { return cfg_; }

 private:
  struct StageAcc {
    StageSummary s;
    std::uint64_t base_count = 0;   // folded from previous incarnations
    double base_total_ms = 0.0, base_total_cpu_ms = 0.0;
    std::uint64_t cur_count = 0;
    double cur_mean_ms = 0.0, cur_cpu_mean_ms = 0.0;
  };
  [[nodiscard]] double relTime(core::TimeNs t) const;
  [[nodiscard]] bool inMission(core::TimeNs t) const;
  template <class P>
  void push(std::vector<P>& v, P p);
  [[nodiscard]] std::string columnOf(const std::string& component, const std::string& stage) const;
  void recordTargetsPoint(core::TimeNs t);

  MetricsConfig cfg_;
  core::MissionStatus mission_;
  bool have_mission_ = false;

  std::optional<core::Odometry> last_odom_;
  double distance_m_ = 0.0;
  double max_speed_ = 0.0;
  std::int64_t last_traj_bin_ = 0;   // trajectory_sample_s bin of the last stored trajectory sample
  std::vector<TrajectoryPoint> traj_;

  std::map<std::pair<std::string, std::string>, StageAcc> stages_;
  std::map<std::pair<std::string, std::string>, MemoryStructure> structures_;
  std::map<std::string, ProcessMemory> processes_;
  // Per component: the last sample's process (a new pid or a seq that went back = restarted).
  struct ProcessId {
    std::int32_t pid = 0;
    std::uint32_t seq = 0;
    std::uint64_t cpu_ms = 0;
  };
  std::map<std::string, ProcessId> last_process_;
  struct CounterAcc {
    CounterSummary s;
    std::uint64_t base = 0, current = 0;   // the previous processes' sum, this process's value
  };
  std::map<std::pair<std::string, std::string>, CounterAcc> counters_;

  std::optional<core::GroundTruth> truth_;
  std::optional<core::GroundTruth> truth_baseline_;   // first truth inside the mission
  std::optional<core::TargetList> targets_;
  core::TimeNs last_series_ns_ = std::numeric_limits<core::TimeNs>::min();
  std::vector<ValuePoint> coverage_series_;
  std::vector<TargetsFoundPoint> targets_series_;
  MetricsInputStats in_;
};

}  // namespace slider::ground_station
