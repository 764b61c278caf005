#pragma once
// Health and performance figures that every component publishes on diag/stats.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "slider/core/time.h"

namespace slider::core {

enum class ComponentState : std::uint8_t { kStarting = 0, kRunning = 1, kDegraded = 2, kStopping = 3, kError = 4 };

struct StageTiming {
  std::string name;                    // e.g. "frontier.detect"
  std::uint64_t count = 0;             // samples since start
  double mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0;  // over the whole run
  double last_ms = 0;
  // CPU time of the thread that timed the stage, per sample, mean over the run: the wall times
  // above include waiting for the cores on a loaded machine, this does not (work the stage hands
  // to other threads is not in it).
  double cpu_mean_ms = 0;
  bool operator==(const StageTiming&) const = default;
};

struct NamedValue {
  std::string name;
  std::uint64_t value = 0;
  bool operator==(const NamedValue&) const = default;
};

// What one process received on one subscribed topic (serialized payload, no RTPS overhead):
// the ground station's counts are what crosses the link toward the ground in a split deployment.
struct TopicTraffic {
  std::string topic;
  std::uint64_t samples = 0, bytes = 0;
  bool operator==(const TopicTraffic&) const = default;
};

// Counter every component's diag/stats carries: the process's cumulative CPU time (all threads), ms.
inline constexpr std::string_view kProcessCpuMsCounter = "process.cpu_ms";

struct ComponentStats {
  TimeNs stamp_ns = 0;                 // mission time
  std::uint32_t seq = 0;
  std::string component;               // e.g. "frontier"
  std::string host;
  std::int32_t pid = 0;
  ComponentState state = ComponentState::kStarting;
  double cpu_percent = 0.0;            // of one core, since the previous sample
  std::uint64_t rss_bytes = 0;
  std::uint64_t peak_rss_bytes = 0;
  std::vector<StageTiming> stages;
  std::vector<NamedValue> memory_bytes;   // bytes per named data structure: the largest since the previous sample
  std::vector<NamedValue> counters;       // e.g. "dropped.lidar/points"
  bool operator==(const ComponentStats&) const = default;
};

}  // namespace slider::core
