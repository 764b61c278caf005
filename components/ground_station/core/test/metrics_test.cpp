#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slider/ground_station/metrics.h"
#include "synthetic_run.h"

namespace slider::ground_station {
namespace {

using test::feedRun;

TEST(Metrics, SyntheticRunMatchesHandComputedTableII) {
  MetricsAccumulator acc{MetricsConfig{}};
  feedRun(acc);
  const RunMetrics m = acc.snapshot(core::fromSec(70.0));
  EXPECT_TRUE(m.mission_ended);
  EXPECT_NEAR(m.exploration_time_s, 60.0, 1e-9);
  EXPECT_NEAR(m.flight_distance_m, 70.0, 1e-6);          // 30 m + 40 m polyline
  EXPECT_NEAR(m.flight_distance_truth_m, 70.0, 1e-6);
  EXPECT_NEAR(m.average_velocity_mps, 70.0 / 60.0, 1e-6);
  EXPECT_NEAR(m.topo_time_s, 0.020, 1e-12);
  EXPECT_NEAR(m.can_time_s, 0.030, 1e-12);
  EXPECT_NEAR(m.sel_time_s, 0.014, 1e-12);
  EXPECT_NEAR(m.frontier_mean_ms, 5.0, 1e-12);
  EXPECT_NEAR(m.frontier_std_ms, 1.0, 1e-12);             // samples alternate 4 / 6 ms
  EXPECT_EQ(m.frontier_count, 70u);
  EXPECT_DOUBLE_EQ(m.frontier_max_ms, 6.0);
  EXPECT_EQ(m.input.odom_jumps, 0u);
}

TEST(Metrics, CompletenessWithMismatchedIdAndOffPositionTarget) {
  MetricsAccumulator acc{MetricsConfig{}};
  feedRun(acc);
  const RunMetrics m = acc.snapshot(core::fromSec(70.0));
  EXPECT_EQ(m.targets_total, 4u);
  EXPECT_EQ(m.found_geometric, 3u);
  EXPECT_EQ(m.found_perception, 2u);   // id 1 exact, id 3 0.3 m off; id 2 2 m off, id 9 unknown
  EXPECT_EQ(m.false_positives, 2u);
  EXPECT_DOUBLE_EQ(m.completeness_geometric, 0.75);
  EXPECT_DOUBLE_EQ(m.completeness_perception, 0.5);
  ASSERT_EQ(m.detections.size(), 4u);
  int unknown = 0, off = 0, matched = 0;
  for (const auto& d : m.detections) {
    if (d.verdict == DetectionVerdict::kUnknownId) { ++unknown; EXPECT_EQ(d.detection.tag_id, 9); }
    if (d.verdict == DetectionVerdict::kOffPosition) { ++off; EXPECT_EQ(d.detection.tag_id, 2); EXPECT_NEAR(d.error_m, 2.0, 1e-9); }
    if (d.verdict == DetectionVerdict::kMatched) ++matched;
  }
  EXPECT_EQ(unknown, 1);
  EXPECT_EQ(off, 1);
  EXPECT_EQ(matched, 2);
  EXPECT_NEAR(m.first_target_geometric_s, 5.0, 1e-9);    // seen at 10 s, start at 5 s
  EXPECT_NEAR(m.last_target_geometric_s, 35.0, 1e-9);
  EXPECT_NEAR(m.first_target_perception_s, 7.0, 1e-9);
  EXPECT_NEAR(m.last_target_perception_s, 40.0, 1e-9);
  // A wider tolerance accepts the 2 m-off detection.
  MetricsConfig wide;
  wide.match_tolerance_m = 2.5;
  MetricsAccumulator acc2{wide};
  feedRun(acc2);
  EXPECT_EQ(acc2.snapshot(core::fromSec(70.0)).found_perception, 3u);
}

TEST(Metrics, MemoryTableIIIAndSafety) {
  MetricsAccumulator acc{MetricsConfig{}};
  feedRun(acc);
  const RunMetrics m = acc.snapshot(core::fromSec(70.0));
  ASSERT_EQ(m.memory_columns.size(), 5u);
  EXPECT_EQ(m.memory_columns[0].label, "Obs. Map");
  EXPECT_EQ(m.memory_columns[0].peak_bytes, 370000u);
  EXPECT_EQ(m.memory_columns[1].peak_bytes, 540000u);
  EXPECT_EQ(m.memory_columns[2].peak_bytes, 500000u);
  EXPECT_FALSE(m.memory_columns[3].present);
  EXPECT_EQ(m.env_total_peak_bytes, 1410000u);
  EXPECT_EQ(m.mem_total_peak_bytes, 1410000u);
  EXPECT_EQ(m.process_rss_total_peak_bytes, 4u * 27u * 1024u * 1024u);
  ASSERT_EQ(m.structures.size(), 3u);
  EXPECT_EQ(m.structures[0].series.size(), 71u);
  EXPECT_EQ(m.collisions, 1u);
  EXPECT_NEAR(m.coverage, 0.8, 1e-12);
  EXPECT_FALSE(m.coverage_series.empty());
  EXPECT_EQ(m.targets_series.back().geometric, 3u);
  EXPECT_EQ(m.targets_series.back().perception, 2u);
  // Every series on one time base: seconds since the mission start (stats from t = 0 s).
  EXPECT_NEAR(m.structures[0].series.front().t_s, -5.0, 1e-9);
  EXPECT_NEAR(m.structures[0].series.back().t_s, 65.0, 1e-9);
  EXPECT_NEAR(m.processes[0].series[6].t_s, 1.0, 1e-9);
  EXPECT_NEAR(m.stages[0].series.front().t_s, -5.0, 1e-9);
  EXPECT_NEAR(m.coverage_series.front().t_s, 0.0, 1e-9);
  EXPECT_NEAR(m.trajectory.front().t_s, 0.0, 1e-9);
  EXPECT_NEAR(m.trajectory.back().t_s, 60.0, 1e-6);
}

TEST(Metrics, ProcessCpuFromTheCounterWithRestartsAddedUp) {
  MetricsAccumulator acc{MetricsConfig{}};
  acc.onMissionStatus(test::missionAt(10.0));   // running since 5 s
  auto sample = [&](double t, std::uint64_t cpu_ms, std::int32_t pid) {
    core::ComponentStats s = test::stats("planner", t, pid);
    s.counters = {{std::string(core::kProcessCpuMsCounter), cpu_ms}, {"planner.goal_new", 3}};
    if (t == 7.0) s.counters.push_back({"planner.goal_reached", 2});   // the first process only
    acc.onStats(s);
  };
  sample(2.0, 1500, 100);   // before the start: whole run only
  sample(6.0, 1900, 100);   // +0.4 s
  sample(7.0, 2400, 100);   // +0.5 s
  sample(8.0, 300, 101);    // restarted: its 0.3 s are new
  sample(9.0, 800, 101);    // +0.5 s
  const RunMetrics m = acc.snapshot(core::fromSec(10.0));
  ASSERT_EQ(m.processes.size(), 1u);
  EXPECT_NEAR(m.processes[0].cpu_s, 1.5 + 0.4 + 0.5 + 0.3 + 0.5, 1e-9);
  EXPECT_NEAR(m.processes[0].mission_cpu_s, 0.4 + 0.5 + 0.3 + 0.5, 1e-9);
  // The other counters: the two processes added up, also one the second process never sent.
  ASSERT_EQ(m.counters.size(), 2u);
  EXPECT_EQ(m.counters[0].name, "planner.goal_new");
  EXPECT_EQ(m.counters[0].value, 6u);
  EXPECT_EQ(m.counters[0].processes, 2u);
  EXPECT_EQ(m.counters[1].name, "planner.goal_reached");
  EXPECT_EQ(m.counters[1].value, 2u);
  // A component that never sends the counter has no CPU figure (NaN, "-" in the report).
  MetricsAccumulator none{MetricsConfig{}};
  core::ComponentStats viewpoint;
  viewpoint.component = "viewpoint";
  none.onStats(viewpoint);
  EXPECT_TRUE(std::isnan(none.snapshot(0).processes.at(0).cpu_s));
}

TEST(Metrics, OnlySamplesInsideTheMissionAreIntegrated) {
  MetricsAccumulator acc{MetricsConfig{}};
  core::Odometry o;
  o.pose_w.position = {0, 0, 0};
  acc.onOdometry(o);   // no mission yet
  o.stamp_ns = core::fromSec(1.0);
  o.pose_w.position = {10, 0, 0};
  acc.onOdometry(o);
  EXPECT_DOUBLE_EQ(acc.live().distance_m, 0.0);
  core::MissionStatus ms;
  ms.state = core::MissionState::kRunning;
  ms.started_ns = core::fromSec(2.0);
  acc.onMissionStatus(ms);
  for (int i = 2; i <= 5; ++i) {   // 3-4-5 triangle legs: (10,0) -> (13,4) -> (13,4) -> (16,8)
    o.stamp_ns = core::fromSec(i);
    o.pose_w.position = i == 2 ? core::Vec3(10, 0, 0) : i <= 4 ? core::Vec3(13, 4, 0) : core::Vec3(16, 8, 0);
    acc.onOdometry(o);
  }
  EXPECT_NEAR(acc.live().distance_m, 10.0, 1e-12);
  ms.state = core::MissionState::kFinished;
  ms.ended_ns = core::fromSec(5.0);
  acc.onMissionStatus(ms);
  o.stamp_ns = core::fromSec(6.0);
  o.pose_w.position = {100, 8, 0};
  acc.onOdometry(o);
  const RunMetrics m = acc.snapshot(core::fromSec(10.0));
  EXPECT_NEAR(m.flight_distance_m, 10.0, 1e-12);
  EXPECT_NEAR(m.exploration_time_s, 3.0, 1e-12);
  EXPECT_NEAR(m.average_velocity_mps, 10.0 / 3.0, 1e-12);
}

TEST(Metrics, BadOdometryIsDroppedAndCounted) {
  MetricsAccumulator acc{MetricsConfig{}};
  core::MissionStatus ms;
  ms.state = core::MissionState::kRunning;
  ms.started_ns = 0;
  acc.onMissionStatus(ms);
  core::Odometry o;
  o.stamp_ns = 0;
  acc.onOdometry(o);
  o.stamp_ns = core::fromSec(1.0);
  o.pose_w.position = {1, 0, 0};
  acc.onOdometry(o);
  o.stamp_ns = core::fromSec(2.0);
  o.pose_w.position = {std::nan(""), 0, 0};
  acc.onOdometry(o);                              // NaN
  o.stamp_ns = core::fromSec(0.5);
  o.pose_w.position = {2, 0, 0};
  acc.onOdometry(o);                              // out of order
  o.stamp_ns = core::fromSec(3.0);
  o.pose_w.position = {500, 0, 0};
  acc.onOdometry(o);                              // 499 m in 2 s: a jump
  o.stamp_ns = core::fromSec(4.0);
  o.pose_w.position = {501, 0, 0};
  acc.onOdometry(o);
  const auto& in = acc.inputStats();
  EXPECT_EQ(in.odom_non_finite, 1u);
  EXPECT_EQ(in.odom_out_of_order, 1u);
  EXPECT_EQ(in.odom_jumps, 1u);
  EXPECT_NEAR(acc.live().distance_m, 2.0, 1e-12);
}

TEST(Metrics, StageTimingsFoldRestartsAndSumColumns) {
  MetricsConfig cfg;
  cfg.stage_columns = {{"viewpoint.generate", "can"}, {"viewpoint.cluster", "can"}, {"topology/topology.update", "topo"}};
  MetricsAccumulator acc{cfg};
  auto st = [](const char* comp, const char* stage, std::uint64_t count, double mean, std::int32_t pid = 1) {
    core::ComponentStats s;
    s.component = comp;
    s.pid = pid;
    core::StageTiming t;
    t.name = stage;
    t.count = count;
    t.mean_ms = t.p50_ms = t.p95_ms = t.max_ms = t.last_ms = mean;
    t.cpu_mean_ms = mean / 2;   // half the wall time on the thread's CPU clock
    s.stages.push_back(t);
    return s;
  };
  acc.onStats(st("topology", "topology.update", 10, 20.0));
  acc.onStats(st("topology", "topology.update", 30, 10.0));
  acc.onStats(st("topology", "topology.update", 10, 40.0, 2));   // restarted: counter back to 10
  acc.onStats(st("other", "topology.update", 5, 1000.0));        // not mapped: component-qualified pattern
  acc.onStats(st("viewpoint", "viewpoint.generate", 4, 2.0));
  acc.onStats(st("viewpoint", "viewpoint.cluster", 4, 3.0));
  core::ComponentStats bad = st("viewpoint", "viewpoint.cluster", 5, std::nan(""));
  acc.onStats(bad);
  core::ComponentStats bad_cpu = st("viewpoint", "viewpoint.cluster", 5, 3.0);
  bad_cpu.stages[0].cpu_mean_ms = std::numeric_limits<double>::infinity();
  acc.onStats(bad_cpu);
  core::ComponentStats anon = st("", "x", 1, 1.0);
  acc.onStats(anon);
  const RunMetrics m = acc.snapshot(0);
  EXPECT_NEAR(m.topo_time_s, (30 * 10.0 + 10 * 40.0) / 40.0 * 1e-3, 1e-12);   // 17.5 ms
  EXPECT_NEAR(m.can_time_s, 0.005, 1e-12);
  EXPECT_TRUE(std::isnan(m.sel_time_s));
  EXPECT_NEAR(m.topo_cpu_s, m.topo_time_s / 2, 1e-12) << "the CPU column folds restarts like the wall one";
  EXPECT_NEAR(m.can_cpu_s, 0.0025, 1e-12);
  EXPECT_TRUE(std::isnan(m.sel_cpu_s));
  EXPECT_EQ(m.input.stats_non_finite, 2u);
  EXPECT_EQ(m.input.stats_dropped_no_name, 1u);
  for (const auto& s : m.stages)
    if (s.component == "topology") {
      EXPECT_EQ(s.count, 40u);
      EXPECT_EQ(s.restarts, 1u);
      EXPECT_DOUBLE_EQ(s.max_ms, 40.0);
    }
}

TEST(Metrics, ConfigValidateNamesTheField) {
  MetricsConfig c;
  c.match_tolerance_m = -1.0;
  try {
    c.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("match_tolerance_m"), std::string::npos);
  }
  MetricsConfig d;
  d.stage_columns.push_back({"", "topo"});
  EXPECT_THROW(d.validate(), std::invalid_argument);
  MetricsConfig e;
  e.max_series_points = 1;
  EXPECT_THROW(MetricsAccumulator{e}, std::invalid_argument);
}

TEST(Metrics, TrajectorySamplesDoNotDependOnTheMissionStart) {
  // One flight (odometry at 50 Hz from t = 10 s) seen by two ground stations whose missions
  // started at 10.00 s and at 10.03 s (a ground-station tick later): the same sim times are
  // stored from the second 0.1 s bin on, 10.10, 10.20, ... (with "0.1 s since the last
  // stored", the second would store 10.04, 10.14, ...).
  auto run = [](double start_s) {
    MetricsAccumulator acc{MetricsConfig{}};
    core::MissionStatus ms;
    ms.state = core::MissionState::kRunning;
    ms.started_ns = core::fromSec(start_s);
    acc.onMissionStatus(ms);
    for (int i = 0; i <= 100; ++i) {
      core::Odometry o;
      o.stamp_ns = core::fromSec(10.0) + core::fromSec(0.02) * i;
      o.pose_w.position = core::Vec3(0.1 * i, 0, 1);
      acc.onOdometry(o);
    }
    std::vector<double> abs_t;
    const RunMetrics m = acc.snapshot(core::fromSec(12.0));
    for (const auto& p : m.trajectory) abs_t.push_back(std::round((p.t_s + start_s) * 1000.0) / 1000.0);
    return abs_t;
  };
  const std::vector<double> a = run(10.0), b = run(10.03);
  ASSERT_EQ(a.size(), 21u);
  ASSERT_EQ(b.size(), 21u);
  EXPECT_DOUBLE_EQ(a[0], 10.0);
  EXPECT_DOUBLE_EQ(b[0], 10.04);
  EXPECT_EQ(std::vector<double>(a.begin() + 1, a.end()), std::vector<double>(b.begin() + 1, b.end()));
  EXPECT_DOUBLE_EQ(b[1], 10.1);
}

TEST(Metrics, SeriesCapIsCounted) {
  MetricsConfig c;
  c.max_series_points = 10;
  c.trajectory_sample_s = 0.0;
  MetricsAccumulator acc{c};
  core::MissionStatus ms;
  ms.state = core::MissionState::kRunning;
  acc.onMissionStatus(ms);
  for (int i = 0; i < 20; ++i) {
    core::Odometry o;
    o.stamp_ns = core::fromSec(i);
    acc.onOdometry(o);
  }
  const RunMetrics m = acc.snapshot(core::fromSec(20.0));
  EXPECT_EQ(m.trajectory.size(), 10u);
  EXPECT_EQ(m.input.series_points_dropped, 10u);
}

}  // namespace
}  // namespace slider::ground_station
