#include "slider/ground_station/health_monitor.h"

#include <cmath>
#include <stdexcept>

namespace slider::ground_station {

const char* toString(HealthEventKind k) {
  switch (k) {
    case HealthEventKind::kAppeared: return "appeared";
    case HealthEventKind::kLost: return "lost";
    case HealthEventKind::kRecovered: return "recovered";
    case HealthEventKind::kRestarted: return "restarted";
    case HealthEventKind::kStateChanged: return "state_changed";
  }
  return "?";
}

const char* toString(core::ComponentState s) {
  switch (s) {
    case core::ComponentState::kStarting: return "starting";
    case core::ComponentState::kRunning: return "running";
    case core::ComponentState::kDegraded: return "degraded";
    case core::ComponentState::kStopping: return "stopping";
    case core::ComponentState::kError: return "error";
  }
  return "?";
}

void HealthConfig::validate() const {
  if (!(std::isfinite(lost_timeout_s) && lost_timeout_s >= 0.05 && lost_timeout_s <= 600.0))
    throw std::invalid_argument("HealthConfig.lost_timeout_s out of range [0.05, 600]");
  for (const auto& c : expected_components)
    if (c.empty()) throw std::invalid_argument("HealthConfig.expected_components: empty component name");
}

HealthMonitor::HealthMonitor(HealthConfig config) : cfg_(std::move(config)) {
  cfg_.validate();
  for (const auto& name : cfg_.expected_components) {
    ComponentHealth h;
    h.component = name;
    comps_.emplace(name, h);
  }
}

void HealthMonitor::emit(std::vector<HealthEvent>& out, HealthEvent e) {
  events_.push_back(e);
  out.push_back(std::move(e));
}

std::vector<HealthEvent> HealthMonitor::onStats(const core::ComponentStats& s, core::TimeNs arrival_ns) {
  std::vector<HealthEvent> out;
  if (s.component.empty()) {
    ++stats_.dropped_no_name;
    return out;
  }
  if (arrival_ns < latest_ns_) ++stats_.out_of_order;
  else latest_ns_ = arrival_ns;

  auto [it, inserted] = comps_.try_emplace(s.component);
  ComponentHealth& h = it->second;
  if (inserted) h.component = s.component;
  if (!h.seen) {
    h.seen = true;
    h.first_seen_ns = arrival_ns;
    h.pid = s.pid;
    h.host = s.host;
    h.state = s.state;
    emit(out, {arrival_ns, s.component, HealthEventKind::kAppeared,
               "pid " + std::to_string(s.pid) + " on " + (s.host.empty() ? std::string("?") : s.host)});
  } else {
    if (h.lost) {
      h.lost = false;
      const double gap_s = core::toSec(arrival_ns - h.lost_since_ns);
      h.lost_total_s += std::max(0.0, gap_s);
      emit(out, {arrival_ns, s.component, HealthEventKind::kRecovered,
                 "after " + std::to_string(core::toSec(arrival_ns - h.last_seen_ns)) + " s without stats"});
    }
    if (s.pid != h.pid || s.host != h.host) {
      ++h.restarts;
      emit(out, {arrival_ns, s.component, HealthEventKind::kRestarted,
                 "pid " + std::to_string(h.pid) + " -> " + std::to_string(s.pid) +
                     (s.host != h.host ? " (host " + h.host + " -> " + s.host + ")" : std::string())});
      h.pid = s.pid;
      h.host = s.host;
    }
    if (s.state != h.state) {
      emit(out, {arrival_ns, s.component, HealthEventKind::kStateChanged,
                 std::string(toString(h.state)) + " -> " + toString(s.state)});
      h.state = s.state;
    }
  }
  if (arrival_ns >= h.last_seen_ns) h.last_seen_ns = arrival_ns;
  ++h.samples;
  h.cpu_percent = s.cpu_percent;
  h.rss_bytes = s.rss_bytes;
  return out;
}

std::vector<HealthEvent> HealthMonitor::update(core::TimeNs now_ns) {
  std::vector<HealthEvent> out;
  if (!started_) {
    started_ = true;
    first_update_ns_ = now_ns;
  }
  const core::TimeNs timeout_ns = core::fromSec(cfg_.lost_timeout_s);
  for (auto& [name, h] : comps_) {
    if (h.lost) continue;
    const core::TimeNs ref = h.seen ? h.last_seen_ns : first_update_ns_;
    if (now_ns - ref >= timeout_ns) {
      h.lost = true;
      h.lost_since_ns = ref + timeout_ns;
      ++h.lost_count;
      emit(out, {now_ns, name, HealthEventKind::kLost,
                 h.seen ? "no stats for " + std::to_string(core::toSec(now_ns - ref)) + " s"
                        : std::string("expected component never reported")});
    }
  }
  return out;
}

std::vector<ComponentHealth> HealthMonitor::components() const {
  std::vector<ComponentHealth> v;
  v.reserve(comps_.size());
  for (const auto& [name, h] : comps_) v.push_back(h);
  return v;
}

const ComponentHealth* HealthMonitor::find(const std::string& name) const {
  const auto it = comps_.find(name);
  return it == comps_.end() ? nullptr : &it->second;
}

std::vector<std::string> HealthMonitor::lostComponents() const {
  std::vector<std::string> v;
  for (const auto& [name, h] : comps_)
    if (h.lost) v.push_back(name);
  return v;
}

std::uint32_t HealthMonitor::totalRestarts() const {
  std::uint32_t n = 0;
  for (const auto& [name, h] : comps_) n += h.restarts;
  return n;
}

}  // namespace slider::ground_station
