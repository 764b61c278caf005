// Two (or three) real processes on a private DDS domain with the loopback-only config:
// delivery, late-joiner catch-up on a transient-local topic, invalid samples dropped and
// counted, clean shutdown on SIGINT/SIGTERM (also at any moment of a busy process), one-line
// start-up errors.
#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "process.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;

class DdsTransport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tempDir("slider_dds");
    env_ = ddsEnv(randomDomain());
  }
  Process probe(const std::string& tag, std::vector<std::string> sets) {
    std::vector<std::string> argv{"slider_dds_probe"};
    for (auto& s : sets) { argv.push_back("--set"); argv.push_back("probe." + s); }
    return Process::spawn(argv, env_, dir_ + "/" + tag + ".log");
  }
  std::size_t lines(const std::string& file, const std::string& prefix) {
    const std::string s = readFile(file);
    std::size_t n = 0, pos = 0;
    while ((pos = s.find(prefix, pos)) != std::string::npos) { ++n; pos += prefix.size(); }
    return n;
  }
  std::string dir_;
  std::map<std::string, std::string> env_;
};

TEST_F(DdsTransport, DeliveryBetweenTwoProcessesAndCleanShutdown) {
  const std::string out = dir_ + "/sub.txt";
  Process sub = probe("sub", {"mode=sub_odom", "out_file=" + out});
  std::this_thread::sleep_for(300ms);
  Process pub = probe("pub", {"mode=pub_odom", "count=40", "period_s=0.02"});
  EXPECT_TRUE(waitFor([&] { return lines(out, "odom ") >= 30; }, 10s)) << readFile(out) << readFile(sub.logFile());
  // Clean shutdown within 1 s on SIGINT and SIGTERM, exit code 0.
  const auto t0 = std::chrono::steady_clock::now();
  pub.signal(SIGINT);
  sub.signal(SIGTERM);
  EXPECT_EQ(pub.wait(2s), 0) << readFile(pub.logFile());
  EXPECT_EQ(sub.wait(2s), 0) << readFile(sub.logFile());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1500ms);
}

// SIGTERM at any moment of a busy process, and again while it stops, ends it cleanly (exit 0,
// final stats), never a hang: until session 16 a signal handler set the executor's guard
// condition and could wait for ever on the Cyclone lock the interrupted main thread held (a
// lockstep frontier hung 25 min after run_sim.sh stopped it). Now a thread takes the signals.
TEST_F(DdsTransport, SigtermAtAnyMomentStopsABusyProcessCleanly) {
  const std::string out = dir_ + "/busy_sub.txt";
  Process sub = probe("busy_sub", {"mode=sub_odom", "out_file=" + out});
  for (int k = 0; k < 8; ++k) {
    Process pub = probe("busy_pub" + std::to_string(k), {"mode=pub_odom", "count=100000", "period_s=0.001"});
    ASSERT_TRUE(waitFor([&] { return readFile(pub.logFile()).find("started") != std::string::npos; }, 10s))
        << readFile(pub.logFile());
    std::this_thread::sleep_for(std::chrono::milliseconds(50 + 37 * k));  // spinning at 1 kHz
    for (int n = 0; n < 1 + k % 3; ++n) pub.signal(SIGTERM);              // and again while it stops
    EXPECT_EQ(pub.wait(5s), 0) << "round " << k << ": " << readFile(pub.logFile());
  }
  sub.signal(SIGTERM);
  EXPECT_EQ(sub.wait(5s), 0) << readFile(sub.logFile());
}

TEST_F(DdsTransport, LateJoinerCatchesUpOnTransientLocalTopic) {
  Process pub = probe("pub", {"mode=pub_status"});
  std::this_thread::sleep_for(800ms);  // the status was written before the reader existed
  const std::string out = dir_ + "/late.txt";
  Process sub = probe("late", {"mode=sub_status", "out_file=" + out});
  EXPECT_TRUE(waitFor([&] { return lines(out, "status 1 probe status 3") == 1; }, 10s)) << readFile(out) << readFile(sub.logFile());
  sub.signal(SIGINT);
  pub.signal(SIGINT);
  EXPECT_EQ(sub.wait(2s), 0);
  EXPECT_EQ(pub.wait(2s), 0);
}

TEST_F(DdsTransport, InvalidSamplesAreDroppedAndCountedNotCrashedOn) {
  const std::string out = dir_ + "/sub.txt";
  const std::string stats = dir_ + "/stats.txt";
  Process mon = probe("mon", {"mode=sub_stats", "out_file=" + stats});
  Process sub = probe("sub", {"mode=sub_odom", "out_file=" + out});
  std::this_thread::sleep_for(300ms);
  Process pub = probe("pub", {"mode=pub_bad", "count=20", "period_s=0.02"});
  // Odd samples are valid, even ones carry NaN: exactly the valid ones arrive.
  EXPECT_TRUE(waitFor([&] { return lines(out, "odom ") >= 10; }, 10s)) << readFile(out);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(lines(out, "odom "), 10u) << readFile(out);
  EXPECT_EQ(readFile(out).find("nan"), std::string::npos);
  EXPECT_TRUE(waitFor([&] { return readFile(stats).find("dropped.odom=10") != std::string::npos; }, 5s)) << readFile(stats);
  EXPECT_NE(readFile(sub.logFile()).find("pose: non-finite"), std::string::npos) << readFile(sub.logFile());
  EXPECT_TRUE(sub.running());
  for (Process* p : {&pub, &sub, &mon}) p->signal(SIGINT);
  for (Process* p : {&pub, &sub, &mon}) EXPECT_EQ(p->wait(2s), 0);
}

TEST_F(DdsTransport, StartupErrorsGiveOneClearLineAndNonZeroExit) {
  Process bad = probe("bad", {"mode=sub_odom"});  // out_file missing
  EXPECT_EQ(bad.wait(5s), 2);
  const std::string log = readFile(bad.logFile());
  EXPECT_NE(log.find("slider_probe: error:"), std::string::npos) << log;
  EXPECT_NE(log.find("probe.out_file: required"), std::string::npos) << log;

  Process typo = Process::spawn({"slider_dds_probe", "--set", "probe.mod=pub_odom"}, env_, dir_ + "/typo.log");
  EXPECT_EQ(typo.wait(5s), 2);
  EXPECT_NE(readFile(typo.logFile()).find("unknown key(s): probe.mod"), std::string::npos) << readFile(typo.logFile());

  auto env = env_;
  env["CYCLONEDDS_URI"] = "<Bogus/>";
  Process ddsbad = Process::spawn({"slider_dds_probe"}, env, dir_ + "/ddsbad.log");
  EXPECT_EQ(ddsbad.wait(5s), 2);
  EXPECT_NE(readFile(ddsbad.logFile()).find("create DDS participant"), std::string::npos) << readFile(ddsbad.logFile());
}

}  // namespace
}  // namespace slider::test
