#include <gtest/gtest.h>

#include "slider/ground_station/mission_monitor.h"

namespace slider::ground_station {
namespace {

using core::MissionCommandKind;
using core::MissionState;

core::TimeNs sec(double s) { return core::fromSec(s); }

core::MissionCommand cmd(MissionCommandKind k, const char* reason = "") {
  core::MissionCommand c;
  c.command = k;
  c.issuer = "operator";
  c.reason = reason;
  return c;
}

core::PlannerStatus planner(core::PlannerState s, double t) {
  core::PlannerStatus p;
  p.stamp_ns = sec(t);
  p.state = s;
  return p;
}

core::GroundTruth truth(int seen, int total, double t) {
  core::GroundTruth g;
  g.stamp_ns = sec(t);
  for (int i = 0; i < total; ++i) {
    core::TargetTruth tt;
    tt.tag_id = i;
    tt.position_w = core::Vec3(i, 0, 0);
    tt.seen = i < seen;
    g.targets.push_back(tt);
  }
  return g;
}

MissionMonitor started(MissionConfig c = {}) {
  MissionMonitor m{c};
  const auto r = m.handleCommand(cmd(MissionCommandKind::kStart), sec(0));
  EXPECT_TRUE(r.accepted);
  return m;
}

TEST(MissionMonitor, StartPauseResumeAndRejections) {
  MissionMonitor m{MissionConfig{}};
  EXPECT_EQ(m.state(), MissionState::kWaiting);
  EXPECT_FALSE(m.handleCommand(cmd(MissionCommandKind::kPause), sec(0)).accepted);
  auto r = m.handleCommand(cmd(MissionCommandKind::kStart, "go"), sec(1));
  ASSERT_TRUE(r.accepted);
  ASSERT_EQ(r.to_send.size(), 1u);
  EXPECT_EQ(r.to_send[0].command, MissionCommandKind::kStart);
  EXPECT_EQ(r.to_send[0].stamp_ns, sec(1));
  EXPECT_EQ(r.to_send[0].issuer, "ground_station");
  EXPECT_EQ(m.state(), MissionState::kRunning);
  EXPECT_FALSE(m.handleCommand(cmd(MissionCommandKind::kStart), sec(2)).accepted);
  EXPECT_TRUE(m.handleCommand(cmd(MissionCommandKind::kPause), sec(3)).accepted);
  EXPECT_EQ(m.state(), MissionState::kPaused);
  EXPECT_TRUE(m.handleCommand(cmd(MissionCommandKind::kResume), sec(4)).accepted);
  EXPECT_EQ(m.state(), MissionState::kRunning);
  EXPECT_EQ(m.status(sec(5)).started_ns, sec(1));
  EXPECT_EQ(m.inputStats().rejected_commands, 2u);
}

TEST(MissionMonitor, EndsWhenPlannerFinishedAfterHold) {
  MissionConfig c;
  c.planner_finished_hold_s = 1.0;
  c.min_mission_time_s = 2.0;
  MissionMonitor m = started(c);
  m.onGroundTruth(truth(3, 4, 0.5));
  // A transient "finished" at start-up is ignored (min mission time).
  m.onPlannerStatus(planner(core::PlannerState::kFinished, 0.2));
  EXPECT_TRUE(m.update(sec(1.5)).empty());
  m.onPlannerStatus(planner(core::PlannerState::kExploring, 1.6));
  EXPECT_TRUE(m.update(sec(10.0)).empty());
  m.onPlannerStatus(planner(core::PlannerState::kFinished, 10.0));
  EXPECT_TRUE(m.update(sec(10.5)).empty());   // held only 0.5 s
  const auto out = m.update(sec(11.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].command, MissionCommandKind::kEnd);
  EXPECT_NE(out[0].reason.find("planner finished"), std::string::npos) << out[0].reason;
  EXPECT_NE(out[0].reason.find("only 3/4"), std::string::npos) << out[0].reason;
  EXPECT_EQ(m.state(), MissionState::kFinished);
  EXPECT_EQ(m.status(sec(12)).ended_ns, sec(11.0));
  EXPECT_TRUE(m.update(sec(12.0)).empty());   // reported once
  EXPECT_FALSE(m.handleCommand(cmd(MissionCommandKind::kResume), sec(13)).accepted);
}

TEST(MissionMonitor, AllTargetsFoundByGeometricModelOrPerception) {
  MissionConfig c;
  c.end_on_all_targets_found = true;
  c.end_on_planner_finished = false;
  MissionMonitor geo = started(c);
  geo.onGroundTruth(truth(3, 4, 1.0));
  EXPECT_TRUE(geo.update(sec(1.0)).empty());
  geo.onGroundTruth(truth(4, 4, 2.0));
  auto out = geo.update(sec(2.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].reason.find("all targets found"), std::string::npos);

  c.target_source = TargetSource::kPerception;
  MissionMonitor per = started(c);
  per.onGroundTruth(truth(4, 4, 1.0));   // geometric says all, perception has none
  EXPECT_TRUE(per.update(sec(1.0)).empty());
  core::TargetList l;
  l.stamp_ns = sec(2.0);
  for (int i = 0; i < 4; ++i) {
    core::TargetDetection d;
    d.tag_id = i;
    d.position_w = core::Vec3(i, i == 3 ? 5.0 : 0.0, 0);   // id 3 is 5 m off: does not count
    l.targets.push_back(d);
  }
  per.onTargets(l);
  EXPECT_TRUE(per.update(sec(2.0)).empty());
  EXPECT_EQ(per.targetsFound(), 3u);
  l.stamp_ns = sec(3.0);
  l.targets[3].position_w = core::Vec3(3, 0.1, 0);
  per.onTargets(l);
  out = per.update(sec(3.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(per.state(), MissionState::kFinished);
}

TEST(MissionMonitor, AllFoundAloneDoesNotEndByDefault) {
  MissionMonitor m = started();
  m.onGroundTruth(truth(4, 4, 1.0));
  EXPECT_TRUE(m.update(sec(5.0)).empty());
  m.onPlannerStatus(planner(core::PlannerState::kFinished, 5.0));
  EXPECT_TRUE(m.update(sec(5.5)).empty());
  const auto out = m.update(sec(6.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].reason.find("all 4/4"), std::string::npos) << out[0].reason;
}

TEST(MissionMonitor, TimeLimitAndAbort) {
  MissionConfig c;
  c.time_limit_s = 100.0;
  MissionMonitor m = started(c);
  EXPECT_TRUE(m.update(sec(99.9)).empty());
  auto out = m.update(sec(100.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].reason.find("time limit"), std::string::npos);

  MissionMonitor a = started(c);
  const auto r = a.handleCommand(cmd(MissionCommandKind::kAbort, "battery"), sec(7.0));
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(a.state(), MissionState::kAborted);
  EXPECT_NE(a.status(sec(8)).end_reason.find("battery"), std::string::npos);
  EXPECT_TRUE(a.update(sec(200.0)).empty());   // no time-limit end after abort
  EXPECT_FALSE(a.handleCommand(cmd(MissionCommandKind::kEnd), sec(9)).accepted);
}

TEST(MissionMonitor, ReturnHomeEndsWhenPlannerIsBackIdle) {
  MissionMonitor m = started();
  ASSERT_TRUE(m.handleCommand(cmd(MissionCommandKind::kReturnHome), sec(10)).accepted);
  EXPECT_EQ(m.state(), MissionState::kReturning);
  m.onPlannerStatus(planner(core::PlannerState::kIdle, 10.1));   // not yet returning: ignored
  EXPECT_TRUE(m.update(sec(10.2)).empty());
  m.onPlannerStatus(planner(core::PlannerState::kReturning, 11));
  EXPECT_TRUE(m.update(sec(20)).empty());
  m.onPlannerStatus(planner(core::PlannerState::kIdle, 30));
  const auto out = m.update(sec(30));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].reason.find("returned home"), std::string::npos);
}

TEST(MissionMonitor, AutoStartStaleInputAndConfig) {
  MissionConfig c;
  c.auto_start = true;
  MissionMonitor m{c};
  const auto out = m.update(sec(3));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].command, MissionCommandKind::kStart);
  EXPECT_EQ(m.status(sec(3)).started_ns, sec(3));
  m.onPlannerStatus(planner(core::PlannerState::kExploring, 5));
  m.onPlannerStatus(planner(core::PlannerState::kFinished, 4));   // stale: dropped
  EXPECT_EQ(m.inputStats().stale_planner_status, 1u);
  EXPECT_TRUE(m.update(sec(50)).empty());

  MissionConfig bad;
  bad.time_limit_s = -1;
  try {
    MissionMonitor b{bad};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time_limit_s"), std::string::npos);
  }
  bad = {};
  bad.match_tolerance_m = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace slider::ground_station
