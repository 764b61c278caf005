// slider_sim as the lockstep coordinator, a real process on a private DDS domain: while it
// waits for a participant it publishes tick 0 every 100 ms and never acks ticks itself (nobody
// waits for the coordinator's ack; acking made it take its own acks and ack those again, a busy
// loop that took 0.35 CPU-s per simulated second from the components on a 2-core machine, and
// 10 000 ticks a second went out during the join).
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "bus.h"
#include "process.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;
namespace topics = slider::msg::topics;

TEST(SimLockstep, TheCoordinatorTicksButDoesNotAck) {
  const std::uint32_t domain = randomDomain();
  Bus bus(domain);
  auto& ticks = bus.collect<topics::SimClock>();
  auto& acks = bus.collect<topics::Lockstep>();
  const std::string dir = tempDir("sim_lockstep_test");
  Process sim = Process::spawn({"slider_sim", "--clock", "sim", "--lockstep", "--set", "sim.clock.mode=lockstep", "--set",
                                "sim.lockstep.participants=[absent]", "--set", "sim.lockstep.join_timeout_s=60"},
                               ddsEnv(domain), dir + "/sim.log");
  ASSERT_TRUE(bus.spinUntil([&] { return !ticks.empty(); }, 30s)) << readFile(dir + "/sim.log");
  const std::size_t first = ticks.size();
  bus.spinFor(2s);
  const std::size_t in_2s = ticks.size() - first;
  EXPECT_GE(in_2s, 10u) << "tick 0 every 100 ms while waiting for the participant";
  EXPECT_LE(in_2s, 30u) << "tick 0 every 100 ms while waiting for the participant";
  std::size_t from_sim = 0;
  for (const auto& a : acks) from_sim += a.component == "sim" ? 1 : 0;
  EXPECT_EQ(from_sim, 0u) << acks.size() << " acks on sim/lockstep while " << ticks.size() << " ticks went out";
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(10s), 0) << readFile(dir + "/sim.log");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace slider::test
