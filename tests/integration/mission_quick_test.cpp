// The quick end-to-end mission (issue 10's --quick mode): the whole stack, each component a
// real process, in lockstep on the forest world, one seed. Asserts on outcomes only: the
// mission ends because no frontier is left (not by a time limit), every target is found,
// no collision, no limit violation. Times are reported, never asserted.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>

#include "process.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;

TEST(MissionQuick, ForestLockstepFindsEveryTargetSafely) {
  const std::string out = tempDir("slider_mission");
  const char* seed_env = std::getenv("SLIDER_QUICK_SEED");
  const std::string seed = seed_env ? seed_env : "1";
  auto env = ddsEnv(randomDomain());
  env["SLIDER_BIN_DIR"] = binDir();
  Process run = Process::spawn({sourceDir() + "/launch_scripts/run_sim.sh", "--world", "forest", "--seed", seed, "--mode",
                                "lockstep", "--out", out, "--run-id", "quick", "--domain", env["SLIDER_DOMAIN"],
                                "--time-limit", "1500"},
                               env, out + "/run_sim.log");
  const int rc = run.wait(1500s);
  const std::string log = readFile(out + "/run_sim.log");
  ASSERT_EQ(rc, 0) << log;
  std::ifstream in(out + "/quick/report.json");
  ASSERT_TRUE(in) << "no report.json\n" << log;
  nlohmann::json r;
  ASSERT_NO_THROW(r = nlohmann::json::parse(in));
  std::cout << "[mission] exploration_time_s=" << r["table2"]["exploration_time_s"]
            << " distance_m=" << r["table2"]["flight_distance_m"] << " velocity=" << r["table2"]["average_velocity_mps"]
            << " found=" << r["table2"]["targets_found_geometric"] << "/" << r["table2"]["targets_total"]
            << " perceived=" << r["table2"]["targets_found_perception"] << " end=" << r["mission"]["end_reason"] << std::endl;
  EXPECT_EQ(r["mission"]["state"], "finished") << r["mission"].dump();
  EXPECT_EQ(r["mission"]["end_reason"].get<std::string>().find("time limit"), std::string::npos) << r["mission"].dump();
  EXPECT_GT(r["table2"]["targets_total"].get<int>(), 0);
  EXPECT_EQ(r["table2"]["targets_found_geometric"], r["table2"]["targets_total"]);
  EXPECT_EQ(r["safety"]["collisions"], 0);
  EXPECT_EQ(r["safety"]["velocity_violations"], 0);
  EXPECT_EQ(r["safety"]["acceleration_violations"], 0);
}

}  // namespace
}  // namespace slider::test
