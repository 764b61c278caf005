#pragma once
// Time in SLIDER-DDS: int64 nanoseconds. Components run on "mission time": the simulator's
// sim/clock when a simulator runs, the system clock otherwise (see slider::node::Clock).
#include <cstdint>

namespace slider::core {
using TimeNs = std::int64_t;
constexpr TimeNs kNsPerSec = 1'000'000'000;
constexpr double toSec(TimeNs t) { return static_cast<double>(t) * 1e-9; }
constexpr TimeNs fromSec(double s) { return static_cast<TimeNs>(s * 1e9); }
}  // namespace slider::core
