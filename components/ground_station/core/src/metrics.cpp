#include "slider/ground_station/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slider::ground_station {

namespace {

void require(bool ok, const std::string& field, const char* range) {
  if (!ok) throw std::invalid_argument("MetricsConfig." + field + " out of range " + range);
}

bool matchesPattern(const std::string& pattern, const std::string& component, const std::string& name) {
  return pattern == name || pattern == component + "/" + name;
}

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return v.empty() ? kNaN : 0.0;
  double mean = 0.0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size()));
}

std::uint32_t minusBaseline(std::uint32_t now, std::uint32_t base) { return now >= base ? now - base : now; }

}  // namespace

void MetricsConfig::validate() const {
  for (std::size_t i = 0; i < stage_columns.size(); ++i) {
    require(!stage_columns[i].stage.empty(), "stage_columns[" + std::to_string(i) + "].stage", "(non-empty)");
    require(!stage_columns[i].column.empty(), "stage_columns[" + std::to_string(i) + "].column", "(non-empty)");
  }
  for (std::size_t i = 0; i < memory_columns.size(); ++i) {
    require(!memory_columns[i].label.empty(), "memory_columns[" + std::to_string(i) + "].label", "(non-empty)");
    for (const auto& s : memory_columns[i].structures)
      require(!s.empty(), "memory_columns[" + std::to_string(i) + "].structures", "(non-empty names)");
  }
  require(std::isfinite(match_tolerance_m) && match_tolerance_m > 0.0 && match_tolerance_m <= 100.0,
          "match_tolerance_m", "(0, 100]");
  require(std::isfinite(max_plausible_speed_mps) && max_plausible_speed_mps > 0.0 && max_plausible_speed_mps <= 1000.0,
          "max_plausible_speed_mps", "(0, 1000]");
  require(std::isfinite(trajectory_sample_s) && trajectory_sample_s >= 0.0 && trajectory_sample_s <= 60.0,
          "trajectory_sample_s", "[0, 60]");
  require(std::isfinite(series_sample_s) && series_sample_s >= 0.0 && series_sample_s <= 600.0, "series_sample_s",
          "[0, 600]");
  require(max_series_points >= 10 && max_series_points <= 10'000'000, "max_series_points", "[10, 1e7]");
}

MetricsAccumulator::MetricsAccumulator(MetricsConfig config) : cfg_(std::move(config)) { cfg_.validate(); }

double MetricsAccumulator::relTime(core::TimeNs t) const {
  if (have_mission_ && mission_.state != core::MissionState::kWaiting) return core::toSec(t - mission_.started_ns);
  return core::toSec(t);
}

bool MetricsAccumulator::inMission(core::TimeNs t) const {
  if (!have_mission_ || mission_.state == core::MissionState::kWaiting) return false;
  if (t < mission_.started_ns) return false;
  const bool ended = mission_.state == core::MissionState::kFinished || mission_.state == core::MissionState::kAborted;
  return !ended || t <= mission_.ended_ns;
}

template <class P>
void MetricsAccumulator::push(std::vector<P>& v, P p) {
  if (v.size() >= cfg_.max_series_points) {
    ++in_.series_points_dropped;
    return;
  }
  v.push_back(std::move(p));
}

std::string MetricsAccumulator::columnOf(const std::string& component, const std::string& stage) const {
  for (const auto& m : cfg_.stage_columns)
    if (matchesPattern(m.stage, component, stage)) return m.column;
  return {};
}

void MetricsAccumulator::onMissionStatus(const core::MissionStatus& status) {
  mission_ = status;
  have_mission_ = true;
}

void MetricsAccumulator::onOdometry(const core::Odometry& odom) {
  ++in_.odom_samples;
  if (!odom.pose_w.position.allFinite() || !odom.velocity_w.allFinite()) {
    ++in_.odom_non_finite;
    return;
  }
  if (last_odom_ && odom.stamp_ns < last_odom_->stamp_ns) {
    ++in_.odom_out_of_order;
    return;
  }
  if (inMission(odom.stamp_ns)) {
    if (last_odom_ && inMission(last_odom_->stamp_ns)) {
      const double step = (odom.pose_w.position - last_odom_->pose_w.position).norm();
      const double dt = core::toSec(odom.stamp_ns - last_odom_->stamp_ns);
      const bool jump = dt > 0.0 ? step / dt > cfg_.max_plausible_speed_mps : step > 1e-6;
      if (jump) ++in_.odom_jumps;
      else distance_m_ += step;
    }
    const double speed = odom.velocity_w.norm();
    max_speed_ = std::max(max_speed_, speed);
    // The first sample of each trajectory_sample_s bin of sim time (bins from time 0, not from
    // the mission start or the first sample): one flight gives the same series whenever the
    // ground station joined or started the mission.
    const std::int64_t sample_ns = core::fromSec(cfg_.trajectory_sample_s);
    const std::int64_t bin = sample_ns > 0 ? odom.stamp_ns / sample_ns : 0;
    if (traj_.empty() || sample_ns <= 0 || bin != last_traj_bin_) {   // 0: every sample, as configured
      push(traj_, TrajectoryPoint{core::toSec(odom.stamp_ns), odom.pose_w.position, speed});
      last_traj_bin_ = bin;
    }
  }
  last_odom_ = odom;
}

void MetricsAccumulator::onStats(const core::ComponentStats& st) {
  ++in_.stats_samples;
  if (st.component.empty()) {
    ++in_.stats_dropped_no_name;
    return;
  }
  const double t = core::toSec(st.stamp_ns);
  for (const auto& stage : st.stages) {
    if (!std::isfinite(stage.mean_ms) || !std::isfinite(stage.p50_ms) || !std::isfinite(stage.p95_ms) ||
        !std::isfinite(stage.max_ms) || !std::isfinite(stage.last_ms) || !std::isfinite(stage.cpu_mean_ms) ||
        stage.name.empty()) {
      ++in_.stats_non_finite;
      continue;
    }
    auto [it, inserted] = stages_.try_emplace({st.component, stage.name});
    StageAcc& a = it->second;
    if (inserted) {
      a.s.component = st.component;
      a.s.stage = stage.name;
      a.s.column = columnOf(st.component, stage.name);
    }
    if (stage.count < a.cur_count) {   // the component restarted: fold the old totals
      a.base_count += a.cur_count;
      a.base_total_ms += static_cast<double>(a.cur_count) * a.cur_mean_ms;
      a.base_total_cpu_ms += static_cast<double>(a.cur_count) * a.cur_cpu_mean_ms;
      a.cur_count = 0;
      ++a.s.restarts;
    }
    if (stage.count > a.cur_count) push(a.s.samples_ms, stage.last_ms);
    a.cur_count = stage.count;
    a.cur_mean_ms = stage.mean_ms;
    a.cur_cpu_mean_ms = stage.cpu_mean_ms;
    a.s.count = a.base_count + a.cur_count;
    const auto runMean = [&](double base_total, double cur_mean) {
      return a.s.count > 0 ? (base_total + static_cast<double>(a.cur_count) * cur_mean) / static_cast<double>(a.s.count)
                           : kNaN;
    };
    a.s.mean_ms = runMean(a.base_total_ms, a.cur_mean_ms);
    a.s.cpu_mean_ms = runMean(a.base_total_cpu_ms, a.cur_cpu_mean_ms);
    a.s.p50_ms = stage.p50_ms;
    a.s.p95_ms = stage.p95_ms;
    a.s.max_ms = std::isnan(a.s.max_ms) ? stage.max_ms : std::max(a.s.max_ms, stage.max_ms);
    push(a.s.series, StageSeriesPoint{t, a.s.count, a.s.mean_ms, stage.p50_ms, stage.p95_ms, stage.max_ms, stage.last_ms,
                                      a.s.cpu_mean_ms});
  }
  for (const auto& m : st.memory_bytes) {
    if (m.name.empty()) continue;
    auto [it, inserted] = structures_.try_emplace({st.component, m.name});
    MemoryStructure& s = it->second;
    if (inserted) {
      s.component = st.component;
      s.name = m.name;
    }
    s.peak_bytes = std::max(s.peak_bytes, m.value);
    s.last_bytes = m.value;
    push(s.series, ValuePoint{t, static_cast<double>(m.value)});
  }
  auto [pit, pinserted] = processes_.try_emplace(st.component);
  ProcessMemory& p = pit->second;
  if (pinserted) p.component = st.component;
  p.peak_rss_bytes = std::max({p.peak_rss_bytes, st.rss_bytes, st.peak_rss_bytes});
  p.last_rss_bytes = st.rss_bytes;
  if (std::isfinite(st.cpu_percent)) p.peak_cpu_percent = std::max(p.peak_cpu_percent, st.cpu_percent);
  auto [lit, first] = last_process_.try_emplace(st.component);
  ProcessId& last = lit->second;
  const bool restarted = !first && (st.pid != last.pid || st.seq < last.seq);
  last.pid = st.pid;
  last.seq = st.seq;
  if (restarted)   // every counter of the old process is kept, whether or not the new one has it yet
    for (auto it = counters_.lower_bound({st.component, ""}); it != counters_.end() && it->first.first == st.component; ++it) {
      it->second.base += it->second.current;
      it->second.current = 0;
      ++it->second.s.processes;
    }
  for (const auto& c : st.counters) {
    if (c.name.empty()) continue;
    if (c.name == core::kProcessCpuMsCounter) {
      // A restarted process's whole count is new CPU time.
      const std::uint64_t delta_ms = restarted || c.value < last.cpu_ms ? c.value : c.value - last.cpu_ms;
      last.cpu_ms = c.value;
      if (std::isnan(p.cpu_s)) p.cpu_s = 0.0, p.mission_cpu_s = 0.0;
      p.cpu_s += static_cast<double>(delta_ms) / 1000.0;
      // The CPU since the previous sample counts for the mission when this sample is inside it
      // (the first sample after the start carries up to one stats period from before it).
      if (!first && inMission(st.stamp_ns)) p.mission_cpu_s += static_cast<double>(delta_ms) / 1000.0;
      continue;
    }
    auto [cit, cnew] = counters_.try_emplace({st.component, c.name});
    CounterAcc& a = cit->second;
    if (cnew) {
      a.s.component = st.component;
      a.s.name = c.name;
    }
    a.current = c.value;
    a.s.value = a.base + a.current;
  }
  push(p.series, ValuePoint{t, static_cast<double>(st.rss_bytes)});
}

void MetricsAccumulator::recordTargetsPoint(core::TimeNs t) {
  const std::vector<core::TargetTruth> no_truth;
  const std::vector<core::TargetDetection> no_det;
  const TargetMatchResult m = matchTargets(truth_ ? truth_->targets : no_truth, targets_ ? targets_->targets : no_det,
                                           cfg_.match_tolerance_m);
  push(targets_series_, TargetsFoundPoint{core::toSec(t), m.geometric, m.perceived});
}

void MetricsAccumulator::onGroundTruth(const core::GroundTruth& truth) {
  ++in_.truth_samples;
  if (!std::isfinite(truth.coverage) || !std::isfinite(truth.distance_m)) {
    ++in_.truth_non_finite;
    return;
  }
  if (truth_ && truth.stamp_ns < truth_->stamp_ns) {
    ++in_.truth_out_of_order;
    return;
  }
  std::size_t prev_geo = 0;
  if (truth_)
    for (const auto& t : truth_->targets) prev_geo += t.seen ? 1 : 0;
  truth_ = truth;
  if (!inMission(truth.stamp_ns)) return;
  if (!truth_baseline_) truth_baseline_ = truth;
  std::size_t geo = 0;
  for (const auto& t : truth.targets) geo += t.seen ? 1 : 0;
  if (coverage_series_.empty() || core::toSec(truth.stamp_ns - last_series_ns_) >= cfg_.series_sample_s ||
      geo != prev_geo) {
    push(coverage_series_, ValuePoint{core::toSec(truth.stamp_ns), truth.coverage});
    recordTargetsPoint(truth.stamp_ns);
    last_series_ns_ = truth.stamp_ns;
  }
}

void MetricsAccumulator::onTargets(const core::TargetList& targets) {
  ++in_.target_lists;
  if (targets_ && targets.stamp_ns < targets_->stamp_ns) {
    ++in_.target_lists_out_of_order;
    return;
  }
  const std::size_t before = targets_series_.empty() ? 0 : targets_series_.back().perception;
  targets_ = targets;
  if (!inMission(targets.stamp_ns) || !truth_) return;
  const TargetMatchResult m = matchTargets(truth_->targets, targets.targets, cfg_.match_tolerance_m);
  if (m.perceived != before) recordTargetsPoint(targets.stamp_ns);
}

LiveMetrics MetricsAccumulator::live() const {
  LiveMetrics l;
  if (have_mission_ && mission_.state != core::MissionState::kWaiting && last_odom_)
    l.mission_time_s = std::max(0.0, relTime(last_odom_->stamp_ns));
  l.distance_m = distance_m_;
  if (last_odom_) l.speed_mps = last_odom_->velocity_w.norm();
  if (truth_) {
    l.coverage = truth_->coverage;
    l.targets_total = truth_->targets.size();
    const std::vector<core::TargetDetection> none;
    const TargetMatchResult m = matchTargets(truth_->targets, targets_ ? targets_->targets : none, cfg_.match_tolerance_m);
    l.found_geometric = m.geometric;
    l.found_perception = m.perceived;
  } else if (targets_) {
    l.found_perception = targets_->targets.size();
  }
  return l;
}

RunMetrics MetricsAccumulator::snapshot(core::TimeNs now_ns) const {
  RunMetrics r;
  r.input = in_;
  if (have_mission_) {
    r.mission_state = mission_.state;
    r.mission_started = mission_.state != core::MissionState::kWaiting;
    r.mission_ended = mission_.state == core::MissionState::kFinished || mission_.state == core::MissionState::kAborted;
    r.end_reason = mission_.end_reason;
    if (r.mission_started) {
      r.started_s = core::toSec(mission_.started_ns);
      if (r.mission_ended) r.ended_s = core::toSec(mission_.ended_ns);
      const core::TimeNs end_ns = r.mission_ended ? mission_.ended_ns : now_ns;
      r.exploration_time_s = std::max(0.0, core::toSec(end_ns - mission_.started_ns));
    }
  }
  r.flight_distance_m = distance_m_;
  r.max_speed_odom_mps = max_speed_;
  if (r.exploration_time_s > 0.0) r.average_velocity_mps = distance_m_ / r.exploration_time_s;
  r.trajectory = traj_;

  // Stage timings and columns.
  const StageSummary* frontier_single = nullptr;
  int frontier_stages = 0;
  for (const auto& [key, a] : stages_) {
    r.stages.push_back(a.s);
    StageSummary& s = r.stages.back();
    s.sampled_std_ms = stddev(s.samples_ms);
    if (s.column.empty() || s.count == 0) continue;
    r.column_mean_ms[s.column] += s.mean_ms;
    r.column_cpu_mean_ms[s.column] += s.cpu_mean_ms;
    if (s.column == "frontier") {
      ++frontier_stages;
      frontier_single = &a.s;
      r.frontier_count = std::max(r.frontier_count, s.count);
      r.frontier_max_ms = std::isnan(r.frontier_max_ms) ? s.max_ms : r.frontier_max_ms + s.max_ms;
    }
  }
  auto col_s = [&](const std::map<std::string, double>& cols, const char* c) {
    const auto it = cols.find(c);
    return it == cols.end() ? kNaN : it->second * 1e-3;
  };
  r.topo_time_s = col_s(r.column_mean_ms, "topo");
  r.can_time_s = col_s(r.column_mean_ms, "can");
  r.sel_time_s = col_s(r.column_mean_ms, "sel");
  r.topo_cpu_s = col_s(r.column_cpu_mean_ms, "topo");
  r.can_cpu_s = col_s(r.column_cpu_mean_ms, "can");
  r.sel_cpu_s = col_s(r.column_cpu_mean_ms, "sel");
  if (frontier_stages > 0) {
    r.frontier_mean_ms = r.column_mean_ms["frontier"];
    if (frontier_stages == 1) {
      r.frontier_std_ms = stddev(frontier_single->samples_ms);
      r.frontier_p50_ms = frontier_single->p50_ms;
      r.frontier_p95_ms = frontier_single->p95_ms;
    }
  }

  // Targets and truth.
  if (truth_) {
    r.truth_targets = truth_->targets;
    r.world_bounds_w = truth_->world_bounds_w;
    r.coverage = truth_->coverage;
    r.truth_max_speed_mps = truth_->max_speed_mps;
    const core::GroundTruth& b = truth_baseline_ ? *truth_baseline_ : *truth_;
    if (truth_baseline_) r.flight_distance_truth_m = truth_->distance_m - b.distance_m;
    r.collisions = truth_baseline_ ? minusBaseline(truth_->collisions, b.collisions) : truth_->collisions;
    r.velocity_violations =
        truth_baseline_ ? minusBaseline(truth_->velocity_violations, b.velocity_violations) : truth_->velocity_violations;
    r.acceleration_violations = truth_baseline_
                                    ? minusBaseline(truth_->acceleration_violations, b.acceleration_violations)
                                    : truth_->acceleration_violations;
  }
  const std::vector<core::TargetDetection> none;
  const TargetMatchResult m = matchTargets(r.truth_targets, targets_ ? targets_->targets : none, cfg_.match_tolerance_m);
  r.detections = m.detections;
  r.targets_total = r.truth_targets.size();
  r.found_geometric = m.geometric;
  r.found_perception = m.perceived;
  r.false_positives = m.false_positives;
  if (r.targets_total > 0) {
    r.completeness_geometric = static_cast<double>(m.geometric) / static_cast<double>(r.targets_total);
    r.completeness_perception = static_cast<double>(m.perceived) / static_cast<double>(r.targets_total);
  }
  for (std::size_t i = 0; i < r.truth_targets.size(); ++i) {
    const auto& t = r.truth_targets[i];
    if (t.seen) {
      const double ts = relTime(t.seen_ns);
      r.first_target_geometric_s = std::isnan(r.first_target_geometric_s) ? ts : std::min(r.first_target_geometric_s, ts);
      r.last_target_geometric_s = std::isnan(r.last_target_geometric_s) ? ts : std::max(r.last_target_geometric_s, ts);
    }
    if (m.truth_perceived[i]) {
      const double ts = relTime(m.truth_perceived_ns[i]);
      r.first_target_perception_s =
          std::isnan(r.first_target_perception_s) ? ts : std::min(r.first_target_perception_s, ts);
      r.last_target_perception_s = std::isnan(r.last_target_perception_s) ? ts : std::max(r.last_target_perception_s, ts);
    }
  }
  r.coverage_series = coverage_series_;
  r.targets_series = targets_series_;
  // Series are stored on absolute mission time; the report uses time since the start.
  const double t0 = (have_mission_ && mission_.state != core::MissionState::kWaiting) ? core::toSec(mission_.started_ns) : 0.0;
  for (auto& p : r.trajectory) p.t_s -= t0;
  for (auto& p : r.coverage_series) p.t_s -= t0;
  for (auto& p : r.targets_series) p.t_s -= t0;
  for (auto& s : r.stages)
    for (auto& p : s.series) p.t_s -= t0;

  for (const auto& [key, c] : counters_) r.counters.push_back(c.s);

  // Memory.
  for (const auto& [key, s] : structures_) {
    r.structures.push_back(s);
    for (auto& p : r.structures.back().series) p.t_s -= t0;
  }
  for (const auto& [key, p] : processes_) {
    r.processes.push_back(p);
    for (auto& v : r.processes.back().series) v.t_s -= t0;
    r.process_rss_total_peak_bytes += p.peak_rss_bytes;
  }
  for (const auto& col : cfg_.memory_columns) {
    MemoryColumnSummary c;
    c.label = col.label;
    c.env = col.env;
    for (const auto& s : r.structures) {
      const bool hit = std::any_of(col.structures.begin(), col.structures.end(),
                                   [&](const std::string& p) { return matchesPattern(p, s.component, s.name); });
      if (!hit) continue;
      c.present = true;
      c.peak_bytes += s.peak_bytes;
      c.last_bytes += s.last_bytes;
      c.matched.push_back(s.component + "/" + s.name);
    }
    if (c.env) r.env_total_peak_bytes += c.peak_bytes;
    r.mem_total_peak_bytes += c.peak_bytes;
    r.memory_columns.push_back(std::move(c));
  }
  return r;
}

}  // namespace slider::ground_station
