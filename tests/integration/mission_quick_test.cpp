// End-to-end missions: the whole stack, each component a real process, in lockstep on the
// forest world. Asserts on outcomes only (safety, health, targets found), never on times.
#include <algorithm>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "process.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;

struct MissionRun {
  int rc = -1;
  std::string log;
  std::string restarts;  // the supervisor's restarts.log ("<unix time> <component> <exit code>")
  nlohmann::json report;
};

MissionRun runMission(const std::vector<std::string>& extra, std::chrono::seconds wall_limit, int expect_rc = 0) {
  const std::string out = tempDir("slider_mission");
  // No --domain: run_sim.sh claims a free one in 100..199 (the tests' own are outside it).
  auto env = ddsEnv(0);
  env.erase("SLIDER_DOMAIN");
  env["SLIDER_BIN_DIR"] = binDir();
  std::vector<std::string> argv{sourceDir() + "/launch_scripts/run_sim.sh", "--world", "forest", "--mode", "lockstep",
                                "--out", out, "--run-id", "quick", "--no-camera"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Process run = Process::spawn(argv, env, out + "/run_sim.log");
  MissionRun m;
  m.rc = run.wait(wall_limit);
  m.log = readFile(out + "/run_sim.log");
  if (std::filesystem::exists(out + "/quick/logs/restarts.log")) m.restarts = readFile(out + "/quick/logs/restarts.log");
  {
    std::ifstream in(out + "/quick/report.json");
    if (in) m.report = nlohmann::json::parse(in, nullptr, false);
  }
  if (m.rc == expect_rc) {
    std::error_code ec;
    std::filesystem::remove_all(out, ec);  // the report is read; a failed run's folder stays for a look
  } else {
    std::cout << "[mission] run folder kept: " << out << std::endl;
  }
  if (!m.report.is_discarded() && m.report.is_object())
    std::cout << "[mission] exploration_time_s=" << m.report["table2"]["exploration_time_s"]
              << " distance_m=" << m.report["table2"]["flight_distance_m"]
              << " velocity=" << m.report["table2"]["average_velocity_mps"]
              << " found=" << m.report["table2"]["targets_found_geometric"] << "/" << m.report["table2"]["targets_total"]
              << " end=" << m.report["mission"]["end_reason"] << std::endl;
  return m;
}

void expectSafeAndHealthy(const MissionRun& m) {
  ASSERT_EQ(m.rc, 0) << m.log;
  ASSERT_TRUE(m.report.is_object()) << "no or corrupt report.json\n" << m.log;
  EXPECT_EQ(m.report["mission"]["state"], "finished") << m.report["mission"].dump();
  EXPECT_EQ(m.report["safety"]["collisions"], 0);
  EXPECT_EQ(m.report["safety"]["velocity_violations"], 0);
  EXPECT_EQ(m.report["safety"]["acceleration_violations"], 0);
  EXPECT_EQ(m.log.find("restart #"), std::string::npos) << "a component crashed:\n" << m.log;
  EXPECT_EQ(m.report["table2"]["targets_total"], 16);
}

// Lockstep is deterministic: the same seed and config give the same flight, sample for
// sample (positions in the report are the odometry the ground station logged at 10 Hz of
// sim time), whatever the scheduling of the processes.
TEST(MissionQuick, LockstepTwiceWithOneSeedGivesTheSameTrajectory) {
  const std::vector<std::string> args{"--seed", "3", "--time-limit", "25"};
  const MissionRun a = runMission(args, std::chrono::seconds(600));
  const MissionRun b = runMission(args, std::chrono::seconds(600));
  ASSERT_EQ(a.rc, 0) << a.log;
  ASSERT_EQ(b.rc, 0) << b.log;
  ASSERT_TRUE(a.report.is_object() && b.report.is_object());
  const auto& ta = a.report["series"]["trajectory"];
  const auto& tb = b.report["series"]["trajectory"];
  ASSERT_GT(ta.size(), 200u) << "too short a flight to compare";
  // The ground station starts the mission at its first tick after the clock starts, which can
  // fall a tick apart in sim time between two runs (seen on a loaded machine: t = 0 against
  // 0.02 s for the same first odometry sample), and the time limit runs from it. So the samples
  // are compared at their sim time (mission start + t; the ground station stores the first
  // sample of each 0.1 s bin of sim time): the first one or two and the last one may differ,
  // every other one is the same.
  const double start_a = a.report["mission"]["started_s"].get<double>();
  const double start_b = b.report["mission"]["started_s"].get<double>();
  auto simTime = [](const nlohmann::json& sample, double start) {
    return std::round((start + sample[0].get<double>()) * 1000.0) / 1000.0;   // ms: odometry comes every 20 ms
  };
  // From the later of the two second samples (the first one of a bin may differ) on.
  const double from = std::max(simTime(ta[1], start_a), simTime(tb[1], start_b));
  std::size_t ia = 0, ib = 0;
  while (ia < ta.size() && simTime(ta[ia], start_a) < from) ++ia;
  while (ib < tb.size() && simTime(tb[ib], start_b) < from) ++ib;
  ASSERT_LE(std::max(ia, ib), 2u) << "the runs' samples start " << std::max(ia, ib) << " samples apart";
  const std::size_t n = std::min(ta.size() - ia, tb.size() - ib);
  ASSERT_LE(std::max(ta.size() - ia, tb.size() - ib) - n, 1u) << "more than the last sample differs";
  double moved = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& sa = ta[ia + k];
    const auto& sb = tb[ib + k];
    ASSERT_EQ(simTime(sa, start_a), simTime(sb, start_b)) << "sample " << k << ": sampled at different sim times";
    for (int f = 1; f <= 4; ++f)
      ASSERT_EQ(sa[f], sb[f]) << "runs diverge at sim time " << simTime(sa, start_a) << " s (field " << f << ")";
    if (k > 0) {
      const auto& prev = ta[ia + k - 1];
      moved += std::hypot(sa[1].get<double>() - prev[1].get<double>(), sa[2].get<double>() - prev[2].get<double>());
    }
  }
  EXPECT_GT(moved, 10.0) << "the vehicle barely moved: the comparison proves little";
}

// Issue 10's --quick outcome, in the default suite: the forest mission (seed 1) ends with
// every target found, without a collision or a limit violation, every component up, and
// the report complete. Lockstep makes it the same flight on every machine (840 s of sim
// time to the 16th target in session 6, 1082 s in session 4; 10–15 minutes here).
TEST(MissionQuick, ForestLockstepFindsEveryTarget) {
  const MissionRun m = runMission({"--seed", "1", "--time-limit", "1500", "--set",
                                   "ground_station.mission.end_on_all_targets_found=true"},
                                  std::chrono::seconds(3000));
  expectSafeAndHealthy(m);
  if (!m.report.is_object()) return;
  EXPECT_EQ(m.report["table2"]["targets_found_geometric"], m.report["table2"]["targets_total"]);
  EXPECT_EQ(m.report["mission"]["end_reason"].get<std::string>().find("time limit"), std::string::npos);
  EXPECT_GT(m.report["table4"]["frontier_detect_count"].get<int>(), 1000);
}

// A component that refuses its config (exit 2, not restarted) leaves the stack without it:
// the ground station flags it lost (expected, never reported) and aborts the mission
// (mission.abort_on_lost, set by run_sim.sh for every component it starts) instead of letting
// the mission run to its time limit with the robot at rest; run_sim.sh exits 3 and the
// supervisor does not restart the ground station.
TEST(MissionQuick, AMissingPlannerAbortsTheMission) {
  const MissionRun m = runMission({"--seed", "1", "--time-limit", "600", "--set", "planner.no_such_key=1"},
                                  std::chrono::seconds(300), 3);
  EXPECT_EQ(m.rc, 3) << m.log;
  ASSERT_TRUE(m.report.is_object()) << "no or corrupt report.json\n" << m.log;
  EXPECT_EQ(m.report["mission"]["state"], "aborted") << m.report["mission"].dump();
  EXPECT_NE(m.report["mission"]["end_reason"].get<std::string>().find("planner lost"), std::string::npos)
      << m.report["mission"].dump();
  EXPECT_LT(m.report["mission"]["ended_s"].get<double>(), 300.0) << m.report["mission"].dump();
  EXPECT_NE(m.restarts.find(" planner 2"), std::string::npos) << m.restarts;
  EXPECT_EQ(m.restarts.find("ground_station"), std::string::npos) << m.restarts;
}

}  // namespace
}  // namespace slider::test
