// Component test: the real slider_ground_station process on a private DDS domain, fed real
// diag/stats, odom, sim/truth, targets/detections and planning/status samples. It must
// auto-start the mission, flag a component whose stats stop, detect the end when the planner
// finishes, write the report, publish END and exit 0.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "bus.h"
#include "process.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;
namespace topics = msg::topics;

core::ComponentStats stats(const char* comp, std::int32_t pid, std::uint64_t n) {
  core::ComponentStats s;
  s.component = comp;
  s.pid = pid;
  s.host = "test";
  s.state = core::ComponentState::kRunning;
  s.rss_bytes = 10u << 20;
  core::StageTiming t;
  t.name = std::string(comp) + ".detect";
  t.count = n;
  t.mean_ms = t.p50_ms = t.p95_ms = t.max_ms = t.last_ms = 5.0;
  s.stages.push_back(t);
  s.memory_bytes.push_back({"frontier.m_obs", 1000 * n});
  return s;
}

TEST(GroundStationNode, EndsMissionWritesReportAndFlagsLostComponent) {
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  auto& stats_w = bus.writer<topics::DiagStats>();
  auto& planner_w = bus.writer<topics::PlanningStatus>();
  auto& truth_w = bus.writer<topics::SimTruth>();
  auto& odom_w = bus.writer<topics::Odom>();
  auto& cmds = bus.collect<topics::MissionCommands>();
  auto& status = bus.collect<topics::MissionStatusTopic>();

  const std::string dir = tempDir("gs_node_test");
  const std::string run_dir = dir + "/runs/node-test";
  Process p = Process::spawn({"slider_ground_station", "--domain", std::to_string(domain),
                              "--set", "ground_station.run_dir=" + run_dir,
                              "--set", "ground_station.scene=unit",
                              "--set", "ground_station.mission.auto_start=true",
                              "--set", "ground_station.mission.min_mission_time_s=0",
                              "--set", "ground_station.mission.planner_finished_hold_s=0.3",
                              "--set", "ground_station.status_period_s=0.5",
                              "--set", "ground_station.report.plot_width_px=640",
                              "--set", "ground_station.report.plot_height_px=480",
                              // every section given: common/node's Config::section throws on an
                              // absent section (yaml-cpp zombie node), see the report of issue 8
                              "--set", "ground_station.health.lost_timeout_s=2",
                              "--set", "ground_station.metrics.series_sample_s=0.5"},
                             ddsEnv(domain), dir + "/gs.log");
  ASSERT_TRUE(bus.spinUntil([&] { return !status.empty(); }, 10s)) << readFile(dir + "/gs.log");

  // 3 s of "flight": frontier reports all along, sliding_map once at the start only.
  stats_w.write(stats("sliding_map", 7, 1));
  for (int k = 0; k < 30; ++k) {
    core::Odometry o;
    o.stamp_ns = k;
    o.pose_w.position = core::Vec3(0.1 * k, 0, 1);
    odom_w.write(o);
    if (k % 3 == 0) stats_w.write(stats("frontier", 8, static_cast<std::uint64_t>(k)));
    core::GroundTruth g;
    g.stamp_ns = k;
    g.coverage = 0.01 * k;
    g.world_bounds_w.extend(core::Vec3(-1, -1, 0));   // an empty (infinite) box is invalid on the wire
    g.world_bounds_w.extend(core::Vec3(10, 10, 3));
    core::TargetTruth t;
    t.tag_id = 3;
    t.seen = k > 10;
    g.targets.push_back(t);
    truth_w.write(g);
    bus.spinFor(100ms);
  }
  core::PlannerStatus ps;
  ps.state = core::PlannerState::kFinished;
  planner_w.write(ps);
  ASSERT_TRUE(bus.spinUntil(
      [&] {
        for (const auto& c : cmds)
          if (c.command == core::MissionCommandKind::kEnd && c.issuer == "ground_station") return true;
        return false;
      },
      10s))
      << readFile(dir + "/gs.log");
  EXPECT_EQ(p.wait(10s), 0) << readFile(dir + "/gs.log");

  const auto j = nlohmann::json::parse(readFile(run_dir + "/report.json"));
  EXPECT_EQ(j["mission"]["state"], "finished");
  EXPECT_NE(j["mission"]["end_reason"].get<std::string>().find("planner finished"), std::string::npos);
  EXPECT_EQ(j["table2"]["targets_total"], 1);
  EXPECT_EQ(j["table2"]["targets_found_geometric"], 1);
  bool sliding_lost = false, frontier_seen = false;
  for (const auto& c : j["health"]["components"]) {
    if (c["component"] == "sliding_map") sliding_lost = c["lost_count"].get<int>() >= 1;
    if (c["component"] == "frontier") frontier_seen = c["samples"].get<int>() >= 5;
  }
  EXPECT_TRUE(sliding_lost) << j["health"].dump();
  EXPECT_TRUE(frontier_seen) << j["health"].dump();
  // Per-topic input: all 30 odometry samples, each ~13 doubles + header serialized; sim/truth
  // larger (a target list) and counted too.
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> traffic;
  for (const auto& t : j["traffic"]["topics"])
    traffic[t["topic"].get<std::string>()] = {t["samples"].get<std::uint64_t>(), t["bytes"].get<std::uint64_t>()};
  ASSERT_TRUE(traffic.count(topics::Odom::kName)) << j["traffic"].dump();
  EXPECT_EQ(traffic[topics::Odom::kName].first, 30u);
  EXPECT_GE(traffic[topics::Odom::kName].second, 30u * 13u * 8u) << j["traffic"].dump();
  EXPECT_LE(traffic[topics::Odom::kName].second, 30u * 400u) << j["traffic"].dump();
  EXPECT_GT(traffic[topics::SimTruth::kName].second, 0u);
  EXPECT_GT(j["traffic"]["wall_s"].get<double>(), 2.0);
  EXPECT_NE(readFile(run_dir + "/report.md").find("## Ground station input per topic"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(run_dir + "/report.md"));
  EXPECT_TRUE(std::filesystem::exists(run_dir + "/top_view.png"));
  EXPECT_NE(readFile(dir + "/gs.log").find("sliding_map LOST"), std::string::npos) << readFile(dir + "/gs.log");
  std::filesystem::remove_all(dir);
}

TEST(GroundStationNode, OneShotCommandReachesTheBus) {
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  auto& cmds = bus.collect<topics::MissionCommands>();
  const std::string dir = tempDir("gs_node_cmd");
  Process p = Process::spawn({"slider_ground_station", "--domain", std::to_string(domain), "--set",
                              "ground_station.command=pause", "--set", "ground_station.command_reason=test",
                              "--set", "ground_station.mission.auto_start=false", "--set",
                              "ground_station.health.lost_timeout_s=2", "--set",
                              "ground_station.metrics.series_sample_s=0.5", "--set", "ground_station.report.plots=false"},
                             ddsEnv(domain), dir + "/gs.log");
  // Only this process's one-shot command counts (another test's ground station could share
  // the random domain and auto-start its own mission).
  auto mine = [&]() -> const core::MissionCommand* {
    for (const auto& c : cmds)
      if (c.issuer == "operator") return &c;
    return nullptr;
  };
  ASSERT_TRUE(bus.spinUntil([&] { return mine() != nullptr; }, 10s)) << readFile(dir + "/gs.log");
  EXPECT_EQ(mine()->command, core::MissionCommandKind::kPause);
  EXPECT_EQ(mine()->reason, "test");
  EXPECT_EQ(p.wait(10s), 0) << readFile(dir + "/gs.log");
  std::filesystem::remove_all(dir);
}

TEST(GroundStationNode, AbortsTheMissionWhenARequiredComponentIsLost) {
  // mission.abort_on_lost: the planner is expected but never reports (e.g. it refused its
  // config): the mission is aborted, ABORT names it, the report says so and the process exits 3.
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  auto& stats_w = bus.writer<topics::DiagStats>();
  auto& cmds = bus.collect<topics::MissionCommands>();
  const std::string dir = tempDir("gs_node_lost");
  const std::string run_dir = dir + "/runs/lost-test";
  Process p = Process::spawn({"slider_ground_station", "--domain", std::to_string(domain),
                              "--set", "ground_station.run_dir=" + run_dir,
                              "--set", "ground_station.mission.auto_start=true",
                              "--set", "ground_station.mission.abort_on_lost=[planner]",
                              "--set", "ground_station.health.lost_timeout_s=1",
                              "--set", "ground_station.health.expected_components=[frontier,planner]",
                              "--set", "ground_station.metrics.series_sample_s=0.5",
                              "--set", "ground_station.report.plots=false"},
                             ddsEnv(domain), dir + "/gs.log");
  auto abort = [&]() -> const core::MissionCommand* {
    for (const auto& c : cmds)
      if (c.command == core::MissionCommandKind::kAbort && c.issuer == "ground_station") return &c;
    return nullptr;
  };
  ASSERT_TRUE(bus.spinUntil(
      [&] {
        stats_w.write(stats("frontier", 8, 1));  // present all along: not the one lost
        return abort() != nullptr;
      },
      15s))
      << readFile(dir + "/gs.log");
  EXPECT_NE(abort()->reason.find("planner lost (expected component never reported)"), std::string::npos) << abort()->reason;
  EXPECT_EQ(abort()->reason.find("frontier"), std::string::npos) << abort()->reason;
  EXPECT_EQ(p.wait(10s), 3) << readFile(dir + "/gs.log");
  const auto j = nlohmann::json::parse(readFile(run_dir + "/report.json"));
  EXPECT_EQ(j["mission"]["state"], "aborted");
  EXPECT_NE(j["mission"]["end_reason"].get<std::string>().find("planner lost"), std::string::npos) << j["mission"].dump();
  std::filesystem::remove_all(dir);
}

TEST(GroundStationNode, AnEmptyNameInAbortOnLostIsRejected) {
  const std::uint32_t domain = randomDomain();
  const std::string dir = tempDir("gs_node_badlost");
  Process p = Process::spawn({"slider_ground_station", "--domain", std::to_string(domain), "--set",
                              "ground_station.mission.abort_on_lost=[planner, '']"},
                             ddsEnv(domain), dir + "/gs.log");
  EXPECT_EQ(p.wait(10s), 2) << readFile(dir + "/gs.log");
  EXPECT_NE(readFile(dir + "/gs.log").find("ground_station.mission.abort_on_lost: empty component name"), std::string::npos)
      << readFile(dir + "/gs.log");
  std::filesystem::remove_all(dir);
}

// slider_echo prints what it hears, and says once when it has heard nothing for 5 s: a wrong
// domain or DDS profile (a run's CYCLONEDDS_URI) looks like silence otherwise.
TEST(GroundStationNode, EchoPrintsWhatItHearsAndSaysWhenItHearsNothing) {
  const std::uint32_t domain = randomDomain();
  const std::string dir = tempDir("echo_test");
  const std::string quiet_log = dir + "/quiet.log", echo_log = dir + "/echo.log";
  const std::string complaint = "slider_echo: nothing received in 5 s on domain " + std::to_string(domain);
  Process quiet = Process::spawn({"slider_echo", "--domain", std::to_string(domain), "planning/status"}, ddsEnv(domain), quiet_log);
  EXPECT_TRUE(waitFor([&] { return readFile(quiet_log).find(complaint) != std::string::npos; }, 15s)) << readFile(quiet_log);
  Bus bus(domain);
  auto& status_w = bus.writer<topics::PlanningStatus>();
  Process echo = Process::spawn({"slider_echo", "--domain", std::to_string(domain), "planning/status"}, ddsEnv(domain), echo_log);
  core::PlannerStatus ps;
  ps.state = core::PlannerState::kExploring;
  ps.detail = "echo-test";
  int spins = 0;
  EXPECT_TRUE(bus.spinUntil(
      [&] {
        if (spins++ % 10 == 0) status_w.write(ps);
        return readFile(echo_log).find("state=exploring") != std::string::npos &&
               readFile(echo_log).find("detail='echo-test'") != std::string::npos;
      },
      15s))
      << readFile(echo_log);
  bus.spinFor(6s);  // past the 5 s: it heard something, so no complaint
  EXPECT_EQ(readFile(echo_log).find("nothing received"), std::string::npos) << readFile(echo_log);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace slider::test
