// The real slider_planner process on a private DDS domain: the mission's home (first odometry
// position) survives a kill -9 through planner.home_file, so RETURN_HOME after a restart
// flies to where the mission started, not to where the restart happened; a malformed home
// file is reported and replaced.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "bus.h"
#include "process.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;
using core::Vec3;

Process spawnPlanner(const std::string& dir, std::uint32_t domain, const std::string& home_file, const std::string& log) {
  return Process::spawn({"slider_planner", "--set", "planner.home_file=" + home_file}, ddsEnv(domain), dir + "/" + log);
}

// An empty map keyframe around the origin (so the local planner has a window) and odometry
// at p until the planner has read it.
void feed(Bus& bus, const Vec3& p, int samples) {
  auto& map_w = bus.writer<msg::topics::MapKeyframe>();
  auto& odom_w = bus.writer<msg::topics::Odom>();
  EXPECT_TRUE(bus.spinUntil([&] { return odom_w.matchedReaders() > 0 && map_w.matchedReaders() > 0; }, 10s));
  bus.spinFor(300ms);
  core::MapUpdate kf;
  kf.stamp_ns = 1'000'000'000;
  kf.keyframe = true;
  kf.resolution_m = 0.1;
  kf.inflation_radius_m = 0.4;
  kf.window_size_i = core::Vec3i(301, 301, 81);
  kf.window_center_i = core::Vec3i(0, 0, 15);
  map_w.write(kf);
  for (int k = 0; k < samples; ++k) {
    core::Odometry o;
    o.stamp_ns = 1'000'000'000 + k * 20'000'000LL;
    o.seq = static_cast<std::uint32_t>(k);
    o.pose_w.position = p;
    odom_w.write(o);
    bus.spinFor(20ms);
  }
}

Vec3 parseHome(const std::string& f) {
  std::ifstream in(f);
  Vec3 h = Vec3::Constant(std::nan(""));
  in >> h.x() >> h.y() >> h.z();
  return h;
}

TEST(PlannerNode, HomeSurvivesARestartAndReturnHomeFliesThere) {
  const std::string dir = tempDir("slider_planner");
  const std::string home = dir + "/planner.home";
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  {
    Process first = spawnPlanner(dir, domain, home, "first.log");
    feed(bus, Vec3(1.0, 2.0, 1.5), 10);
    ASSERT_TRUE(bus.spinUntil([&] { return std::filesystem::exists(home); }, 10s)) << readFile(dir + "/first.log");
    first.signal(SIGKILL);
    first.wait(5s);
  }
  EXPECT_TRUE((parseHome(home) - Vec3(1.0, 2.0, 1.5)).norm() < 1e-9) << readFile(home);

  Process second = spawnPlanner(dir, domain, home, "second.log");
  auto& traj = bus.collect<msg::topics::PlanningTrajectory>();
  feed(bus, Vec3(6.0, 2.0, 1.5), 70);  // 1.4 s: the seen floor sweeps a pose 1 s late (sweep_delay_s)
  auto& cmd_w = bus.writer<msg::topics::MissionCommands>();
  ASSERT_TRUE(bus.spinUntil([&] { return cmd_w.matchedReaders() > 0; }, 10s));
  traj.clear();
  core::MissionCommand c;
  c.command = core::MissionCommandKind::kReturnHome;
  c.issuer = "planner_node_test";
  cmd_w.write(c);
  // A trajectory from the restart position (6, 2) back toward the first process's home (1, 2).
  ASSERT_TRUE(bus.spinUntil(
      [&] {
        for (const auto& t : traj) {
          if (t.pieces.empty() || t.duration() < 0.5) continue;
          const Vec3 end = t.evaluateLocal(t.duration()).position;
          if ((end - Vec3(1.0, 2.0, 1.5)).norm() < 0.5) return true;
        }
        return false;
      },
      10s))
      << readFile(dir + "/second.log");
  EXPECT_NE(readFile(dir + "/second.log").find("restored from"), std::string::npos) << readFile(dir + "/second.log");
  EXPECT_TRUE((parseHome(home) - Vec3(1.0, 2.0, 1.5)).norm() < 1e-9) << readFile(home);
  second.signal(SIGINT);
  EXPECT_EQ(second.wait(5s), 0);
  std::filesystem::remove_all(dir);
}

TEST(PlannerNode, MalformedHomeFileIsReportedAndReplaced) {
  const std::string dir = tempDir("slider_planner");
  const std::string home = dir + "/planner.home";
  { std::ofstream(home) << "1.0 nan\n"; }
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  Process p = spawnPlanner(dir, domain, home, "planner.log");
  feed(bus, Vec3(3.0, -1.0, 2.0), 10);
  ASSERT_TRUE(bus.spinUntil([&] { return (parseHome(home) - Vec3(3.0, -1.0, 2.0)).norm() < 1e-9; }, 10s))
      << readFile(home) << readFile(dir + "/planner.log");
  const std::string log = readFile(dir + "/planner.log");
  EXPECT_NE(log.find("home file " + home + " is not 'x y z'"), std::string::npos) << log;
  p.signal(SIGINT);
  EXPECT_EQ(p.wait(5s), 0);
  std::filesystem::remove_all(dir);
}

TEST(PlannerNode, SlidingMapRestartClearsTheSeenFloor) {
  // map/update numbered 1..40 by one writer, then from 1 again by a new one (a restarted
  // sliding_map, empty window): the space the old map had in view is no longer known, so the
  // seen floor is cleared.
  const std::string dir = tempDir("slider_planner");
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  Process p = spawnPlanner(dir, domain, dir + "/planner.home", "planner.log");
  feed(bus, Vec3(0.0, 0.0, 1.5), 5);
  auto send = [&](dds::Writer<msg::topics::MapUpdates>& w, Bus& b, std::uint32_t k) {
    core::MapUpdate u;
    u.stamp_ns = 2'000'000'000 + k * 100'000'000LL;
    u.keyframe = true;
    u.resolution_m = 0.1;
    u.inflation_radius_m = 0.4;
    u.window_size_i = core::Vec3i(301, 301, 81);
    u.window_center_i = core::Vec3i(0, 0, 15);
    w.write(u);  // the writer numbers its samples from 1
    b.spinFor(10ms);
  };
  auto& first = bus.writer<msg::topics::MapUpdates>();
  ASSERT_TRUE(bus.spinUntil([&] { return first.matchedReaders() > 0; }, 10s));
  for (std::uint32_t k = 1; k <= 40; ++k) send(first, bus, k);
  bus.spinFor(300ms);
  EXPECT_EQ(readFile(dir + "/planner.log").find("seen floor cleared"), std::string::npos) << readFile(dir + "/planner.log");
  Bus restarted(domain);
  auto& second = restarted.writer<msg::topics::MapUpdates>();
  ASSERT_TRUE(restarted.spinUntil([&] { return second.matchedReaders() > 0; }, 10s));
  send(second, restarted, 41);
  EXPECT_TRUE(bus.spinUntil([&] { return readFile(dir + "/planner.log").find("seen floor cleared") != std::string::npos; }, 5s))
      << readFile(dir + "/planner.log");
  p.signal(SIGINT);
  EXPECT_EQ(p.wait(5s), 0);
  std::filesystem::remove_all(dir);
}

TEST(PlannerNode, SeenFloorKeepsSweepingWhenTheOdometryStampGoesBack) {
  // Odometry stamped 1.0..1.98 s, then from 0.1 s again (a restarted simulator's clock): the
  // planner sweeps its seen floor at every new stamp period either way (stage planner.seen_floor
  // on diag/stats), it does not wait for the clock to pass the old stamps.
  const std::string dir = tempDir("slider_planner");
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  auto& stats = bus.collect<msg::topics::DiagStats>();
  Process p = spawnPlanner(dir, domain, dir + "/planner.home", "planner.log");
  feed(bus, Vec3(0.0, 0.0, 1.5), 50);  // 1.00..1.98 s: one sweep per 0.1 s
  auto sweeps = [&] {
    std::uint64_t n = 0;
    for (const auto& s : stats)
      if (s.component == "planner")
        for (const auto& st : s.stages)
          if (st.name == "planner.seen_floor") n = std::max(n, st.count);
    return n;
  };
  ASSERT_TRUE(bus.spinUntil([&] { return sweeps() >= 9; }, 10s)) << readFile(dir + "/planner.log");
  const std::uint64_t before = sweeps();
  auto& odom_w = bus.writer<msg::topics::Odom>();
  for (int k = 0; k < 25; ++k) {  // 0.10..0.58 s, all before the last sweep's stamp
    core::Odometry o;
    o.stamp_ns = 100'000'000 + k * 20'000'000LL;
    o.seq = static_cast<std::uint32_t>(100 + k);
    o.pose_w.position = Vec3(2.0, 0.0, 1.5);
    odom_w.write(o);
    bus.spinFor(20ms);
  }
  EXPECT_TRUE(bus.spinUntil([&] { return sweeps() >= before + 4; }, 5s))
      << "sweeps " << before << " -> " << sweeps() << "\n" << readFile(dir + "/planner.log");
  p.signal(SIGINT);
  EXPECT_EQ(p.wait(5s), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace slider::test
