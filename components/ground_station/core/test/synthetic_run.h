#pragma once
// A synthetic, hand-checkable mission stream shared by the tests and the benchmark.
//
// Mission: start at t = 5 s, end at t = 65 s (exploration time 60 s).
// Odometry at 10 Hz along the polyline (0,0,1) -> (30,0,1) -> (30,40,1) flown at 1.25 m/s
// (30 m + 40 m = 70 m in 56 s, from t = 5 s to t = 61 s), then hovering until 65 s.
// Distance = 70 m, average velocity 70 / 60 m/s.
// Ground truth: 4 targets (ids 1..4), ids 1, 2, 3 seen at t = 10, 20, 40 s; coverage ramps
// linearly to 0.8 at the end; one collision during the mission.
// Perception: id 1 exact (matched), id 2 two metres off (off position), id 9 (unknown id),
// id 3 0.3 m off (matched) -> 2 / 4 perceived.
// Stats (1 Hz) from frontier ("frontier.detect": every update 4 or 6 ms alternately),
// topology ("topology.update": mean 20 ms), viewpoint ("viewpoint.update": 30 ms),
// planner ("planner.select": 14 ms), memory structures frontier.m_obs / t_hist / m_hist.
#include <cmath>
#include <vector>

#include "slider/core/diag.h"
#include "slider/core/frontier.h"
#include "slider/core/mission.h"
#include "slider/core/sensor.h"
#include "slider/core/targets.h"
#include "slider/core/truth.h"
#include "slider/ground_station/health_monitor.h"
#include "slider/ground_station/metrics.h"

namespace slider::ground_station::test {

inline constexpr core::TimeNs kStart = 5 * core::kNsPerSec;
inline constexpr core::TimeNs kEnd = 65 * core::kNsPerSec;

inline core::Vec3 polylineAt(double t_s) {
  const double v = 1.25;
  const double s = std::clamp((t_s - 5.0) * v, 0.0, 70.0);
  if (s <= 30.0) return {s, 0.0, 1.0};
  return {30.0, s - 30.0, 1.0};
}

inline std::vector<core::TargetTruth> truthTargets(double t_s) {
  std::vector<core::TargetTruth> t(4);
  const double seen_at[4] = {10.0, 20.0, 40.0, -1.0};
  const core::Vec3 pos[4] = {{5, 2, 1}, {28, 3, 1.5}, {31, 20, 2}, {10, 35, 1}};
  for (int i = 0; i < 4; ++i) {
    t[static_cast<std::size_t>(i)].tag_id = i + 1;
    t[static_cast<std::size_t>(i)].position_w = pos[i];
    if (seen_at[i] > 0 && t_s >= seen_at[i]) {
      t[static_cast<std::size_t>(i)].seen = true;
      t[static_cast<std::size_t>(i)].seen_ns = core::fromSec(seen_at[i]);
    }
  }
  return t;
}

inline core::TargetList perceived(double t_s) {
  core::TargetList l;
  l.stamp_ns = core::fromSec(t_s);
  auto add = [&](int id, core::Vec3 p, double first_s) {
    if (t_s < first_s) return;
    core::TargetDetection d;
    d.tag_id = id;
    d.position_w = p;
    d.first_seen_ns = core::fromSec(first_s);
    d.sightings = 5;
    l.targets.push_back(d);
  };
  add(1, {5, 2, 1}, 12.0);
  add(2, {28, 5, 1.5}, 22.0);     // 2 m off
  add(9, {0, 0, 0}, 30.0);        // unknown id
  add(3, {31, 20.3, 2}, 45.0);    // 0.3 m off
  return l;
}

inline core::ComponentStats stats(const std::string& component, double t_s, std::int32_t pid = 100) {
  core::ComponentStats s;
  s.stamp_ns = core::fromSec(t_s);
  s.component = component;
  s.host = "sim-host";
  s.pid = pid;
  s.state = core::ComponentState::kRunning;
  s.cpu_percent = 10.0;
  const auto n = static_cast<std::uint64_t>(t_s);   // one update per second
  s.rss_bytes = (20 + n / 10) * 1024 * 1024;
  s.peak_rss_bytes = s.rss_bytes;
  s.counters.push_back({std::string(core::kProcessCpuMsCounter), 100 * n});   // 10 % of a core
  core::StageTiming st;
  st.count = n;
  if (component == "frontier") {
    st.name = "frontier.detect";
    st.mean_ms = 5.0;
    st.p50_ms = 5.0;
    st.p95_ms = 6.0;
    st.max_ms = 6.0;
    st.last_ms = (n % 2 == 0) ? 4.0 : 6.0;
    s.memory_bytes = {{"frontier.m_obs", 300000 + 1000 * n}, {"frontier.t_hist", 400000 + 2000 * n},
                      {"frontier.m_hist", 500000}};
  } else if (component == "topology") {
    st.name = "topology.update";
    st.mean_ms = st.p50_ms = st.last_ms = 20.0;
    st.p95_ms = st.max_ms = 25.0;
  } else if (component == "viewpoint") {
    st.name = "viewpoint.update";
    st.mean_ms = st.p50_ms = st.last_ms = 30.0;
    st.p95_ms = st.max_ms = 35.0;
  } else if (component == "planner") {
    st.name = "planner.select";
    st.mean_ms = st.p50_ms = st.last_ms = 14.0;
    st.p95_ms = st.max_ms = 18.0;
  }
  st.cpu_mean_ms = 0.8 * st.mean_ms;   // a fifth of each update spent waiting for a core
  s.stages.push_back(st);
  return s;
}

inline core::MissionStatus missionAt(double t_s) {
  core::MissionStatus m;
  m.stamp_ns = core::fromSec(t_s);
  if (t_s < 5.0) return m;
  m.started_ns = kStart;
  m.state = core::MissionState::kRunning;
  if (t_s >= 65.0) {
    m.state = core::MissionState::kFinished;
    m.ended_ns = kEnd;
    m.end_reason = "planner finished (no frontier cluster left)";
  }
  return m;
}

// Feeds the whole stream (0 .. 70 s) into `acc` (and `health`, if given; arrival = stamp).
inline void feedRun(MetricsAccumulator& acc, HealthMonitor* health = nullptr) {
  core::MissionState last = core::MissionState::kWaiting;
  for (int k = 0; k <= 700; ++k) {
    const double t = 0.1 * k;
    const core::TimeNs ns = core::fromSec(t);
    const core::MissionStatus ms = missionAt(t);
    if (k == 0 || ms.state != last) acc.onMissionStatus(ms);
    last = ms.state;
    core::Odometry o;
    o.stamp_ns = ns;
    o.pose_w.position = polylineAt(t);
    o.velocity_w = (t > 5.0 && t < 61.0) ? core::Vec3(t < 29.0 ? 1.25 : 0.0, t < 29.0 ? 0.0 : 1.25, 0.0)
                                         : core::Vec3::Zero();
    acc.onOdometry(o);
    if (k % 2 == 0) {   // truth at 5 Hz
      core::GroundTruth g;
      g.stamp_ns = ns;
      g.targets = truthTargets(t);
      g.coverage = 0.8 * std::clamp((t - 5.0) / 60.0, 0.0, 1.0);
      g.collisions = t >= 30.0 ? 1 : 0;
      g.distance_m = (polylineAt(t) - polylineAt(0)).lpNorm<1>();   // L1 length along the axis-aligned path
      g.max_speed_mps = 1.25;
      g.world_bounds_w.extend(core::Vec3(-5, -5, 0));
      g.world_bounds_w.extend(core::Vec3(40, 45, 4));
      acc.onGroundTruth(g);
    }
    if (k % 10 == 0) {   // 1 Hz stats and target list
      acc.onTargets(perceived(t));
      for (const char* c : {"frontier", "topology", "viewpoint", "planner"}) {
        const auto st = stats(c, t);
        acc.onStats(st);
        if (health) health->onStats(st, ns);
      }
      if (health) health->update(ns);
    }
  }
}

inline std::vector<core::FrontierCluster> someFrontiers() {
  std::vector<core::FrontierCluster> f(3);
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i].id = static_cast<std::uint32_t>(i + 1);
    f[i].centroid_w = core::Vec3(35.0, 10.0 + 10.0 * static_cast<double>(i), 1.0);
  }
  return f;
}

}  // namespace slider::ground_station::test
