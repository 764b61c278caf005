#include "slider/ground_station/status_line.h"

#include <cmath>
#include <cstdio>

#include "slider/ground_station/mission_monitor.h"

namespace slider::ground_station {

namespace {
std::string fmt(int decimals, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
}  // namespace

std::string formatStatusLine(const core::MissionStatus& mission, const LiveMetrics& live,
                             const std::vector<ComponentHealth>& health, core::TimeNs now_ns,
                             const StatusLineOptions& options) {
  const char* red = options.color ? "\033[31m" : "";
  const char* yellow = options.color ? "\033[33m" : "";
  const char* reset = options.color ? "\033[0m" : "";
  std::string s = std::string("[") + toString(mission.state) + "] t=" + fmt(1, live.mission_time_s) + "s";
  s += " cov " + (std::isfinite(live.coverage) ? fmt(1, 100.0 * live.coverage) + "%" : std::string("-"));
  const std::string total = live.targets_total > 0 ? std::to_string(live.targets_total) : std::string("?");
  s += " targets " + std::to_string(live.found_perception) + "/" + total;
  s += " (geo " + std::to_string(live.found_geometric) + "/" + total + ")";
  s += " dist " + fmt(1, live.distance_m) + "m v " + fmt(2, live.speed_mps) + "m/s";
  std::size_t visible = s.size();
  std::string comps;
  for (const auto& h : health) {
    std::string item = h.component + " ";
    std::string col;
    if (h.lost) {
      item += h.seen ? "LOST(" + fmt(1, std::max(0.0, core::toSec(now_ns - h.last_seen_ns))) + "s)"
                     : std::string("LOST(never)");
      col = red;
    } else if (h.state == core::ComponentState::kError) {
      item += "ERROR";
      col = red;
    } else if (h.state == core::ComponentState::kDegraded) {
      item += "degraded";
      col = yellow;
    } else {
      item += "ok";
    }
    if (h.restarts > 0) item += "(r" + std::to_string(h.restarts) + ")";
    const std::size_t add = item.size() + 2;
    if (options.max_width > 0 && visible + add + 3 > options.max_width) {
      comps += " ...";
      visible += 4;
      break;
    }
    comps += "  " + col + item + (col.empty() ? "" : reset);
    visible += add;
  }
  if (!health.empty()) s += " |" + comps;
  if (options.max_width > 0 && s.size() > options.max_width && !options.color) s.resize(options.max_width);
  return s;
}

}  // namespace slider::ground_station
