// Round-trip latency and throughput of the typed DDS layer between two processes on
// loopback: a 20,000-point LidarScan (240 KB) and an Odometry sample. The parent pings, a
// child process (this executable with --pong) echoes on a second topic. Figures go to
// <out>/dds_bench.json and stdout. Compare with Cyclone's own `ddsperf` (same machine).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "process.h"
#include "slider/dds/executor.h"
#include "slider/dds/reader.h"
#include "slider/dds/writer.h"
#include "slider/msg/topics.h"

namespace slider::msg::topics {
// Bench-only echo topics (not part of the system's table).
#define SLIDER_BENCH_TOPIC(Tag, CoreT, IdlT, Name)                              \
  struct Tag {                                                                  \
    using Core = core::CoreT;                                                   \
    using Idl = IdlT;                                                           \
    static constexpr const char* kName = Name;                                  \
    static constexpr const char* kFrameId = "world";                            \
    static constexpr dds::QosProfile kProfile = dds::QosProfile::kReliable;     \
    static constexpr int kDepth = 16;                                           \
    static constexpr bool kLockstepTracked = false;                             \
    static const dds_topic_descriptor_t* descriptor() { return &IdlT##_desc; }  \
  };
SLIDER_BENCH_TOPIC(BenchScanPing, LidarScan, slider_sensor_LidarScan, "bench/scan_ping")
SLIDER_BENCH_TOPIC(BenchScanPong, LidarScan, slider_sensor_LidarScan, "bench/scan_pong")
SLIDER_BENCH_TOPIC(BenchOdomPing, Odometry, slider_sensor_Odometry, "bench/odom_ping")
SLIDER_BENCH_TOPIC(BenchOdomPong, Odometry, slider_sensor_Odometry, "bench/odom_pong")
}  // namespace slider::msg::topics

using namespace slider;
namespace t = slider::msg::topics;
using Clock = std::chrono::steady_clock;

namespace {

int pong(std::uint32_t domain, double seconds) {
  dds::Participant p(domain);
  dds::Executor ex(p);
  dds::Writer<t::BenchScanPong> scan_w(p);
  dds::Writer<t::BenchOdomPong> odom_w(p);
  dds::Reader<t::BenchScanPing> scan_r(p, [&](core::LidarScan&& s) { scan_w.write(s); });
  dds::Reader<t::BenchOdomPing> odom_r(p, [&](core::Odometry&& o) { odom_w.write(o); });
  ex.add(scan_r);
  ex.add(odom_r);
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) ex.spinOnce(DDS_MSECS(50));
  return 0;
}

template <class Ping, class Pong>
nlohmann::json measure(dds::Participant& p, const typename Ping::Core& sample, int n, const char* what, double bytes) {
  dds::Writer<Ping> w(p);
  std::size_t got = 0;
  dds::Reader<Pong> r(p, [&](typename Pong::Core&&) { ++got; });
  dds::Executor ex(p);
  ex.add(r);
  // Wait for the echo path to be matched both ways.
  const auto match_end = Clock::now() + std::chrono::seconds(10);
  while (w.matchedReaders() == 0 && Clock::now() < match_end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::vector<double> rtt_us;
  for (int i = 0; i < n + 20; ++i) {
    const std::size_t before = got;
    const auto t0 = Clock::now();
    w.write(sample);
    while (got == before) {
      ex.spinOnce(DDS_MSECS(100));
      if (Clock::now() - t0 > std::chrono::seconds(2)) break;
    }
    if (got == before) continue;  // lost (reported as count below)
    if (i >= 20) rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  auto pct = [&](double q) { return rtt_us.empty() ? 0.0 : rtt_us[static_cast<std::size_t>(q * static_cast<double>(rtt_us.size() - 1))]; };
  // Throughput: write a burst as fast as the (reliable, depth-16) writer accepts, count the
  // echoes until none arrives for 0.5 s; rate = echoes / time to the last echo.
  const std::size_t before = got;
  const auto t0 = Clock::now();
  auto last = t0;
  for (int i = 0; i < n; ++i) {
    w.write(sample);
    const std::size_t g = got;
    ex.spinOnce(0);
    if (got != g) last = Clock::now();
  }
  for (;;) {
    const std::size_t g = got;
    ex.spinOnce(DDS_MSECS(500));
    if (got == g) break;
    last = Clock::now();
  }
  const double secs = std::max(1e-9, std::chrono::duration<double>(last - t0).count());
  nlohmann::json j{{"what", what},
                   {"samples", rtt_us.size()},
                   {"rtt_p50_us", pct(0.5)},
                   {"rtt_p95_us", pct(0.95)},
                   {"rtt_min_us", rtt_us.empty() ? 0.0 : rtt_us.front()},
                   {"one_way_p50_us_est", pct(0.5) / 2},
                   {"burst_written", n},
                   {"burst_echoed", got - before},
                   {"burst_echo_msgs_per_s", static_cast<double>(got - before) / secs},
                   {"burst_echo_MB_per_s", static_cast<double>(got - before) * bytes / secs / 1e6}};
  std::cout << j.dump() << std::endl;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds_bench: two-process latency/throughput of the typed DDS layer"};
  bool is_pong = false;
  std::uint32_t domain = 0;
  int n = 500;
  std::string out = "bench_results";
  app.add_flag("--pong", is_pong, "internal: run the echo side");
  app.add_option("--domain", domain, "DDS domain (default: random)");
  app.add_option("--samples", n, "round trips per message kind");
  app.add_option("--out", out, "output directory");
  CLI11_PARSE(app, argc, argv);
  if (is_pong) return pong(domain, 120.0);
  if (domain == 0) domain = slider::test::randomDomain();
  setenv("CYCLONEDDS_URI", slider::test::ddsEnv(domain).at("CYCLONEDDS_URI").c_str(), 1);
  auto child = slider::test::Process::spawn({std::filesystem::canonical("/proc/self/exe").string(), "--pong", "--domain", std::to_string(domain)},
                                            slider::test::ddsEnv(domain), "/tmp/dds_bench_pong.log");
  dds::Participant p(domain);
  core::LidarScan scan;
  scan.xyz_w.resize(3 * 20000, 1.5f);
  scan.max_range_m = 13;
  core::Odometry odom;
  nlohmann::json j;
  j["config"] = std::getenv("CYCLONEDDS_URI");
  j["scan_20k"] = measure<t::BenchScanPing, t::BenchScanPong>(p, scan, n, "LidarScan 20000 points (240 KB)", 240000.0);
  j["odometry"] = measure<t::BenchOdomPing, t::BenchOdomPong>(p, odom, n, "Odometry", 120.0);
  std::filesystem::create_directories(out);
  std::ofstream(out + "/dds_bench.json") << j.dump(2) << "\n";
  std::cout << "dds_bench: wrote " << out << "/dds_bench.json" << std::endl;
  return 0;
}
