// Ground-station core benchmark: ingest cost per message and report-writing time for a
// long synthetic mission (30 min at 10 Hz odometry / 5 Hz truth / 1 Hz stats from 8
// components). Figures go to <out>/ground_station_bench.json (default bench_results/).
//   ground_station_bench [--out DIR] [--minutes N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "slider/ground_station/health_monitor.h"
#include "slider/ground_station/metrics.h"
#include "slider/ground_station/mission_monitor.h"
#include "slider/ground_station/report_writer.h"
#include "slider/ground_station/status_line.h"

namespace gs = slider::ground_station;
namespace core = slider::core;
using Clock = std::chrono::steady_clock;

namespace {
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "bench_results";
  double minutes = 30.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--minutes" && i + 1 < argc) minutes = std::stod(argv[++i]);
    else {
      std::cerr << "usage: ground_station_bench [--out DIR] [--minutes N]\n";
      return 2;
    }
  }
  const int steps = static_cast<int>(minutes * 60.0 * 10.0);
  const char* comps[] = {"sim", "sliding_map", "frontier", "viewpoint", "topology", "planner", "perception", "ground_station"};

  gs::MetricsAccumulator acc{gs::MetricsConfig{}};
  gs::HealthMonitor health{gs::HealthConfig{}};
  gs::MissionMonitor mission{gs::MissionConfig{}};
  mission.handleCommand(core::MissionCommand{}, 0);
  acc.onMissionStatus(mission.status(0));

  double odom_ms = 0, truth_ms = 0, stats_ms = 0, status_ms = 0;
  std::uint64_t n_odom = 0, n_truth = 0, n_stats = 0, n_status = 0;
  std::string line;
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.1 * k;
    const core::TimeNs ns = core::fromSec(t);
    core::Odometry o;
    o.stamp_ns = ns;
    o.pose_w.position = {40.0 * std::cos(0.01 * t), 30.0 * std::sin(0.013 * t), 1.5};
    o.velocity_w = {-0.4 * std::sin(0.01 * t), 0.39 * std::cos(0.013 * t), 0.0};
    auto t0 = Clock::now();
    acc.onOdometry(o);
    odom_ms += msSince(t0);
    ++n_odom;
    if (k % 2 == 0) {
      core::GroundTruth g;
      g.stamp_ns = ns;
      g.coverage = std::min(1.0, t / (minutes * 60.0));
      for (int i = 0; i < 16; ++i) {
        core::TargetTruth tt;
        tt.tag_id = i;
        tt.position_w = {3.0 * i, 2.0 * i, 1.0};
        tt.seen = t > 100.0 * i;
        tt.seen_ns = core::fromSec(100.0 * i);
        g.targets.push_back(tt);
      }
      t0 = Clock::now();
      acc.onGroundTruth(g);
      mission.onGroundTruth(g);
      truth_ms += msSince(t0);
      ++n_truth;
    }
    if (k % 10 == 0) {
      for (const char* c : comps) {
        core::ComponentStats s;
        s.stamp_ns = ns;
        s.component = c;
        s.pid = 1000;
        s.rss_bytes = 30u << 20;
        for (int st = 0; st < 4; ++st) {
          core::StageTiming tm;
          tm.name = std::string(c) + ".stage" + std::to_string(st);
          tm.count = static_cast<std::uint64_t>(k);
          tm.mean_ms = tm.p50_ms = tm.last_ms = 1.0 + st;
          tm.p95_ms = tm.max_ms = 2.0 + st;
          s.stages.push_back(tm);
        }
        s.memory_bytes = {{"a", 1000u + static_cast<std::uint64_t>(k)}, {"b", 2000}};
        t0 = Clock::now();
        acc.onStats(s);
        health.onStats(s, ns);
        stats_ms += msSince(t0);
        ++n_stats;
      }
      t0 = Clock::now();
      health.update(ns);
      mission.update(ns);
      line = gs::formatStatusLine(mission.status(ns), acc.live(), health.components(), ns);
      status_ms += msSince(t0);
      ++n_status;
    }
  }
  auto t0 = Clock::now();
  const gs::RunMetrics m = acc.snapshot(core::fromSec(0.1 * steps));
  const double snapshot_ms = msSince(t0);

  gs::ReportConfig rc;
  rc.runs_dir = out / "ground_station_bench_runs";
  rc.plot_mapped_stages_only = false;
  const gs::ReportWriter writer{rc};
  gs::ReportInput in;
  in.run_id = "bench";
  in.scene = "synthetic";
  in.metrics = m;
  in.health = health.components();
  t0 = Clock::now();
  const gs::ReportFiles files = writer.write(in);
  const double report_ms = msSince(t0);

  nlohmann::json j;
  j["bench"] = "ground_station_core";
  j["mission_minutes"] = minutes;
  j["odometry_us_per_msg"] = 1e3 * odom_ms / static_cast<double>(n_odom);
  j["truth_us_per_msg"] = 1e3 * truth_ms / static_cast<double>(n_truth);
  j["stats_us_per_msg"] = 1e3 * stats_ms / static_cast<double>(n_stats);
  j["status_update_us"] = 1e3 * status_ms / static_cast<double>(n_status);
  j["snapshot_ms"] = snapshot_ms;
  j["report_write_ms"] = report_ms;
  j["report_plots"] = files.plots.size();
  j["report_json_bytes"] = std::filesystem::file_size(files.json);
  j["trajectory_points"] = m.trajectory.size();
  std::filesystem::create_directories(out);
  std::ofstream(out / "ground_station_bench.json") << j.dump(2) << "\n";
  std::cout << j.dump(2) << "\nlast status line: " << line << "\n";
  return 0;
}
