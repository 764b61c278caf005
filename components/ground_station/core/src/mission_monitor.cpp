#include "slider/ground_station/mission_monitor.h"

#include <cmath>
#include <stdexcept>

#include "slider/ground_station/target_matching.h"

namespace slider::ground_station {

using core::MissionCommandKind;
using core::MissionState;
using core::PlannerState;

const char* toString(TargetSource s) {
  switch (s) {
    case TargetSource::kGeometric: return "geometric";
    case TargetSource::kPerception: return "perception";
    case TargetSource::kEither: return "either";
  }
  return "?";
}

const char* toString(MissionState s) {
  switch (s) {
    case MissionState::kWaiting: return "waiting";
    case MissionState::kRunning: return "running";
    case MissionState::kPaused: return "paused";
    case MissionState::kReturning: return "returning";
    case MissionState::kFinished: return "finished";
    case MissionState::kAborted: return "aborted";
  }
  return "?";
}

const char* toString(MissionCommandKind k) {
  switch (k) {
    case MissionCommandKind::kStart: return "start";
    case MissionCommandKind::kPause: return "pause";
    case MissionCommandKind::kResume: return "resume";
    case MissionCommandKind::kReturnHome: return "return_home";
    case MissionCommandKind::kAbort: return "abort";
    case MissionCommandKind::kEnd: return "end";
  }
  return "?";
}

namespace {
void require(bool ok, const char* field, const char* range) {
  if (!ok) throw std::invalid_argument(std::string("MissionConfig.") + field + " out of range " + range);
}
}  // namespace

void MissionConfig::validate() const {
  require(std::isfinite(time_limit_s) && time_limit_s >= 0.0 && time_limit_s <= 1e7, "time_limit_s", "[0, 1e7]");
  require(std::isfinite(planner_finished_hold_s) && planner_finished_hold_s >= 0.0 && planner_finished_hold_s <= 600.0,
          "planner_finished_hold_s", "[0, 600]");
  require(std::isfinite(min_mission_time_s) && min_mission_time_s >= 0.0 && min_mission_time_s <= 600.0,
          "min_mission_time_s", "[0, 600]");
  require(std::isfinite(match_tolerance_m) && match_tolerance_m > 0.0 && match_tolerance_m <= 100.0,
          "match_tolerance_m", "(0, 100]");
  require(expected_targets <= 100000, "expected_targets", "[0, 100000]");
  require(static_cast<int>(target_source) <= 2, "target_source", "{geometric, perception, either}");
  require(!issuer.empty(), "issuer", "(non-empty string)");
}

MissionMonitor::MissionMonitor(MissionConfig config) : cfg_(std::move(config)) { cfg_.validate(); }

core::MissionCommand MissionMonitor::make(MissionCommandKind kind, core::TimeNs now_ns, std::string reason) {
  core::MissionCommand c;
  c.stamp_ns = now_ns;
  c.seq = seq_++;
  c.command = kind;
  c.issuer = cfg_.issuer;
  c.reason = std::move(reason);
  return c;
}

void MissionMonitor::end(MissionState final_state, core::TimeNs now_ns, std::string reason) {
  state_ = final_state;
  ended_ns_ = now_ns;
  end_reason_ = std::move(reason);
}

CommandResult MissionMonitor::handleCommand(const core::MissionCommand& cmd, core::TimeNs now_ns) {
  CommandResult r;
  auto reject = [&](std::string why) {
    r.accepted = false;
    r.reason = std::move(why);
    ++stats_.rejected_commands;
    return r;
  };
  if (ended()) return reject(std::string("mission already ") + toString(state_));
  const std::string who = cmd.issuer.empty() ? std::string("operator") : cmd.issuer;
  std::string why = cmd.reason.empty() ? who : who + ": " + cmd.reason;
  switch (cmd.command) {
    case MissionCommandKind::kStart:
      if (state_ != MissionState::kWaiting) return reject(std::string("start while ") + toString(state_));
      state_ = MissionState::kRunning;
      started_ns_ = now_ns;
      break;
    case MissionCommandKind::kPause:
      if (state_ != MissionState::kRunning) return reject(std::string("pause while ") + toString(state_));
      state_ = MissionState::kPaused;
      break;
    case MissionCommandKind::kResume:
      if (state_ != MissionState::kPaused) return reject(std::string("resume while ") + toString(state_));
      state_ = MissionState::kRunning;
      break;
    case MissionCommandKind::kReturnHome:
      if (state_ != MissionState::kRunning && state_ != MissionState::kPaused)
        return reject(std::string("return_home while ") + toString(state_));
      state_ = MissionState::kReturning;
      planner_was_returning_ = false;
      break;
    case MissionCommandKind::kAbort:
      end(MissionState::kAborted, now_ns, "aborted by " + why);
      why = end_reason_;
      break;
    case MissionCommandKind::kEnd:
      if (state_ == MissionState::kWaiting) return reject("end while waiting (use abort)");
      end(MissionState::kFinished, now_ns, "ended by " + why);
      why = end_reason_;
      break;
    default:
      return reject("unknown command kind " + std::to_string(static_cast<int>(cmd.command)));
  }
  r.accepted = true;
  r.to_send.push_back(make(cmd.command, now_ns, why));
  return r;
}

void MissionMonitor::onPlannerStatus(const core::PlannerStatus& status) {
  if (planner_ && status.stamp_ns < planner_->stamp_ns) {
    ++stats_.stale_planner_status;
    return;
  }
  if (status.state == PlannerState::kFinished) {
    if (!planner_finished_since_ns_) planner_finished_since_ns_ = status.stamp_ns;
  } else {
    planner_finished_since_ns_.reset();
  }
  if (state_ == MissionState::kReturning && status.state == PlannerState::kReturning) planner_was_returning_ = true;
  planner_ = status;
}

void MissionMonitor::onGroundTruth(const core::GroundTruth& truth) {
  if (truth_ && truth.stamp_ns < truth_->stamp_ns) {
    ++stats_.stale_truth;
    return;
  }
  truth_ = truth;
}

void MissionMonitor::onTargets(const core::TargetList& targets) {
  if (targets_ && targets.stamp_ns < targets_->stamp_ns) {
    ++stats_.stale_targets;
    return;
  }
  targets_ = targets;
}

std::size_t MissionMonitor::targetsTotal() const {
  if (truth_ && !truth_->targets.empty()) return truth_->targets.size();
  return cfg_.expected_targets;
}

std::size_t MissionMonitor::targetsFound() const {
  if (!truth_ || truth_->targets.empty()) {
    // No ground truth: only perception can count, and only by distinct id.
    if (cfg_.target_source == TargetSource::kGeometric || !targets_) return 0;
    return targets_->targets.size();
  }
  const std::vector<core::TargetDetection> none;
  const TargetMatchResult m =
      matchTargets(truth_->targets, targets_ ? targets_->targets : none, cfg_.match_tolerance_m);
  switch (cfg_.target_source) {
    case TargetSource::kGeometric: return m.geometric;
    case TargetSource::kPerception: return m.perceived;
    case TargetSource::kEither: {
      std::size_t n = 0;
      for (std::size_t i = 0; i < truth_->targets.size(); ++i)
        if (truth_->targets[i].seen || m.truth_perceived[i]) ++n;
      return n;
    }
  }
  return 0;
}

std::vector<core::MissionCommand> MissionMonitor::update(core::TimeNs now_ns) {
  std::vector<core::MissionCommand> out;
  if (state_ == MissionState::kWaiting && cfg_.auto_start) {
    state_ = MissionState::kRunning;
    started_ns_ = now_ns;
    out.push_back(make(MissionCommandKind::kStart, now_ns, "auto start"));
  }
  if (state_ != MissionState::kRunning && state_ != MissionState::kPaused && state_ != MissionState::kReturning)
    return out;

  const double elapsed_s = core::toSec(now_ns - started_ns_);
  const std::size_t total = targetsTotal();
  const std::size_t found = targetsFound();
  const bool all_found = total > 0 && found >= total;
  const std::string tally = std::to_string(found) + "/" + std::to_string(total) + " targets found (" +
                            toString(cfg_.target_source) + ")";

  std::string reason;
  if (cfg_.time_limit_s > 0.0 && elapsed_s >= cfg_.time_limit_s) {
    reason = "time limit " + std::to_string(cfg_.time_limit_s) + " s reached, " + tally;
  } else if (state_ == MissionState::kRunning && cfg_.end_on_all_targets_found && all_found) {
    reason = "all targets found, " + tally;
  } else if (state_ == MissionState::kRunning && cfg_.end_on_planner_finished && planner_finished_since_ns_ &&
             elapsed_s >= cfg_.min_mission_time_s &&
             core::toSec(now_ns - *planner_finished_since_ns_) >= cfg_.planner_finished_hold_s) {
    reason = std::string("planner finished (no frontier cluster left), ") +
             (all_found ? "all " : "only ") + tally;
  } else if (state_ == MissionState::kReturning && planner_was_returning_ && planner_ &&
             (planner_->state == PlannerState::kIdle || planner_->state == PlannerState::kFinished)) {
    reason = "returned home, " + tally;
  }
  if (!reason.empty()) {
    end(MissionState::kFinished, now_ns, reason);
    out.push_back(make(MissionCommandKind::kEnd, now_ns, reason));
  }
  return out;
}

core::MissionStatus MissionMonitor::status(core::TimeNs now_ns) const {
  core::MissionStatus s;
  s.stamp_ns = now_ns;
  s.seq = 0;  // the node numbers what it publishes
  s.state = state_;
  s.started_ns = started_ns_;
  s.ended_ns = ended_ns_;
  s.end_reason = end_reason_;
  return s;
}

}  // namespace slider::ground_station
