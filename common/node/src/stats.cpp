#include "slider/node/stats.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace slider::node {
namespace {
constexpr std::size_t kMaxSamples = 200000;

double percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

std::uint64_t currentRssBytes() {
  long pages_total = 0, pages_rss = 0;
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  const int n = std::fscanf(f, "%ld %ld", &pages_total, &pages_rss);
  std::fclose(f);
  if (n != 2) return 0;
  return static_cast<std::uint64_t>(pages_rss) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

std::uint64_t peakRssBytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024u;
}

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

Stats::Stats(std::string component) : component_(std::move(component)) {
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  host_ = host;
  last_cpu_s_ = processCpuSeconds();
}

void Stats::record(const std::string& stage, double ms, double cpu_ms) {
  std::lock_guard lock(mutex_);
  Stage& s = stages_[stage];
  ++s.count;
  s.sum += ms;
  s.cpu_sum += cpu_ms;
  s.max = std::max(s.max, ms);
  s.last = ms;
  if (s.samples.size() < kMaxSamples) {
    s.samples.push_back(static_cast<float>(ms));
  } else {
    rng_ ^= rng_ << 13; rng_ ^= rng_ >> 7; rng_ ^= rng_ << 17;  // xorshift: deterministic reservoir
    const std::uint64_t j = rng_ % s.count;
    if (j < kMaxSamples) s.samples[j] = static_cast<float>(ms);
  }
}

void Stats::setBytes(const std::string& name, std::uint64_t bytes) {
  std::lock_guard lock(mutex_);
  bytes_[name] = bytes;
  auto [it, fresh] = bytes_max_.try_emplace(name, bytes);
  if (!fresh) it->second = std::max(it->second, bytes);
}
void Stats::add(const std::string& counter, std::uint64_t n) {
  std::lock_guard lock(mutex_);
  counters_[counter] += n;
}
void Stats::set(const std::string& counter, std::uint64_t value) {
  std::lock_guard lock(mutex_);
  counters_[counter] = value;
}
void Stats::setState(core::ComponentState s) {
  std::lock_guard lock(mutex_);
  state_ = s;
}
core::ComponentState Stats::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

core::ComponentStats Stats::snapshot(std::int64_t stamp_ns) {
  std::lock_guard lock(mutex_);
  core::ComponentStats out;
  out.stamp_ns = stamp_ns;
  out.component = component_;
  out.host = host_;
  out.pid = static_cast<std::int32_t>(getpid());
  out.state = state_;
  const auto wall = std::chrono::steady_clock::now();
  const double cpu = processCpuSeconds();
  const double dt = std::chrono::duration<double>(wall - last_wall_).count();
  out.cpu_percent = dt > 0 ? 100.0 * (cpu - last_cpu_s_) / dt : 0.0;
  last_cpu_s_ = cpu;
  last_wall_ = wall;
  out.rss_bytes = currentRssBytes();
  out.peak_rss_bytes = peakRssBytes();
  for (const auto& [name, s] : stages_) {
    core::StageTiming t;
    t.name = name;
    t.count = s.count;
    t.mean_ms = s.count ? s.sum / static_cast<double>(s.count) : 0.0;
    t.p50_ms = percentile(s.samples, 0.50);
    t.p95_ms = percentile(s.samples, 0.95);
    t.max_ms = s.max;
    t.last_ms = s.last;
    t.cpu_mean_ms = s.count ? s.cpu_sum / static_cast<double>(s.count) : 0.0;
    out.stages.push_back(std::move(t));
  }
  // The largest value since the previous sample: the peak over the samples is the peak of
  // the run whenever the samples are taken (they run on the wall clock, the structures grow
  // with sim time).
  for (const auto& [name, b] : bytes_max_) out.memory_bytes.push_back({name, b});
  bytes_max_ = bytes_;
  for (const auto& [name, c] : counters_) out.counters.push_back({name, c});
  // Cumulative CPU time of the process (all threads), for the report's CPU per simulated second.
  out.counters.push_back({std::string(core::kProcessCpuMsCounter), static_cast<std::uint64_t>(std::llround(cpu * 1000.0))});
  return out;
}

std::map<std::string, std::vector<float>> Stats::samples() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, std::vector<float>> out;
  for (const auto& [name, s] : stages_) out[name] = s.samples;
  return out;
}

}  // namespace slider::node
