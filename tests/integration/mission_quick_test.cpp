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
  // The ground station may or may not log the odometry stamped exactly at the time limit
  // before it ends the mission (clock tick and odometry of the last step race; seen once on a
  // loaded machine: 251 vs 250 samples, same distance): at most that one last sample differs.
  const std::size_t n = std::min(ta.size(), tb.size());
  ASSERT_LE(std::max(ta.size(), tb.size()) - n, 1u);
  const auto& longer = ta.size() > n ? ta : tb;
  if (longer.size() > n) {
    EXPECT_GE(longer[n][0].get<double>(), 25.0 - 1e-6) << "the extra sample is not the last one";
  }
  double moved = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(ta[i], tb[i]) << "runs diverge at sample " << i << " (t = " << ta[i][0] << " s)";
    if (i > 0) moved += std::hypot(ta[i][1].get<double>() - ta[i - 1][1].get<double>(), ta[i][2].get<double>() - ta[i - 1][2].get<double>());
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
