#pragma once
// Logging facade over spdlog: one logger per process, named after the component.
// Cores never log; nodes use these.
#include <spdlog/spdlog.h>

#include <chrono>
#include <string>
#include <unordered_map>

namespace slider::log {

// Sets up the process logger ("[time] [component] [level] message" on stderr).
void init(const std::string& component, const std::string& level = "info");

template <class... Args> void debug(fmt::format_string<Args...> f, Args&&... a) { spdlog::debug(f, std::forward<Args>(a)...); }
template <class... Args> void info(fmt::format_string<Args...> f, Args&&... a) { spdlog::info(f, std::forward<Args>(a)...); }
template <class... Args> void warn(fmt::format_string<Args...> f, Args&&... a) { spdlog::warn(f, std::forward<Args>(a)...); }
template <class... Args> void error(fmt::format_string<Args...> f, Args&&... a) { spdlog::error(f, std::forward<Args>(a)...); }

// Rate-limited warning for hot loops: at most one line per `period` per key, with the number
// of suppressed repeats.
class RateLimiter {
 public:
  explicit RateLimiter(std::chrono::milliseconds period = std::chrono::seconds(5)) : period_(period) {}
  template <class... Args>
  void warn(const std::string& key, fmt::format_string<Args...> f, Args&&... a) {
    auto& e = entries_[key];
    const auto now = std::chrono::steady_clock::now();
    if (e.last.time_since_epoch().count() != 0 && now - e.last < period_) { ++e.suppressed; return; }
    const std::string text = fmt::format(f, std::forward<Args>(a)...);
    if (e.suppressed) spdlog::warn("{} ({} similar suppressed)", text, e.suppressed);
    else spdlog::warn("{}", text);
    e.last = now;
    e.suppressed = 0;
  }

 private:
  struct Entry { std::chrono::steady_clock::time_point last{}; std::uint64_t suppressed = 0; };
  std::chrono::milliseconds period_;
  std::unordered_map<std::string, Entry> entries_;
};

}  // namespace slider::log
