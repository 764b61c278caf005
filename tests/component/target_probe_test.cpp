// target_probe as a real process on hand-made reports of the forest (seed 1, targets seed 7):
// a pass in front of a target is seen (and agrees with a report that says so), a pass behind it
// is "beside or behind", a far pass "never within r_good"; a malformed report, a report whose
// targets are not the config's, and a bad trajectory are one-line errors with exit code 1.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.h"
#include "slider/sim/simulator.h"

namespace {

using slider::core::Vec3;
using slider::test::Process;

struct ProbeRun {
  int code = -1;
  std::string log;
  nlohmann::json out;
};

class TargetProbe : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = slider::test::tempDir("target_probe_test");
    slider::sim::SimulatorConfig cfg;
    cfg.world.kind = "forest";
    cfg.world.seed = 1;
    cfg.targets.seed = 7;
    const slider::sim::Simulator sim(cfg);
    targets_ = sim.targets();
    ASSERT_FALSE(targets_.empty());
  }

  // A report holding every target (seen as given) and a straight pass at 1 m/s, 10 Hz, from a
  // to b.
  std::string writeReport(const std::string& name, const Vec3& a, const Vec3& b, const std::vector<double>& seen_s) {
    nlohmann::json r;
    for (std::size_t k = 0; k < targets_.size(); ++k) {
      const Vec3& p = targets_[k].position_w;
      const double s = k < seen_s.size() ? seen_s[k] : -1.0;
      r["targets"]["truth"].push_back({{"tag_id", targets_[k].tag_id},
                                       {"position_w", {p.x(), p.y(), p.z()}},
                                       {"seen", s >= 0.0},
                                       {"seen_s", s >= 0.0 ? nlohmann::json(s) : nlohmann::json(nullptr)}});
    }
    const int steps = static_cast<int>((b - a).norm() / 0.1);
    for (int i = 0; i <= steps; ++i) {
      const Vec3 p = a + (b - a) * (static_cast<double>(i) / std::max(steps, 1));
      r["series"]["trajectory"].push_back({0.1 * i, p.x(), p.y(), p.z(), 1.0});
    }
    const std::string path = dir_ + "/" + name + ".json";
    std::ofstream(path) << r.dump();
    return path;
  }

  ProbeRun probe(const std::string& report, const std::vector<std::string>& extra = {}) {
    const std::string out = report + ".probe.json";
    std::vector<std::string> argv{"target_probe", report, "--set", "sim.world.kind=forest", "--set", "sim.world.seed=1",
                                  "--set", "sim.targets.seed=7", "--out", out};
    argv.insert(argv.end(), extra.begin(), extra.end());
    Process p = Process::spawn(argv, {}, report + ".log");
    ProbeRun r;
    r.code = p.wait(std::chrono::seconds(60));
    r.log = slider::test::readFile(report + ".log");
    if (r.code == 0) r.out = nlohmann::json::parse(slider::test::readFile(out));
    return r;
  }

  std::string dir_;
  std::vector<slider::sim::Target> targets_;
};

// Target 0's horizontal normal and a side direction along its surface.
std::pair<Vec3, Vec3> frame(const slider::sim::Target& t) {
  Vec3 n(t.normal_w.x(), t.normal_w.y(), 0.0);
  n.normalize();
  return {n, Vec3(-n.y(), n.x(), 0.0)};
}

TEST_F(TargetProbe, InFrontSeenBehindAndFarNot) {
  const auto& t0 = targets_[0];
  const auto [n, side] = frame(t0);
  // In front: 2 m out, along the surface from 1 m one side to 1 m the other.
  const Vec3 front = t0.position_w + 2.0 * n;
  const ProbeRun a = probe(writeReport("front", front - side, front + side, {0.0}));
  ASSERT_EQ(a.code, 0) << a.log;
  const auto& r0 = a.out["targets"][0];
  EXPECT_EQ(r0["reason"], "visible") << a.log;
  EXPECT_TRUE(r0["replay_agrees"].get<bool>()) << a.log;
  EXPECT_NEAR(r0["closest_m"].get<double>(), 2.0, 0.05);
  EXPECT_EQ(a.out["replay_disagreements"], 0);

  // Behind: the same pass mirrored through the tag (facing fails at every pose in range).
  const Vec3 back = t0.position_w - 2.0 * n;
  const ProbeRun b = probe(writeReport("back", back - side, back + side, {}));
  ASSERT_EQ(b.code, 0) << b.log;
  EXPECT_EQ(b.out["targets"][0]["reason"], "within r_good only beside or behind it (facing limit)") << b.log;
  EXPECT_EQ(b.out["targets"][0]["poses_visible"], 0);

  // Far in front (20 m): never within r_good.
  const Vec3 far = t0.position_w + 20.0 * n;
  const ProbeRun c = probe(writeReport("far", far - side, far + side, {}));
  ASSERT_EQ(c.code, 0) << c.log;
  EXPECT_EQ(c.out["targets"][0]["poses_within_r_good"], 0);
  EXPECT_EQ(c.out["targets"][0]["reason"].get<std::string>().rfind("never within r_good", 0), 0u) << c.log;

  // A report that says target 0 was seen at 50 s while the pass saw it at once: flagged.
  const ProbeRun d = probe(writeReport("late", front - side, front + side, {50.0}));
  ASSERT_EQ(d.code, 0) << d.log;
  EXPECT_FALSE(d.out["targets"][0]["replay_agrees"].get<bool>());
  EXPECT_EQ(d.out["replay_disagreements"], 1);
}

TEST_F(TargetProbe, BadInputIsAOneLineError) {
  const auto& t0 = targets_[0];
  const std::string good = writeReport("good", t0.position_w + Vec3(3, 0, 0), t0.position_w + Vec3(3, 1, 0), {});
  auto oneLine = [](const ProbeRun& r, const std::string& needle) {
    EXPECT_EQ(r.code, 1) << r.log;
    EXPECT_NE(r.log.find("target_probe: "), std::string::npos) << r.log;
    EXPECT_NE(r.log.find(needle), std::string::npos) << r.log;
    EXPECT_EQ(std::count(r.log.begin(), r.log.end(), '\n'), 1) << r.log;
  };
  // Another seed's targets.
  oneLine(probe(good, {"--set", "sim.targets.seed=8"}), "not the run's config");
  // Not JSON.
  const std::string junk = dir_ + "/junk.json";
  std::ofstream(junk) << "{\"series\": [1, 2";
  oneLine(probe(junk), "not JSON");
  // A NaN in the trajectory (written as a string the reader cannot take as a number).
  nlohmann::json r = nlohmann::json::parse(slider::test::readFile(good));
  r["series"]["trajectory"][0][1] = "nan";
  const std::string bad = dir_ + "/bad.json";
  std::ofstream(bad) << r.dump();
  oneLine(probe(bad), "series.trajectory");
  // No such file.
  oneLine(probe(dir_ + "/missing.json"), "cannot read");
}

}  // namespace
