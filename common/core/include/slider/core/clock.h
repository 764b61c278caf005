#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "slider/core/time.h"

namespace slider::core {

enum class ClockMode : std::uint8_t { kRealTime = 0, kScaled = 1, kLockstep = 2 };

struct TopicCount {
  std::string topic;
  std::uint32_t last_seq = 0;          // header.seq of the last sample written / taken (0 = none)
  bool operator==(const TopicCount&) const = default;
};

// sim/clock: the simulator's time.
struct ClockTick {
  TimeNs sim_time_ns = 0;
  std::uint64_t step = 0;              // increments by one per tick
  ClockMode mode = ClockMode::kRealTime;
  double rate = 1.0;                   // real-time factor (scaled mode)
  std::vector<TopicCount> released;    // lockstep: samples handed to callbacks at this tick (idl/clock.idl)
  bool operator==(const ClockTick&) const = default;
};

// sim/lockstep: a participating component reports that it has handled everything it took
// up to clock step `step`, with the seq of the last sample written / taken per topic. The
// simulator advances when every reader of a topic has taken the writer's last sample.
struct LockstepAck {
  std::string component;
  std::uint64_t step = 0;
  std::vector<TopicCount> written;
  std::vector<TopicCount> taken;
  bool operator==(const LockstepAck&) const = default;
};

}  // namespace slider::core
