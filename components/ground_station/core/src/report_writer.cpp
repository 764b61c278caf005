#include "slider/ground_station/report_writer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "slider/ground_station/json_writer.h"
#include "slider/ground_station/mission_monitor.h"
#include "slider/ground_station/plots.h"

namespace slider::ground_station {

namespace {

constexpr double kMB = 1024.0 * 1024.0;

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string pct(double frac) { return std::isfinite(frac) ? num(100.0 * frac, 1) : "-"; }
std::string mb(std::uint64_t b, int decimals = 2) { return num(static_cast<double>(b) / kMB, decimals); }

std::string cell(const std::string& s) {
  std::string r;
  for (const char c : s) {
    if (c == '|') r += "\\|";
    else if (c == '\n') r += ' ';
    else r += c;
  }
  return r.empty() ? "-" : r;
}

void writeFile(const std::filesystem::path& p, const std::string& content) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("ReportWriter: cannot open " + p.string() + " for writing");
  f << content;
  f.close();
  if (!f) throw std::runtime_error("ReportWriter: error writing " + p.string());
}

void vec3(JsonWriter& j, const core::Vec3& v) {
  j.beginArray().value(v.x()).value(v.y()).value(v.z()).endArray();
}

void series(JsonWriter& j, const std::vector<ValuePoint>& s) {
  j.beginArray();
  for (const auto& p : s) j.beginArray().value(p.t_s).value(p.value).endArray();
  j.endArray();
}

// Compute figures of a run: simulated vs wall time of the mission and CPU per simulated second.
struct ComputeSummary {
  double sim_s = kNaN, wall_s = kNaN, realtime_factor = kNaN;
  double mission_cpu_s = kNaN, cpu_per_sim_s = kNaN;   // every process together
};

ComputeSummary computeSummary(const ReportInput& in) {
  const RunMetrics& m = in.metrics;
  ComputeSummary c;
  if (m.mission_started && std::isfinite(m.started_s) && std::isfinite(m.ended_s)) c.sim_s = m.ended_s - m.started_s;
  c.wall_s = in.mission_wall_s;
  if (c.sim_s > 0 && c.wall_s > 0) c.realtime_factor = c.sim_s / c.wall_s;
  for (const auto& p : m.processes)
    if (std::isfinite(p.mission_cpu_s)) c.mission_cpu_s = (std::isfinite(c.mission_cpu_s) ? c.mission_cpu_s : 0.0) + p.mission_cpu_s;
  if (c.sim_s > 0) c.cpu_per_sim_s = c.mission_cpu_s / c.sim_s;
  return c;
}

}  // namespace

void ReportConfig::validate() const {
  if (runs_dir.empty()) throw std::invalid_argument("ReportConfig.runs_dir must not be empty");
  if (plot_width_px < 400 || plot_width_px > 8000) throw std::invalid_argument("ReportConfig.plot_width_px out of range [400, 8000]");
  if (plot_height_px < 300 || plot_height_px > 8000)
    throw std::invalid_argument("ReportConfig.plot_height_px out of range [300, 8000]");
  if (histogram_bins < 2 || histogram_bins > 500) throw std::invalid_argument("ReportConfig.histogram_bins out of range [2, 500]");
  if (max_health_events_md > 1'000'000) throw std::invalid_argument("ReportConfig.max_health_events_md out of range [0, 1e6]");
}

ReportWriter::ReportWriter(ReportConfig config) : cfg_(std::move(config)) { cfg_.validate(); }

void ReportWriter::validateRunId(const std::string& run_id) {
  if (run_id.empty() || run_id == "." || run_id == ".." || run_id.size() > 200)
    throw std::invalid_argument("ReportInput.run_id invalid: '" + run_id + "'");
  for (const char c : run_id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                    c == '-';
    if (!ok) throw std::invalid_argument("ReportInput.run_id invalid character in '" + run_id + "' (allowed: A-Za-z0-9._-)");
  }
}

std::string ReportWriter::timingPlotName(const StageSummary& s) {
  std::string n = "timing_" + s.component + "_" + s.stage;
  for (char& c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) c = '_';
  return n + ".png";
}

std::string ReportWriter::toJson(const ReportInput& in, const std::vector<std::string>& plots) const {
  const RunMetrics& m = in.metrics;
  JsonWriter j;
  j.beginObject();
  j.field("schema", "slider.run_report/1");
  j.field("run_id", in.run_id);
  j.field("method", in.method);
  j.field("scene", in.scene);
  j.field("git_commit", in.git_commit);
  j.key("config").raw(in.config_json.empty() ? std::string("{}") : in.config_json);

  j.key("mission").beginObject();
  j.field("state", toString(m.mission_state));
  j.field("started", m.mission_started);
  j.field("ended", m.mission_ended);
  j.field("started_s", m.started_s);
  j.field("ended_s", m.ended_s);
  j.field("end_reason", m.end_reason);
  j.endObject();

  j.key("table2").beginObject();
  j.field("exploration_time_s", m.exploration_time_s);
  j.field("flight_distance_m", m.flight_distance_m);
  j.field("flight_distance_truth_m", m.flight_distance_truth_m);
  j.field("average_velocity_mps", m.average_velocity_mps);
  j.field("topo_time_s", m.topo_time_s);
  j.field("can_time_s", m.can_time_s);
  j.field("sel_time_s", m.sel_time_s);
  j.field("topo_cpu_s", m.topo_cpu_s);
  j.field("can_cpu_s", m.can_cpu_s);
  j.field("sel_cpu_s", m.sel_cpu_s);
  j.field("targets_total", static_cast<std::uint64_t>(m.targets_total));
  j.field("targets_found_geometric", static_cast<std::uint64_t>(m.found_geometric));
  j.field("targets_found_perception", static_cast<std::uint64_t>(m.found_perception));
  j.field("completeness_geometric", m.completeness_geometric);
  j.field("completeness_perception", m.completeness_perception);
  j.field("false_positive_detections", static_cast<std::uint64_t>(m.false_positives));
  j.key("column_mean_ms").beginObject();
  for (const auto& [c, v] : m.column_mean_ms) j.field(c, v);
  j.endObject();
  j.key("column_cpu_mean_ms").beginObject();
  for (const auto& [c, v] : m.column_cpu_mean_ms) j.field(c, v);
  j.endObject();
  j.endObject();

  j.key("table3").beginObject();
  j.key("columns").beginArray();
  for (const auto& c : m.memory_columns) {
    j.beginObject();
    j.field("label", c.label);
    j.field("env", c.env);
    j.field("present", c.present);
    j.field("peak_bytes", c.peak_bytes);
    j.field("last_bytes", c.last_bytes);
    j.key("structures").beginArray();
    for (const auto& s : c.matched) j.value(s);
    j.endArray();
    j.endObject();
  }
  j.endArray();
  j.field("env_total_peak_bytes", m.env_total_peak_bytes);
  j.field("mem_total_peak_bytes", m.mem_total_peak_bytes);
  j.field("process_rss_total_peak_bytes", m.process_rss_total_peak_bytes);
  j.endObject();

  j.key("table4").beginObject();
  j.field("frontier_detect_mean_ms", m.frontier_mean_ms);
  j.field("frontier_detect_std_ms", m.frontier_std_ms);
  j.field("frontier_detect_p50_ms", m.frontier_p50_ms);
  j.field("frontier_detect_p95_ms", m.frontier_p95_ms);
  j.field("frontier_detect_max_ms", m.frontier_max_ms);
  j.field("frontier_detect_count", m.frontier_count);
  j.endObject();

  j.key("targets").beginObject();
  j.field("first_geometric_s", m.first_target_geometric_s);
  j.field("last_geometric_s", m.last_target_geometric_s);
  j.field("first_perception_s", m.first_target_perception_s);
  j.field("last_perception_s", m.last_target_perception_s);
  j.key("truth").beginArray();
  for (const auto& t : m.truth_targets) {
    j.beginObject();
    j.field("tag_id", t.tag_id);
    j.key("position_w");
    vec3(j, t.position_w);
    j.field("seen", t.seen);
    j.field("seen_s", t.seen ? core::toSec(t.seen_ns) - (std::isfinite(m.started_s) ? m.started_s : 0.0) : kNaN);
    j.endObject();
  }
  j.endArray();
  j.key("detections").beginArray();
  for (const auto& d : m.detections) {
    j.beginObject();
    j.field("tag_id", d.detection.tag_id);
    j.field("family", d.detection.family);
    j.key("position_w");
    vec3(j, d.detection.position_w);
    j.field("sightings", d.detection.sightings);
    j.field("verdict", toString(d.verdict));
    j.field("error_m", d.error_m);
    j.endObject();
  }
  j.endArray();
  j.endObject();

  j.key("safety").beginObject();
  j.field("collisions", m.collisions);
  j.field("velocity_violations", m.velocity_violations);
  j.field("acceleration_violations", m.acceleration_violations);
  j.field("max_speed_truth_mps", m.truth_max_speed_mps);
  j.field("max_speed_odom_mps", m.max_speed_odom_mps);
  j.field("coverage", m.coverage);
  j.endObject();

  j.key("world_bounds_w");
  if (m.world_bounds_w.empty()) {
    j.null();
  } else {
    j.beginObject().key("min");
    vec3(j, m.world_bounds_w.min);
    j.key("max");
    vec3(j, m.world_bounds_w.max);
    j.endObject();
  }

  j.key("stages").beginArray();
  for (const auto& s : m.stages) {
    j.beginObject();
    j.field("component", s.component);
    j.field("stage", s.stage);
    j.field("column", s.column);
    j.field("count", s.count);
    j.field("mean_ms", s.mean_ms);
    j.field("cpu_mean_ms", s.cpu_mean_ms);
    j.field("p50_ms", s.p50_ms);
    j.field("p95_ms", s.p95_ms);
    j.field("max_ms", s.max_ms);
    j.field("sampled_std_ms", s.sampled_std_ms);
    j.field("restarts", s.restarts);
    j.key("samples_ms").beginArray();
    for (const double v : s.samples_ms) j.value(v);
    j.endArray();
    j.key("series_fields").beginArray();
    for (const char* f : {"t_s", "count", "mean_ms", "p50_ms", "p95_ms", "max_ms", "last_ms", "cpu_mean_ms"}) j.value(f);
    j.endArray();
    j.key("series").beginArray();
    for (const auto& p : s.series)
      j.beginArray()
          .value(p.t_s)
          .value(p.count)
          .value(p.mean_ms)
          .value(p.p50_ms)
          .value(p.p95_ms)
          .value(p.max_ms)
          .value(p.last_ms)
          .value(p.cpu_mean_ms)
          .endArray();
    j.endArray();
    j.endObject();
  }
  j.endArray();

  j.key("memory").beginObject();
  j.key("structures").beginArray();
  for (const auto& s : m.structures) {
    j.beginObject();
    j.field("component", s.component);
    j.field("name", s.name);
    j.field("peak_bytes", s.peak_bytes);
    j.field("last_bytes", s.last_bytes);
    j.key("series");
    series(j, s.series);
    j.endObject();
  }
  j.endArray();
  j.key("processes").beginArray();
  for (const auto& p : m.processes) {
    j.beginObject();
    j.field("component", p.component);
    j.field("peak_rss_bytes", p.peak_rss_bytes);
    j.field("last_rss_bytes", p.last_rss_bytes);
    j.field("peak_cpu_percent", p.peak_cpu_percent);
    j.field("cpu_s", p.cpu_s);
    j.field("mission_cpu_s", p.mission_cpu_s);
    j.key("series");
    series(j, p.series);
    j.endObject();
  }
  j.endArray();
  j.endObject();

  j.key("series").beginObject();
  j.key("coverage");
  series(j, m.coverage_series);
  j.key("targets_found_fields").beginArray().value("t_s").value("geometric").value("perception").endArray();
  j.key("targets_found").beginArray();
  for (const auto& p : m.targets_series)
    j.beginArray().value(p.t_s).value(static_cast<std::uint64_t>(p.geometric)).value(static_cast<std::uint64_t>(p.perception)).endArray();
  j.endArray();
  j.key("trajectory_fields").beginArray();
  for (const char* f : {"t_s", "x_m", "y_m", "z_m", "speed_mps"}) j.value(f);
  j.endArray();
  j.key("trajectory").beginArray();
  for (const auto& p : m.trajectory)
    j.beginArray().value(p.t_s).value(p.position_w.x()).value(p.position_w.y()).value(p.position_w.z()).value(p.speed_mps).endArray();
  j.endArray();
  j.endObject();

  j.key("frontiers").beginArray();
  for (const auto& f : in.frontiers) {
    j.beginObject();
    j.field("id", f.id);
    j.field("type", f.type == core::FrontierType::kCamera ? "camera" : "lidar");
    j.key("centroid_w");
    vec3(j, f.centroid_w);
    j.field("voxels", static_cast<std::uint64_t>(f.size()));
    j.endObject();
  }
  j.endArray();

  j.key("health").beginObject();
  std::uint64_t restarts = 0;
  j.key("components").beginArray();
  for (const auto& h : in.health) {
    restarts += h.restarts;
    j.beginObject();
    j.field("component", h.component);
    j.field("host", h.host);
    j.field("pid", h.pid);
    j.field("seen", h.seen);
    j.field("lost_at_end", h.lost);
    j.field("state", toString(h.state));
    j.field("samples", h.samples);
    j.field("lost_count", h.lost_count);
    j.field("lost_total_s", h.lost_total_s);
    j.field("restarts", h.restarts);
    j.endObject();
  }
  j.endArray();
  j.field("total_restarts", restarts);
  j.key("events").beginArray();
  for (const auto& e : in.health_events) {
    j.beginObject();
    j.field("time_s", core::toSec(e.time_ns));
    j.field("component", e.component);
    j.field("kind", toString(e.kind));
    j.field("detail", e.detail);
    j.endObject();
  }
  j.endArray();
  // The supervisor's count (launch_scripts/lib.sh restarts.log); null when no log was found.
  const SupervisorLog& sv = in.supervisor;
  j.key("supervisor").beginObject();
  j.key("logs").beginArray();
  for (const auto& l : sv.logs_read) j.value(l);
  j.endArray();
  j.key("total_restarts");
  if (sv.logs_read.empty()) j.null();
  else j.value(static_cast<std::uint64_t>(sv.restarts.size()));
  j.key("per_component").beginObject();
  for (const auto& [name, n] : sv.perComponent()) j.field(name, n);
  j.endObject();
  j.key("restarts").beginArray();
  for (const auto& r : sv.restarts) {
    j.beginObject();
    j.field("unix_time_s", r.unix_time_s);
    j.field("component", r.component);
    j.field("exit_code", r.exit_code);
    j.field("log", r.log);
    j.endObject();
  }
  j.endArray();
  j.key("bad_lines").beginArray();
  for (const auto& b : sv.bad_lines) j.value(b);
  j.endArray();
  j.endObject();
  j.endObject();

  const MetricsInputStats& s = m.input;
  j.key("input_stats").beginObject();
  j.field("odom_samples", s.odom_samples);
  j.field("odom_non_finite", s.odom_non_finite);
  j.field("odom_out_of_order", s.odom_out_of_order);
  j.field("odom_jumps", s.odom_jumps);
  j.field("stats_samples", s.stats_samples);
  j.field("stats_dropped_no_name", s.stats_dropped_no_name);
  j.field("stats_non_finite", s.stats_non_finite);
  j.field("truth_samples", s.truth_samples);
  j.field("truth_out_of_order", s.truth_out_of_order);
  j.field("truth_non_finite", s.truth_non_finite);
  j.field("target_lists", s.target_lists);
  j.field("target_lists_out_of_order", s.target_lists_out_of_order);
  j.field("series_points_dropped", s.series_points_dropped);
  j.endObject();

  j.key("counters").beginArray();
  for (const auto& c : m.counters) {
    j.beginObject();
    j.field("component", c.component);
    j.field("name", c.name);
    j.field("value", c.value);
    j.field("processes", c.processes);
    j.endObject();
  }
  j.endArray();

  const ComputeSummary cs = computeSummary(in);
  j.key("compute").beginObject();
  j.field("mission_sim_s", cs.sim_s);
  j.field("mission_wall_s", cs.wall_s);
  j.field("realtime_factor", cs.realtime_factor);
  j.field("mission_cpu_s", cs.mission_cpu_s);
  j.field("cpu_per_sim_s", cs.cpu_per_sim_s);
  j.endObject();

  j.key("traffic").beginObject();
  j.field("wall_s", in.traffic_wall_s);
  j.key("topics").beginArray();
  for (const auto& t : in.traffic) {
    j.beginObject();
    j.field("topic", t.topic);
    j.field("samples", t.samples);
    j.field("bytes", t.bytes);
    j.endObject();
  }
  j.endArray();
  j.endObject();

  j.key("plots").beginArray();
  for (const auto& p : plots) j.value(p);
  j.endArray();
  j.endObject();
  return j.str() + "\n";
}

std::string ReportWriter::toMarkdown(const ReportInput& in, const std::vector<std::string>& plots) const {
  const RunMetrics& m = in.metrics;
  std::ostringstream o;
  const std::string scene = cell(in.scene), method = cell(in.method);
  o << "# Run report `" << in.run_id << "`\n\n";
  o << "- Method: " << method << " · Scene: " << scene << " · Commit: `"
    << (in.git_commit.empty() ? "unknown" : in.git_commit) << "`\n";
  o << "- Mission: " << toString(m.mission_state);
  if (!m.end_reason.empty()) o << " — " << m.end_reason;
  o << "\n\n";

  o << "## Table II — search performance\n\n";
  o << "| Scene | Method | Exp. Tm. (s) | Flt. Dist. (m) | Avg. Vel. (m/s) | Topo. Tm. (s) | Can. Tm. (s) | Sel. Tm. (s) "
       "| Compl. AprilTag (%) | Compl. geometric (%) |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|\n";
  o << "| " << scene << " | " << method << " | " << num(m.exploration_time_s, 2) << " | " << num(m.flight_distance_m, 2)
    << " | " << num(m.average_velocity_mps, 2) << " | " << num(m.topo_time_s, 3) << " | " << num(m.can_time_s, 3) << " | "
    << num(m.sel_time_s, 3) << " | " << pct(m.completeness_perception) << " (" << m.found_perception << "/"
    << m.targets_total << ") | " << pct(m.completeness_geometric) << " (" << m.found_geometric << "/" << m.targets_total
    << ") |\n\n";
  o << "Thread CPU time per update (the wall-clock columns above include waiting for a core on a loaded machine): "
       "Topo. "
    << num(m.topo_cpu_s, 3) << " s, Can. " << num(m.can_cpu_s, 3) << " s, Sel. " << num(m.sel_cpu_s, 3) << " s.\n\n";
  o << "Topo./Can./Sel.: mean wall-clock time per update of the stages mapped to each column (see the stage table); "
       "Compl.: targets found / total (AprilTag: id match within the position tolerance). Flight distance from "
       "odometry; simulator truth: "
    << num(m.flight_distance_truth_m, 2) << " m.\n\n";

  o << "## Table III — memory (MB, peak)\n\n";
  std::string head = "| Scene | Method |", sep = "|---|---|", row = "| " + scene + " | " + method + " |";
  for (const bool env_pass : {true, false}) {
    for (const auto& c : m.memory_columns) {
      if (c.env != env_pass) continue;
      // append() rather than " " + s + " |": GCC 12 warns falsely (-Wrestrict) on the latter.
      head.append(" ").append(cell(c.label)).append(" |");
      sep += "---|";
      row.append(" ").append(c.present ? mb(c.peak_bytes) : std::string("-")).append(" |");
    }
    if (env_pass) {
      head += " Env. Total |";
      sep += "---|";
      row.append(" ").append(mb(m.env_total_peak_bytes)).append(" |");
    }
  }
  head += " Mem. Total | Proc. RSS Total |";
  sep += "---|---|";
  row.append(" ").append(mb(m.mem_total_peak_bytes)).append(" | ").append(mb(m.process_rss_total_peak_bytes, 1)).append(" |");
  o << head << "\n" << sep << "\n" << row << "\n\n";
  o << "Env. Total = sum of the environment-structure columns, Mem. Total = sum of all structure columns (each the "
       "sum of per-structure peaks); Proc. RSS Total = sum of the per-process RSS peaks.\n\n";
  o << "| Process | Peak RSS (MB) | Last RSS (MB) | Peak CPU (%) |\n|---|---|---|---|\n";
  for (const auto& p : m.processes)
    o << "| " << cell(p.component) << " | " << mb(p.peak_rss_bytes, 1) << " | " << mb(p.last_rss_bytes, 1) << " | "
      << num(p.peak_cpu_percent, 1) << " |\n";
  if (m.processes.empty()) o << "| - | - | - | - |\n";
  o << "\n| Structure | Peak (MB) | Last (MB) |\n|---|---|---|\n";
  for (const auto& s : m.structures)
    o << "| " << cell(s.component + "/" + s.name) << " | " << mb(s.peak_bytes, 3) << " | " << mb(s.last_bytes, 3) << " |\n";
  if (m.structures.empty()) o << "| - | - | - |\n";

  o << "\n## Table IV — frontier detection time per scan (ms)\n\n";
  o << "| Method | " << scene << " | p50 | p95 | max | scans |\n|---|---|---|---|---|---|\n";
  o << "| " << method << " | " << num(m.frontier_mean_ms, 2) << " ± " << num(m.frontier_std_ms, 2) << " | "
    << num(m.frontier_p50_ms, 2) << " | " << num(m.frontier_p95_ms, 2) << " | " << num(m.frontier_max_ms, 2) << " | "
    << m.frontier_count << " |\n\n";
  o << "Mean over every scan (from the component's running mean); ± is the std of the per-scan times sampled with "
       "each diag/stats message (diag/stats carries no full sample list); p50/p95 from the component's last report.\n\n";

  o << "## Stage timings\n\nWall clock; CPU: the timing thread's CPU time.\n\n| Component | Stage | Column | Count | Mean (ms) "
       "| CPU mean (ms) | p50 (ms) | p95 (ms) | Max (ms) | Sampled std (ms) | Restarts |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : m.stages)
    o << "| " << cell(s.component) << " | " << cell(s.stage) << " | " << cell(s.column) << " | " << s.count << " | "
      << num(s.mean_ms, 3) << " | " << num(s.cpu_mean_ms, 3) << " | " << num(s.p50_ms, 3) << " | " << num(s.p95_ms, 3)
      << " | " << num(s.max_ms, 3) << " | " << num(s.sampled_std_ms, 3) << " | " << s.restarts << " |\n";
  if (m.stages.empty()) o << "| - | - | - | - | - | - | - | - | - | - | - |\n";

  const ComputeSummary cs = computeSummary(in);
  o << "\n## Compute\n\nMission: " << num(cs.sim_s, 1) << " s of simulated time in " << num(cs.wall_s, 1)
    << " s of wall time (real-time factor " << num(cs.realtime_factor, 2) << "); all processes together "
    << num(cs.cpu_per_sim_s, 3) << " CPU-s per simulated second.\n\n"
       "| Process | CPU in mission (s) | CPU per sim s | Share (%) | CPU whole run (s) |\n|---|---|---|---|---|\n";
  for (const auto& p : m.processes)
    o << "| " << cell(p.component) << " | " << num(p.mission_cpu_s, 1) << " | "
      << num(cs.sim_s > 0 ? p.mission_cpu_s / cs.sim_s : kNaN, 3) << " | "
      << num(cs.mission_cpu_s > 0 ? 100.0 * p.mission_cpu_s / cs.mission_cpu_s : kNaN, 1) << " | " << num(p.cpu_s, 1)
      << " |\n";
  if (m.processes.empty()) o << "| - | - | - | - | - |\n";
  o << "\nCPU = each process's CPU time (every thread) from its diag/stats counter `process.cpu_ms` (restarts "
       "added up); a process that does not publish diag/stats is not in the table.\n";

  o << "\n## Counters\n\nEvery component's diag/stats counters at the end (events such as goals reached, dropped "
       "inputs, rejected messages); a restarted component's processes are added up (processes > 1).\n\n"
       "| Component | Counter | Value | Processes |\n|---|---|---|---|\n";
  for (const auto& c : m.counters)
    o << "| " << cell(c.component) << " | " << cell(c.name) << " | " << c.value << " | " << c.processes << " |\n";
  if (m.counters.empty()) o << "| - | - | - | - |\n";

  o << "\n## Targets\n\n";
  o << "- Found: AprilTag " << m.found_perception << "/" << m.targets_total << ", geometric model " << m.found_geometric
    << "/" << m.targets_total << "; unmatched detections (false positives): " << m.false_positives << "\n";
  o << "- Time to first / last target (s since start): geometric " << num(m.first_target_geometric_s, 1) << " / "
    << num(m.last_target_geometric_s, 1) << ", AprilTag " << num(m.first_target_perception_s, 1) << " / "
    << num(m.last_target_perception_s, 1) << "\n";
  o << "- Final coverage of target-relevant surface: " << pct(m.coverage) << " %\n\n";
  if (!m.detections.empty()) {
    o << "| Detected id | Position (m) | Verdict | Error (m) |\n|---|---|---|---|\n";
    for (const auto& d : m.detections)
      o << "| " << d.detection.tag_id << " | (" << num(d.detection.position_w.x(), 2) << ", "
        << num(d.detection.position_w.y(), 2) << ", " << num(d.detection.position_w.z(), 2) << ") | "
        << toString(d.verdict) << " | " << num(d.error_m, 2) << " |\n";
    o << "\n";
  }

  o << "## Safety\n\n| Collisions | Velocity violations | Acceleration violations | Max speed truth (m/s) | Max speed "
       "odom (m/s) |\n|---|---|---|---|---|\n";
  o << "| " << m.collisions << " | " << m.velocity_violations << " | " << m.acceleration_violations << " | "
    << num(m.truth_max_speed_mps, 2) << " | " << num(m.max_speed_odom_mps, 2) << " |\n\n";

  o << "## Health\n\n| Component | Host | PID | State | Samples | Lost events | Lost total (s) | Restarts | At end |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  std::uint64_t restarts = 0;
  for (const auto& h : in.health) {
    restarts += h.restarts;
    o << "| " << cell(h.component) << " | " << cell(h.host) << " | " << h.pid << " | " << toString(h.state) << " | "
      << h.samples << " | " << h.lost_count << " | " << num(h.lost_total_s, 1) << " | " << h.restarts << " | "
      << (h.lost ? "LOST" : (h.seen ? "ok" : "never seen")) << " |\n";
  }
  if (in.health.empty()) o << "| - | - | - | - | - | - | - | - | - |\n";
  o << "\nRestarts in total: " << restarts << ".\n";
  if (in.supervisor.logs_read.empty()) {
    o << "Supervisor restarts (restarts.log): unknown (no log found).\n";
  } else {
    o << "Supervisor restarts (restarts.log): " << in.supervisor.restarts.size();
    const auto per = in.supervisor.perComponent();
    if (!per.empty()) {
      o << " (";
      bool first = true;
      for (const auto& [name, n] : per) {
        o << (first ? "" : ", ") << cell(name) << " " << n;
        first = false;
      }
      o << ")";
    }
    o << ".\n";
  }
  for (const auto& b : in.supervisor.bad_lines) o << "- restarts.log skipped: " << cell(b) << "\n";
  if (!in.health_events.empty() && cfg_.max_health_events_md > 0) {
    o << "\n| Time (s) | Component | Event | Detail |\n|---|---|---|---|\n";
    std::size_t n = 0;
    for (const auto& e : in.health_events) {
      if (n++ >= cfg_.max_health_events_md) {
        o << "| … | | | " << (in.health_events.size() - cfg_.max_health_events_md) << " more in report.json |\n";
        break;
      }
      o << "| " << num(core::toSec(e.time_ns), 2) << " | " << cell(e.component) << " | " << toString(e.kind) << " | "
        << cell(e.detail) << " |\n";
    }
  }
  const MetricsInputStats& s = m.input;
  o << "\n## Input quality\n\nodometry " << s.odom_samples << " (non-finite " << s.odom_non_finite << ", out of order "
    << s.odom_out_of_order << ", jumps " << s.odom_jumps << "), stats " << s.stats_samples << " (no name "
    << s.stats_dropped_no_name << ", non-finite stages " << s.stats_non_finite << "), truth " << s.truth_samples
    << " (out of order " << s.truth_out_of_order << ", non-finite " << s.truth_non_finite << "), target lists "
    << s.target_lists << " (out of order " << s.target_lists_out_of_order << "), series points dropped "
    << s.series_points_dropped << ".\n";

  if (!in.traffic.empty()) {
    std::uint64_t total = 0;
    for (const auto& t : in.traffic) total += t.bytes;
    const double wall = in.traffic_wall_s;
    o << "\n## Ground station input per topic\n\nSerialized payload received (no RTPS headers, discovery or "
         "retransmissions) over " << num(wall, 1) << " s wall: what crosses the link in a split deployment.\n\n"
         "| Topic | Samples | MB | KB/s (wall) | Share (%) |\n|---|---|---|---|---|\n";
    for (const auto& t : in.traffic)
      o << "| " << cell(t.topic) << " | " << t.samples << " | " << num(static_cast<double>(t.bytes) / 1e6, 3) << " | "
        << (wall > 0 ? num(static_cast<double>(t.bytes) / 1e3 / wall, 2) : std::string("-")) << " | "
        << (total > 0 ? num(100.0 * static_cast<double>(t.bytes) / static_cast<double>(total), 1) : std::string("-"))
        << " |\n";
    o << "| total | | " << num(static_cast<double>(total) / 1e6, 3) << " | "
      << (wall > 0 ? num(static_cast<double>(total) / 1e3 / wall, 2) : std::string("-")) << " | |\n";
  }

  if (!plots.empty()) {
    o << "\n## Plots\n\n";
    for (const auto& p : plots) o << "![" << p << "](" << p << ")\n";
  }
  return o.str();
}

ReportFiles ReportWriter::write(const ReportInput& in) const {
  validateRunId(in.run_id);
  const std::string cfg_err = jsonSyntaxError(in.config_json.empty() ? "{}" : in.config_json);
  if (!cfg_err.empty()) throw std::invalid_argument("ReportInput.config_json: " + cfg_err);
  const std::string_view cj = in.config_json;
  if (!cj.empty() && cj.find_first_not_of(" \t\r\n") != std::string_view::npos &&
      cj[cj.find_first_not_of(" \t\r\n")] != '{')
    throw std::invalid_argument("ReportInput.config_json: must be a JSON object");

  ReportFiles f;
  f.dir = cfg_.runs_dir / in.run_id;
  std::error_code ec;
  std::filesystem::create_directories(f.dir, ec);
  if (ec) throw std::runtime_error("ReportWriter: cannot create " + f.dir.string() + ": " + ec.message());

  std::vector<std::string> names;
  if (cfg_.plots) {
    const cv::Size size(cfg_.plot_width_px, cfg_.plot_height_px);
    auto save = [&](const std::string& name, const cv::Mat& img) {
      const auto p = f.dir / name;
      bool ok = false;
      try {
        ok = cv::imwrite(p.string(), img);
      } catch (const cv::Exception& e) {
        throw std::runtime_error("ReportWriter: cannot write " + p.string() + ": " + e.what());
      }
      if (!ok) throw std::runtime_error("ReportWriter: cannot write " + p.string());
      names.push_back(name);
      f.plots.push_back(p);
    };
    save("top_view.png", plotTopView(in.metrics, in.frontiers, size));
    save("coverage.png", plotCoverage(in.metrics, size));
    save("memory.png", plotMemory(in.metrics, size));
    for (const auto& s : in.metrics.stages)
      if (!cfg_.plot_mapped_stages_only || !s.column.empty())
        save(timingPlotName(s), plotStageTiming(s, size, cfg_.histogram_bins));
  }
  f.json = f.dir / "report.json";
  f.markdown = f.dir / "report.md";
  writeFile(f.json, toJson(in, names));
  writeFile(f.markdown, toMarkdown(in, names));
  return f;
}

}  // namespace slider::ground_station
