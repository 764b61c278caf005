#pragma once
// One-line live status for the terminal.
//   [running] t=123.4s cov 45.2% targets 5/16 (geo 6/16) dist 234.5m v 2.31m/s | frontier ok  planner LOST(3.2s) ...
#include <string>
#include <vector>

#include "slider/core/mission.h"
#include "slider/ground_station/health_monitor.h"
#include "slider/ground_station/metrics.h"

namespace slider::ground_station {

struct StatusLineOptions {
  bool color = false;        // ANSI colours (lost components red, degraded yellow)
  std::size_t max_width = 0; // truncate to this many visible characters; 0 = no limit
};

// `now_ns` is on the same time base as the health monitor (used for "lost for N s").
std::string formatStatusLine(const core::MissionStatus& mission, const LiveMetrics& live,
                             const std::vector<ComponentHealth>& health, core::TimeNs now_ns,
                             const StatusLineOptions& options = {});

}  // namespace slider::ground_station
