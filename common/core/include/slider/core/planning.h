#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

enum class PlannerState : std::uint8_t {
  kIdle = 0,       // waiting for mission start / data
  kExploring = 1,  // flying toward a goal
  kStuck = 2,      // no safe trajectory: braking and retrying
  kFinished = 3,   // no frontier cluster left
  kReturning = 4,  // flying home (operator command)
  kPaused = 5,
};

// Lower-case name of a state ("exploring"), "?" for a value outside the enum.
constexpr const char* plannerStateName(PlannerState s) {
  switch (s) {
    case PlannerState::kIdle: return "idle";
    case PlannerState::kExploring: return "exploring";
    case PlannerState::kStuck: return "stuck";
    case PlannerState::kFinished: return "finished";
    case PlannerState::kReturning: return "returning";
    case PlannerState::kPaused: return "paused";
  }
  return "?";
}

struct PlannerStatus {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  PlannerState state = PlannerState::kIdle;
  bool has_goal = false;
  Vec3 goal_w = Vec3::Zero();
  double goal_yaw_rad = 0.0;
  std::uint32_t goal_cluster_id = 0;       // viewpoint cluster of the goal
  std::vector<std::uint32_t> tour;         // VC ids in visiting order
  std::uint32_t remaining_frontier_clusters = 0;
  std::uint32_t replans = 0;
  std::uint32_t failed_replans = 0;
  std::string detail;                      // human-readable reason for the state
  bool operator==(const PlannerStatus&) const = default;
};

}  // namespace slider::core
