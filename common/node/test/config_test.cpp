#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "slider/node/config.h"

namespace slider::config {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsKeptWhenKeyMissing) {
  auto c = Config::fromString("planner: {}\n", "planner.yaml");
  double v_max = 5.0;
  c.section("planner").get("v_max", v_max, {0.1, 20}, "m/s");
  EXPECT_EQ(v_max, 5.0);
  EXPECT_NO_THROW(c.checkAllUsed());
}

TEST(Config, MissingSectionsGiveDefaults) {
  auto c = Config::fromString("", "<defaults>");
  double v = 2.0;
  auto s = c.section("perception").section("detector").section("deeper");
  s.get("x", v, {0, 10});
  EXPECT_EQ(v, 2.0);
  EXPECT_FALSE(s.has("x"));
  EXPECT_NO_THROW(c.checkAllUsed({"perception"}));
  auto c2 = Config::fromString("planner:\n  local: 3\n", "p.yaml");
  EXPECT_NE(errorOf([&] { (void)c2.section("planner").section("local"); }).find("planner.local: expected a section"), std::string::npos);
}

TEST(Config, ReadsNestedValues) {
  auto c = Config::fromString("planner:\n  v_max: 3.5\n  local:\n    horizon_m: 12\n  name: fast\n", "planner.yaml");
  double v = 0, h = 0;
  std::string name;
  auto s = c.section("planner");
  s.get("v_max", v, {0.1, 20});
  s.section("local").get("horizon_m", h, {1, 50});
  s.get("name", name);
  EXPECT_EQ(v, 3.5);
  EXPECT_EQ(h, 12);
  EXPECT_EQ(name, "fast");
  EXPECT_NO_THROW(c.checkAllUsed());
}

TEST(Config, OutOfRangeNamesFileAndKeyPath) {
  auto c = Config::fromString("planner:\n  v_max: 42\n", "config/planner.yaml");
  double v = 5;
  const auto e = errorOf([&] { c.section("planner").get("v_max", v, {0.1, 20}, "m/s"); });
  EXPECT_NE(e.find("config/planner.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("planner.v_max"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_EQ(v, 5);
}

TEST(Config, WrongTypeNamesKeyPath) {
  auto c = Config::fromString("planner:\n  v_max: fast\n  enabled: maybe\n", "p.yaml");
  double v = 5;
  bool en = true;
  EXPECT_NE(errorOf([&] { c.section("planner").get("v_max", v); }).find("planner.v_max: expected a number, got 'fast'"), std::string::npos);
  EXPECT_NE(errorOf([&] { c.section("planner").get("enabled", en); }).find("planner.enabled"), std::string::npos);
}

TEST(Config, UnknownKeyIsAnError) {
  auto c = Config::fromString("planner:\n  v_max: 3\n  vmax: 4\n", "p.yaml");
  double v = 5;
  c.section("planner").get("v_max", v);
  const auto e = errorOf([&] { c.checkAllUsed(); });
  EXPECT_NE(e.find("unknown key(s): planner.vmax"), std::string::npos) << e;
}

TEST(Config, UnknownKeysOfOtherSectionsIgnoredWhenScoped) {
  auto c = Config::fromString("planner:\n  v_max: 3\nfrontier:\n  r: 1\n", "scenario.yaml");
  double v = 5;
  c.section("planner").get("v_max", v);
  EXPECT_NO_THROW(c.checkAllUsed({"planner"}));
  EXPECT_FALSE(errorOf([&] { c.checkAllUsed(); }).empty());
}

TEST(Config, MissingKeyIsNotAnErrorButMissingFileIs) {
  EXPECT_NE(errorOf([] { Config::load("/nonexistent/planner.yaml"); }).find("cannot open"), std::string::npos);
}

TEST(Config, SyntaxErrorNamesLine) {
  const auto e = errorOf([] { Config::fromString("planner:\n  v_max: [1, 2\n", "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(Config, SetOverridesFileAndCreatesKeys) {
  auto c = Config::fromString("planner:\n  v_max: 3\n", "p.yaml", {"planner.v_max=4.5", "planner.local.horizon_m=9"});
  double v = 0, h = 0;
  c.section("planner").get("v_max", v);
  c.section("planner").section("local").get("horizon_m", h);
  EXPECT_EQ(v, 4.5);
  EXPECT_EQ(h, 9);
  EXPECT_NE(errorOf([] { Config::fromString("", "p.yaml", {"novalue"}); }).find("expected key.path=value"), std::string::npos);
}

TEST(Config, LaterFilesOverrideEarlierOnes) {
  const auto dir = std::filesystem::temp_directory_path() / ("slider_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "sliding_map:\n  window_m: [30, 30, 8]\n  resolution_m: 0.1\n";
  std::ofstream(dir / "b.yaml") << "sliding_map:\n  window_m: [30, 30, 30]\n";
  auto c = Config::loadFiles({(dir / "a.yaml").string(), (dir / "b.yaml").string()});
  std::vector<double> w;
  double r = 0;
  c.section("sliding_map").get("window_m", w, 3);
  c.section("sliding_map").get("resolution_m", r);
  EXPECT_EQ(w, (std::vector<double>{30, 30, 30}));
  EXPECT_EQ(r, 0.1);
  std::filesystem::remove_all(dir);
}

TEST(Config, ChoiceAndListErrors) {
  auto c = Config::fromString("sim:\n  world: jungle\n  bounds: [1, 2]\n", "sim.yaml");
  std::string w = "forest";
  std::vector<double> b;
  EXPECT_NE(errorOf([&] { c.section("sim").getChoice("world", w, {"forest", "garage", "campus"}); }).find("not one of"), std::string::npos);
  EXPECT_NE(errorOf([&] { c.section("sim").get("bounds", b, 3); }).find("expected 3 numbers"), std::string::npos);
}

}  // namespace
}  // namespace slider::config
