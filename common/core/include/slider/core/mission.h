#pragma once
#include <cstdint>
#include <string>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

enum class MissionCommandKind : std::uint8_t {
  kStart = 0, kPause = 1, kResume = 2, kReturnHome = 3, kAbort = 4, kEnd = 5,
};

struct MissionCommand {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  MissionCommandKind command = MissionCommandKind::kStart;
  std::string issuer;                  // who sent it (component or operator name)
  std::string reason;
  bool operator==(const MissionCommand&) const = default;
};

enum class MissionState : std::uint8_t {
  kWaiting = 0, kRunning = 1, kPaused = 2, kReturning = 3, kFinished = 4, kAborted = 5,
};

struct MissionStatus {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  MissionState state = MissionState::kWaiting;
  TimeNs started_ns = 0;
  TimeNs ended_ns = 0;
  std::string end_reason;
  bool operator==(const MissionStatus&) const = default;
};

}  // namespace slider::core
