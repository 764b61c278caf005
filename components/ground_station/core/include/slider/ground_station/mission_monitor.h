#pragma once
// Mission state machine and end-of-mission detection.
//
//   waiting --start--> running --pause--> paused --resume--> running
//                        |  \--return_home--> returning --end / planner done--> finished
//                        |--end / planner finished / all targets found / time limit--> finished
//   any non-terminal state --abort--> aborted          (finished, aborted: terminal)
//
// Time is always an argument (mission time, ns); the monitor never reads a clock.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slider/core/mission.h"
#include "slider/core/planning.h"
#include "slider/core/targets.h"
#include "slider/core/truth.h"

namespace slider::ground_station {

enum class TargetSource : std::uint8_t {
  kGeometric = 0,   // GroundTruth::targets[i].seen (the paper's geometric observation model)
  kPerception = 1,  // confirmed AprilTag detections matched against ground truth
  kEither = 2,      // a target counts when either source found it
};

const char* toString(TargetSource s);
const char* toString(core::MissionState s);
const char* toString(core::MissionCommandKind k);

struct MissionConfig {
  // Mission time limit from the start, s; 0 = no limit. Range [0, 1e7].
  double time_limit_s = 0.0;
  // End when the planner reports kFinished (no frontier cluster left). Default true.
  bool end_on_planner_finished = true;
  // The planner must report kFinished continuously for this long before the mission ends
  // (guards against a transient "no clusters" at start-up), s. Range [0, 600].
  double planner_finished_hold_s = 1.0;
  // Ignore planner kFinished during the first seconds of the mission, s. Range [0, 600].
  double min_mission_time_s = 2.0;
  // End as soon as every target is found (by `target_source`), without waiting for the
  // planner. Default false: the paper's missions end when no frontier cluster is left.
  bool end_on_all_targets_found = false;
  // Which source decides "all targets found". Default kGeometric.
  TargetSource target_source = TargetSource::kGeometric;
  // Position tolerance for matching a perceived target to its truth, m. Range (0, 100].
  double match_tolerance_m = 0.5;
  // Number of targets when no ground truth arrives (a real flight); 0 = take it from
  // GroundTruth. Range [0, 100000].
  std::uint32_t expected_targets = 0;
  // Start the mission by itself at the first update() (lockstep sim runs). Default false.
  bool auto_start = false;
  // Issuer name put into the commands this monitor generates.
  std::string issuer = "ground_station";

  void validate() const;  // throws std::invalid_argument naming the field
};

struct CommandResult {
  bool accepted = false;
  std::string reason;                          // why it was rejected (empty if accepted)
  std::vector<core::MissionCommand> to_send;   // commands to broadcast on mission/command
};

struct MissionInputStats {
  std::uint64_t stale_planner_status = 0;   // stamp older than the last one: dropped
  std::uint64_t stale_truth = 0;
  std::uint64_t stale_targets = 0;
  std::uint64_t rejected_commands = 0;
};

class MissionMonitor {
 public:
  explicit MissionMonitor(MissionConfig config);

  // An operator (or other) command. Accepted commands are returned in `to_send`, restamped
  // with `now_ns` and with a sequence number of this monitor.
  CommandResult handleCommand(const core::MissionCommand& cmd, core::TimeNs now_ns);

  void onPlannerStatus(const core::PlannerStatus& status);
  void onGroundTruth(const core::GroundTruth& truth);
  void onTargets(const core::TargetList& targets);

  // Checks the end conditions (and auto start); returns the commands to broadcast (kStart
  // when auto-started, kEnd with the reason when the mission ended now).
  std::vector<core::MissionCommand> update(core::TimeNs now_ns);

  [[nodiscard]] core::MissionState state() const { return state_; }
  [[nodiscard]] bool ended() const {
    return state_ == core::MissionState::kFinished || state_ == core::MissionState::kAborted;
  }
  [[nodiscard]] core::MissionStatus status(core::TimeNs now_ns) const;
  [[nodiscard]] const MissionInputStats& inputStats() const { return stats_; }
  [[nodiscard]] std::size_t targetsTotal() const;
  [[nodiscard]] std::size_t targetsFound() const;   // by config.target_source
  [[nodiscard]] const MissionConfig& config() const { return cfg_; }

 private:
  core::MissionCommand make(core::MissionCommandKind kind, core::TimeNs now_ns, std::string reason);
  void end(core::MissionState final_state, core::TimeNs now_ns, std::string reason);

  MissionConfig cfg_;
  core::MissionState state_ = core::MissionState::kWaiting;
  core::TimeNs started_ns_ = 0;
  core::TimeNs ended_ns_ = 0;
  std::string end_reason_;
  std::uint32_t seq_ = 0;

  std::optional<core::PlannerStatus> planner_;
  std::optional<core::TimeNs> planner_finished_since_ns_;
  bool planner_was_returning_ = false;
  std::optional<core::GroundTruth> truth_;
  std::optional<core::TargetList> targets_;
  MissionInputStats stats_;
};

}  // namespace slider::ground_station
