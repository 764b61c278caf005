#include <gtest/gtest.h>

#include "slider/ground_station/health_monitor.h"
#include "slider/ground_station/status_line.h"

namespace slider::ground_station {
namespace {

core::ComponentStats st(const char* name, std::int32_t pid, core::ComponentState state = core::ComponentState::kRunning) {
  core::ComponentStats s;
  s.component = std::string(name);  // (GCC 12 warns falsely, -Wrestrict, on assigning a char literal)
  s.pid = pid;
  s.host = std::string("h");
  s.state = state;
  return s;
}

core::TimeNs sec(double s) { return core::fromSec(s); }

bool has(const std::vector<HealthEvent>& ev, HealthEventKind k, const std::string& comp) {
  for (const auto& e : ev)
    if (e.kind == k && e.component == comp) return true;
  return false;
}

TEST(HealthMonitor, ComponentWhoseStatsStopIsLostWithinTwoSecondsAndRecovers) {
  HealthMonitor hm{HealthConfig{}};
  for (int i = 0; i <= 5; ++i) {
    hm.onStats(st("frontier", 42), sec(i));
    hm.onStats(st("planner", 43), sec(i));
    EXPECT_TRUE(hm.update(sec(i + 0.5)).empty());
  }
  // frontier dies after t = 5; planner keeps reporting. Check at 10 Hz.
  double lost_at = -1.0;
  for (int k = 51; k <= 100; ++k) {
    const double t = 0.1 * k;
    if (k % 10 == 0) hm.onStats(st("planner", 43), sec(t));
    const auto ev = hm.update(sec(t));
    if (has(ev, HealthEventKind::kLost, "frontier")) {
      lost_at = t;
      break;
    }
    EXPECT_FALSE(hm.find("frontier")->lost) << "t=" << t;
  }
  ASSERT_GT(lost_at, 0.0);
  EXPECT_LE(lost_at - 5.0, 2.0 + 1e-6);   // flagged within 2 s of the last sample
  EXPECT_GE(lost_at - 5.0, 2.0 - 0.1 - 1e-6);
  EXPECT_TRUE(hm.find("frontier")->lost);
  EXPECT_FALSE(hm.find("planner")->lost);
  EXPECT_EQ(hm.lostComponents(), std::vector<std::string>{"frontier"});
  EXPECT_EQ(hm.find("frontier")->lost_count, 1u);

  // A second update does not flag it again.
  EXPECT_FALSE(has(hm.update(sec(8.0)), HealthEventKind::kLost, "frontier"));

  // It comes back as a new process: recovered and restart counted.
  const auto ev = hm.onStats(st("frontier", 77), sec(9.0));
  EXPECT_TRUE(has(ev, HealthEventKind::kRecovered, "frontier"));
  EXPECT_TRUE(has(ev, HealthEventKind::kRestarted, "frontier"));
  EXPECT_FALSE(hm.find("frontier")->lost);
  EXPECT_EQ(hm.find("frontier")->restarts, 1u);
  EXPECT_EQ(hm.find("frontier")->pid, 77);
  EXPECT_EQ(hm.totalRestarts(), 1u);
  EXPECT_NEAR(hm.find("frontier")->lost_total_s, 2.0, 1e-6);   // flagged from 7 s to 9 s
  EXPECT_GE(hm.events().size(), 5u);
}

TEST(HealthMonitor, RestartWithoutGapIsCountedAndStateChangesReported) {
  HealthMonitor hm{HealthConfig{}};
  hm.onStats(st("sim", 1), sec(0));
  auto ev = hm.onStats(st("sim", 2, core::ComponentState::kDegraded), sec(0.5));
  EXPECT_TRUE(has(ev, HealthEventKind::kRestarted, "sim"));
  EXPECT_TRUE(has(ev, HealthEventKind::kStateChanged, "sim"));
  EXPECT_FALSE(has(ev, HealthEventKind::kRecovered, "sim"));
  EXPECT_EQ(hm.find("sim")->restarts, 1u);
  EXPECT_EQ(hm.find("sim")->state, core::ComponentState::kDegraded);
}

TEST(HealthMonitor, ExpectedComponentNeverSeenIsFlagged) {
  HealthConfig c;
  c.expected_components = {"perception"};
  HealthMonitor hm{c};
  EXPECT_TRUE(hm.update(sec(100.0)).empty());   // first update starts the clock
  EXPECT_TRUE(hm.update(sec(101.0)).empty());
  const auto ev = hm.update(sec(102.0));
  EXPECT_TRUE(has(ev, HealthEventKind::kLost, "perception"));
  EXPECT_FALSE(hm.find("perception")->seen);
}

TEST(HealthMonitor, BadInputAndConfig) {
  HealthMonitor hm{HealthConfig{}};
  EXPECT_TRUE(hm.onStats(st("", 1), sec(0)).empty());
  EXPECT_EQ(hm.inputStats().dropped_no_name, 1u);
  EXPECT_TRUE(hm.components().empty());
  hm.onStats(st("a", 1), sec(5));
  hm.onStats(st("a", 1), sec(4));   // out of order arrival: counted, still accepted
  EXPECT_EQ(hm.inputStats().out_of_order, 1u);
  HealthConfig bad;
  bad.lost_timeout_s = 0.0;
  try {
    HealthMonitor h2{bad};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lost_timeout_s"), std::string::npos);
  }
}

TEST(StatusLine, ShowsFiguresAndMarksLostComponents) {
  HealthMonitor hm{HealthConfig{}};
  hm.onStats(st("frontier", 1), sec(0));
  hm.onStats(st("planner", 2), sec(2.5));
  hm.update(sec(3.0));
  core::MissionStatus ms;
  ms.state = core::MissionState::kRunning;
  LiveMetrics live;
  live.mission_time_s = 123.45;
  live.coverage = 0.452;
  live.targets_total = 16;
  live.found_perception = 5;
  live.found_geometric = 6;
  live.distance_m = 234.5;
  live.speed_mps = 2.314;
  const std::string s = formatStatusLine(ms, live, hm.components(), sec(3.5));
  EXPECT_NE(s.find("[running]"), std::string::npos) << s;
  EXPECT_NE(s.find("t=123.5s"), std::string::npos) << s;
  EXPECT_NE(s.find("cov 45.2%"), std::string::npos) << s;
  EXPECT_NE(s.find("targets 5/16"), std::string::npos) << s;
  EXPECT_NE(s.find("geo 6/16"), std::string::npos) << s;
  EXPECT_NE(s.find("dist 234.5m"), std::string::npos) << s;
  EXPECT_NE(s.find("v 2.31m/s"), std::string::npos) << s;
  EXPECT_NE(s.find("frontier LOST(3.5s)"), std::string::npos) << s;
  EXPECT_NE(s.find("planner ok"), std::string::npos) << s;
  StatusLineOptions narrow;
  narrow.max_width = 60;
  EXPECT_LE(formatStatusLine(ms, live, hm.components(), sec(3.5), narrow).size(), 60u);
  StatusLineOptions color;
  color.color = true;
  EXPECT_NE(formatStatusLine(ms, live, hm.components(), sec(3.5), color).find("\033[31mfrontier LOST"), std::string::npos);
}

}  // namespace
}  // namespace slider::ground_station
