#pragma once
// Timings, memory and counters of one component, published on diag/stats at 1 Hz.
//   { auto t = stats.time("frontier.detect"); core_.process(scan); }   // wall and thread CPU time
//   stats.setBytes("frontier.m_obs", core_.memory().m_obs);
//   stats.add("frontier.dropped_nan", n);
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "slider/core/diag.h"

namespace slider::node {

// CPU time of the calling thread (ms).
double threadCpuMs();

class Stats {
 public:
  explicit Stats(std::string component);

  // Times a stage on the wall clock and on the calling thread's CPU clock.
  class Scope {
   public:
    Scope(Stats& s, std::string stage)
        : s_(s), stage_(std::move(stage)), t0_(std::chrono::steady_clock::now()), cpu0_ms_(threadCpuMs()) {}
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    ~Scope() {
      s_.record(stage_, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count(),
                threadCpuMs() - cpu0_ms_);
    }

   private:
    Stats& s_;
    std::string stage_;
    std::chrono::steady_clock::time_point t0_;
    double cpu0_ms_;
  };

  [[nodiscard]] Scope time(std::string stage) { return Scope(*this, std::move(stage)); }
  // One sample of a stage: wall time and CPU time of the thread that ran it (ms).
  void record(const std::string& stage, double wall_ms, double cpu_ms);
  void setBytes(const std::string& name, std::uint64_t bytes);
  void add(const std::string& counter, std::uint64_t n = 1);
  void set(const std::string& counter, std::uint64_t value);
  void setState(core::ComponentState s);
  [[nodiscard]] core::ComponentState state() const;

  // Builds the diag/stats sample: percentiles over the whole run, per structure the largest
  // bytes set since the last call (then the last value again), CPU since the last call,
  // RSS from /proc/self/statm, and the counter core::kProcessCpuMsCounter (cumulative CPU).
  core::ComponentStats snapshot(std::int64_t stamp_ns);
  // Every stage's samples (ms), for reports and benchmarks.
  [[nodiscard]] std::map<std::string, std::vector<float>> samples() const;

 private:
  struct Stage {
    std::vector<float> samples;  // capped; reservoir-sampled beyond the cap
    std::uint64_t count = 0;
    double sum = 0, max = 0, last = 0;
    double cpu_sum = 0;
  };
  mutable std::mutex mutex_;
  std::string component_;
  std::string host_;
  std::map<std::string, Stage> stages_;
  std::map<std::string, std::uint64_t> bytes_;      // last value set per structure
  std::map<std::string, std::uint64_t> bytes_max_;  // largest value set since the last snapshot
  std::map<std::string, std::uint64_t> counters_;
  core::ComponentState state_ = core::ComponentState::kStarting;
  double last_cpu_s_ = 0;
  std::chrono::steady_clock::time_point last_wall_ = std::chrono::steady_clock::now();
  std::uint64_t rng_ = 0x9e3779b97f4a7c15ull;
};

// Resident set size and peak RSS of this process (bytes).
std::uint64_t currentRssBytes();
std::uint64_t peakRssBytes();
// User + system CPU time of this process (s).
double processCpuSeconds();

}  // namespace slider::node
