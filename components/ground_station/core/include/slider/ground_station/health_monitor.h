#pragma once
// Per-component health from the arrival of diag/stats samples. A component whose samples
// stop arriving for `lost_timeout_s` is flagged lost; it recovers when they return. A
// changed pid is counted as a restart. The arrival time (wall or mission time, ns, one
// time base per monitor) is passed in: the monitor never reads a clock.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "slider/core/diag.h"

namespace slider::ground_station {

struct HealthConfig {
  // A component is lost when no stats arrived for this long, s. Range [0.05, 600]. Default 2.
  double lost_timeout_s = 2.0;
  // Components that must be present; one never seen is flagged lost `lost_timeout_s` after
  // the first update(). Empty = only components that have reported.
  std::vector<std::string> expected_components;
  void validate() const;
};

enum class HealthEventKind : std::uint8_t { kAppeared = 0, kLost = 1, kRecovered = 2, kRestarted = 3, kStateChanged = 4 };
const char* toString(HealthEventKind k);
const char* toString(core::ComponentState s);

struct HealthEvent {
  core::TimeNs time_ns = 0;
  std::string component;
  HealthEventKind kind = HealthEventKind::kAppeared;
  std::string detail;
};

struct ComponentHealth {
  std::string component;
  std::string host;
  std::int32_t pid = 0;
  bool seen = false;                    // at least one sample arrived
  bool lost = false;
  core::ComponentState state = core::ComponentState::kStarting;
  core::TimeNs first_seen_ns = 0;
  core::TimeNs last_seen_ns = 0;
  core::TimeNs lost_since_ns = 0;       // valid while lost
  double lost_total_s = 0.0;            // accumulated time flagged lost (closed intervals)
  std::uint32_t lost_count = 0;
  std::uint32_t restarts = 0;
  std::uint64_t samples = 0;
  double cpu_percent = 0.0;
  std::uint64_t rss_bytes = 0;
};

struct HealthInputStats {
  std::uint64_t dropped_no_name = 0;     // stats without a component name
  std::uint64_t out_of_order = 0;        // arrival time older than the last update (still used)
};

class HealthMonitor {
 public:
  explicit HealthMonitor(HealthConfig config);

  // One diag/stats sample that arrived at `arrival_ns`. Returns the events it caused
  // (appeared, recovered, restarted, state changed).
  std::vector<HealthEvent> onStats(const core::ComponentStats& stats, core::TimeNs arrival_ns);
  // Flags components lost whose last sample is older than the timeout. Returns kLost events.
  std::vector<HealthEvent> update(core::TimeNs now_ns);

  [[nodiscard]] std::vector<ComponentHealth> components() const;   // sorted by name
  [[nodiscard]] const ComponentHealth* find(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> lostComponents() const;
  [[nodiscard]] std::uint32_t totalRestarts() const;
  // Every event so far, in order (for the run report).
  [[nodiscard]] const std::vector<HealthEvent>& events() const { return events_; }
  [[nodiscard]] const HealthInputStats& inputStats() const { return stats_; }

 private:
  void emit(std::vector<HealthEvent>& out, HealthEvent e);
  HealthConfig cfg_;
  std::map<std::string, ComponentHealth> comps_;
  std::vector<HealthEvent> events_;
  core::TimeNs latest_ns_ = 0;
  bool started_ = false;
  core::TimeNs first_update_ns_ = 0;
  HealthInputStats stats_;
};

}  // namespace slider::ground_station
