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

// Lockstep is deterministic: the same seed and config give the same flight and the same
// report, sample for sample (positions in the report are the odometry the ground station
// logged at 10 Hz of sim time), whatever the scheduling of the processes. The ground station
// is a lockstep participant (run_sim.sh), so its mission start and end fall on the same step
// in both runs too.
TEST(MissionQuick, LockstepTwiceWithOneSeedGivesTheSameTrajectory) {
  const std::vector<std::string> args{"--seed", "3", "--time-limit", "25"};
  const MissionRun a = runMission(args, std::chrono::seconds(600));
  const MissionRun b = runMission(args, std::chrono::seconds(600));
  ASSERT_EQ(a.rc, 0) << a.log;
  ASSERT_EQ(b.rc, 0) << b.log;
  ASSERT_TRUE(a.report.is_object() && b.report.is_object());
  EXPECT_EQ(a.report["mission"]["started_s"], b.report["mission"]["started_s"]);
  EXPECT_EQ(a.report["mission"]["ended_s"], b.report["mission"]["ended_s"]);
  for (const char* k : {"exploration_time_s", "flight_distance_m", "flight_distance_truth_m", "targets_found_geometric"})
    EXPECT_EQ(a.report["table2"][k], b.report["table2"][k]) << k;
  const auto& ta = a.report["series"]["trajectory"];
  const auto& tb = b.report["series"]["trajectory"];
  ASSERT_GT(ta.size(), 200u) << "too short a flight to compare";
  ASSERT_EQ(ta.size(), tb.size());
  double moved = 0.0;
  for (std::size_t k = 0; k < ta.size(); ++k) {
    ASSERT_EQ(ta[k], tb[k]) << "runs diverge at sample " << k << " (t = " << ta[k][0] << " s)";
    if (k > 0)
      moved += std::hypot(ta[k][1].get<double>() - ta[k - 1][1].get<double>(), ta[k][2].get<double>() - ta[k - 1][2].get<double>());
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

// A run folder is one run's: run_sim.sh refuses one that holds anything (its state/ would be
// resumed: the frontier's clusters and pose history of the earlier run), starts nothing and
// leaves the folder as it was.
TEST(MissionQuick, AUsedRunFolderIsRefused) {
  const std::string out = tempDir("slider_mission_used");
  std::filesystem::create_directories(out + "/quick/state");
  { std::ofstream(out + "/quick/state/frontier.fcrec") << "earlier run"; }
  auto env = ddsEnv(0);
  env.erase("SLIDER_DOMAIN");
  env["SLIDER_BIN_DIR"] = binDir();
  Process run = Process::spawn({sourceDir() + "/launch_scripts/run_sim.sh", "--world", "forest", "--out", out,
                                "--run-id", "quick", "--no-camera", "--time-limit", "5"},
                               env, out + "/run_sim.log");
  EXPECT_EQ(run.wait(std::chrono::seconds(60)), 2);
  const std::string log = readFile(out + "/run_sim.log");
  EXPECT_NE(log.find("run folder " + out + "/quick already exists"), std::string::npos) << log;
  EXPECT_EQ(readFile(out + "/quick/state/frontier.fcrec"), "earlier run");
  EXPECT_FALSE(std::filesystem::exists(out + "/quick/logs"));
}

}  // namespace
}  // namespace slider::test
