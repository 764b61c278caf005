#include <gtest/gtest.h>

#include "slider/node/stats.h"

namespace slider::node {
namespace {

TEST(Stats, PercentilesAndMeanOverAllSamples) {
  Stats s("test");
  for (int i = 1; i <= 100; ++i) s.record("stage", i);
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
  ASSERT_EQ(snap.counters.size(), 1u);
  EXPECT_EQ(snap.counters[0].value, 3u);
  EXPECT_GT(snap.rss_bytes, 0u);
  EXPECT_GE(snap.peak_rss_bytes, snap.rss_bytes / 2);
  EXPECT_GT(snap.pid, 0);
}

TEST(Stats, ScopeTimerRecords) {
  Stats s("x");
  { auto t = s.time("scoped"); volatile double a = 0; for (int i = 0; i < 1000; ++i) a = a + i; }
  auto snap = s.snapshot(0);
  ASSERT_EQ(snap.stages.size(), 1u);
  EXPECT_EQ(snap.stages[0].count, 1u);
  EXPECT_GE(snap.stages[0].last_ms, 0.0);
}

}  // namespace
}  // namespace slider::node
