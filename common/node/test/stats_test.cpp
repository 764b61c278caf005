#include <gtest/gtest.h>

#include <ctime>

#include "slider/node/stats.h"

namespace slider::node {
namespace {

TEST(Stats, PercentilesAndMeanOverAllSamples) {
  Stats s("test");
  for (int i = 1; i <= 100; ++i) s.record("stage", i, 0.5 * i);
  auto snap = s.snapshot(5);
  ASSERT_EQ(snap.stages.size(), 1u);
  const auto& t = snap.stages[0];
  EXPECT_EQ(t.name, "stage");
  EXPECT_EQ(t.count, 100u);
  EXPECT_DOUBLE_EQ(t.mean_ms, 50.5);
  EXPECT_NEAR(t.p50_ms, 50.5, 1.0);
  EXPECT_NEAR(t.p95_ms, 95, 1.0);
  EXPECT_EQ(t.max_ms, 100);
  EXPECT_EQ(t.last_ms, 100);
  EXPECT_DOUBLE_EQ(t.cpu_mean_ms, 25.25);
  EXPECT_EQ(snap.stamp_ns, 5);
}

TEST(Stats, BytesCountersAndProcessFigures) {
  Stats s("frontier");
  s.setBytes("frontier.m_obs", 1234);
  s.add("dropped.nan", 2);
  s.add("dropped.nan");
  auto snap = s.snapshot(0);
  EXPECT_EQ(snap.component, "frontier");
  ASSERT_EQ(snap.memory_bytes.size(), 1u);
  EXPECT_EQ(snap.memory_bytes[0].value, 1234u);
  // A structure that grew and shrank between two samples: the sample holds its largest
  // size (its peak survives however the samples fall), the next one its size again.
  s.setBytes("frontier.m_obs", 9000);
  s.setBytes("frontier.m_obs", 2000);
  EXPECT_EQ(s.snapshot(0).memory_bytes[0].value, 9000u);
  EXPECT_EQ(s.snapshot(0).memory_bytes[0].value, 2000u);
  ASSERT_EQ(snap.counters.size(), 2u);
  EXPECT_EQ(snap.counters[0].name, "dropped.nan");
  EXPECT_EQ(snap.counters[0].value, 3u);
  // The process's cumulative CPU time: it grows by the CPU time spent between two snapshots.
  EXPECT_EQ(snap.counters[1].name, core::kProcessCpuMsCounter);
  volatile double a = 0;
  for (const std::clock_t c0 = std::clock(); std::clock() - c0 < 30 * CLOCKS_PER_SEC / 1000;) a = a + 1;
  const auto later = s.snapshot(0);
  EXPECT_GE(later.counters[1].value, snap.counters[1].value + 29) << "30 ms of CPU in a busy loop";
  EXPECT_LE(later.counters[1].value, snap.counters[1].value + 1000);
  EXPECT_GT(snap.rss_bytes, 0u);
  EXPECT_GE(snap.peak_rss_bytes, snap.rss_bytes / 2);
  EXPECT_GT(snap.pid, 0);
}

TEST(Stats, ScopeTimesWallAndThreadCpu) {
  Stats s("x");
  {
    auto t = s.time("busy");   // 30 ms of CPU in a busy loop
    volatile double a = 0;
    for (const double c0 = threadCpuMs(); threadCpuMs() - c0 < 30.0;) a = a + 1;
  }
  {
    auto t = s.time("sleeping");   // 50 ms of wall time, next to no CPU
    timespec ts{0, 50'000'000};
    nanosleep(&ts, nullptr);
  }
  auto snap = s.snapshot(0);
  ASSERT_EQ(snap.stages.size(), 2u);
  const auto& busy = snap.stages[0];
  const auto& sleeping = snap.stages[1];
  EXPECT_EQ(busy.name, "busy");
  EXPECT_EQ(busy.count, 1u);
  EXPECT_GE(busy.cpu_mean_ms, 30.0);
  EXPECT_GE(busy.last_ms, busy.cpu_mean_ms * 0.999) << "wall time holds the CPU time";
  EXPECT_GE(sleeping.last_ms, 50.0);
  EXPECT_LT(sleeping.cpu_mean_ms, 10.0) << "a sleep is wall time, not CPU time";
}

}  // namespace
}  // namespace slider::node
