#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <cstdlib>
#include <sstream>
#include <unistd.h>

#include "slider/ground_station/json_writer.h"
#include "slider/ground_station/report_writer.h"
#include "test_dirs.h"
#include "synthetic_run.h"

namespace slider::ground_station {
namespace {

namespace fs = std::filesystem;

// Removed at the end unless SLIDER_KEEP_TEST_DIRS is set (test_dirs.h).
const fs::path kBaseDir = testing::testBaseDir("gs_report_test");
fs::path baseDir() { return kBaseDir; }

fs::path tempDir(const std::string& name) {
  const fs::path d = baseDir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

ReportInput syntheticInput(const std::string& run_id) {
  MetricsAccumulator acc{MetricsConfig{}};
  HealthMonitor hm{HealthConfig{}};
  test::feedRun(acc, &hm);
  hm.update(core::fromSec(75.0));   // everyone stopped at 70 s -> lost at the end
  ReportInput in;
  in.run_id = run_id;
  in.scene = "forest";
  in.git_commit = "0123abc";
  in.config_json = R"({"planner": {"v_max": 5.0}, "note": "synthetic \"run\""})";
  in.metrics = acc.snapshot(core::fromSec(70.0));
  in.health = hm.components();
  in.health_events = hm.events();
  in.frontiers = test::someFrontiers();
  in.mission_wall_s = 30.0;   // the 60 s mission at twice real time
  return in;
}

TEST(ReportWriter, WritesJsonMarkdownAndPlots) {
  ReportConfig cfg;
  cfg.runs_dir = tempDir("runs");
  const ReportWriter w{cfg};
  const ReportFiles f = w.write(syntheticInput("forest-001"));
  EXPECT_EQ(f.dir, cfg.runs_dir / "forest-001");

  const auto j = nlohmann::json::parse(slurp(f.json));   // throws (fails the test) if invalid
  EXPECT_EQ(j["schema"], "slider.run_report/1");
  EXPECT_EQ(j["run_id"], "forest-001");
  EXPECT_EQ(j["git_commit"], "0123abc");
  EXPECT_DOUBLE_EQ(j["config"]["planner"]["v_max"].get<double>(), 5.0);
  EXPECT_EQ(j["config"]["note"], "synthetic \"run\"");
  EXPECT_NEAR(j["table2"]["exploration_time_s"].get<double>(), 60.0, 1e-6);
  EXPECT_NEAR(j["table2"]["flight_distance_m"].get<double>(), 70.0, 1e-6);
  EXPECT_NEAR(j["table2"]["topo_time_s"].get<double>(), 0.020, 1e-9);
  EXPECT_NEAR(j["table2"]["topo_cpu_s"].get<double>(), 0.016, 1e-9);
  EXPECT_NEAR(j["table2"]["sel_cpu_s"].get<double>(), 0.0112, 1e-9);
  EXPECT_NEAR(j["table2"]["completeness_perception"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["table2"]["completeness_geometric"].get<double>(), 0.75, 1e-12);
  EXPECT_EQ(j["table3"]["env_total_peak_bytes"].get<std::uint64_t>(), 1410000u);
  EXPECT_NEAR(j["table4"]["frontier_detect_mean_ms"].get<double>(), 5.0, 1e-9);
  EXPECT_EQ(j["safety"]["collisions"].get<int>(), 1);
  EXPECT_EQ(j["mission"]["state"], "finished");
  EXPECT_EQ(j["stages"].size(), 4u);
  EXPECT_FALSE(j["series"]["coverage"].empty());
  EXPECT_FALSE(j["series"]["trajectory"].empty());
  EXPECT_FALSE(j["memory"]["processes"][0]["series"].empty());
  EXPECT_EQ(j["health"]["components"].size(), 4u);
  EXPECT_TRUE(j["health"]["components"][0]["lost_at_end"].get<bool>());
  EXPECT_EQ(j["frontiers"].size(), 3u);
  EXPECT_TRUE(j["table3"]["columns"][3]["present"] == false);
  EXPECT_TRUE(j["targets"]["truth"][3]["seen_s"].is_null());   // NaN -> null
  // Compute: 4 processes at 10 % of a core; samples at 5..65 s carry 61 s of CPU deltas each.
  EXPECT_NEAR(j["compute"]["mission_sim_s"].get<double>(), 60.0, 1e-9);
  EXPECT_NEAR(j["compute"]["realtime_factor"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["compute"]["mission_cpu_s"].get<double>(), 4 * 6.1, 1e-9);
  EXPECT_NEAR(j["compute"]["cpu_per_sim_s"].get<double>(), 4 * 6.1 / 60.0, 1e-9);
  EXPECT_NEAR(j["memory"]["processes"][0]["cpu_s"].get<double>(), 7.0, 1e-9);

  const std::string md = slurp(f.markdown);
  EXPECT_NE(md.find("## Table II"), std::string::npos);
  EXPECT_NE(md.find("| Scene | Method | Exp. Tm. (s) | Flt. Dist. (m) | Avg. Vel. (m/s) | Topo. Tm. (s) | Can. Tm. (s) | Sel. Tm. (s)"),
            std::string::npos);
  EXPECT_NE(md.find("| forest | SLIDER | 60.00 | 70.00 | 1.17 | 0.020 | 0.030 | 0.014 | 50.0 (2/4) | 75.0 (3/4) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("## Table III"), std::string::npos);
  EXPECT_NE(md.find("| Obs. Map | Hist. Tree | Ori. Map | Env. Total | Map Tree | Rog Map | Mem. Total |"), std::string::npos);
  EXPECT_NE(md.find("## Table IV"), std::string::npos);
  EXPECT_NE(md.find("| SLIDER | 5.00 ± 1.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Health"), std::string::npos);
  EXPECT_NE(md.find("Restarts in total: 0"), std::string::npos);
  EXPECT_NE(md.find("| 1 | 0 | 0 |"), std::string::npos);   // safety row: 1 collision
  EXPECT_NE(md.find("Mission: 60.0 s of simulated time in 30.0 s of wall time (real-time factor 2.00); all processes "
                    "together 0.407 CPU-s per simulated second."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| frontier | 6.1 | 0.102 | 25.0 | 7.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Counters"), std::string::npos);
  EXPECT_TRUE(j["counters"].is_array());

  // Plots: exist, expected size, not blank.
  ASSERT_EQ(f.plots.size(), 3u + 4u);
  for (const auto& p : f.plots) {
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 1000u) << p;
    const cv::Mat img = cv::imread(p.string());
    ASSERT_FALSE(img.empty()) << p;
    EXPECT_EQ(img.cols, cfg.plot_width_px) << p;
    EXPECT_EQ(img.rows, cfg.plot_height_px) << p;
    cv::Scalar mean, sd;
    cv::meanStdDev(img, mean, sd);
    EXPECT_GT(sd[0] + sd[1] + sd[2], 15.0) << p << " looks blank";
    EXPECT_NE(j["plots"].dump().find(p.filename().string()), std::string::npos);
  }
  // The top view shows green (found) and red (missed) markers.
  const cv::Mat top = cv::imread((f.dir / "top_view.png").string());
  cv::Mat green, red;
  cv::inRange(top, cv::Scalar(0, 140, 0), cv::Scalar(40, 180, 40), green);
  cv::inRange(top, cv::Scalar(0, 0, 200), cv::Scalar(40, 40, 240), red);
  EXPECT_GT(cv::countNonZero(green), 100);
  EXPECT_GT(cv::countNonZero(red), 50);
}

TEST(ReportWriter, EmptyRunStillProducesValidFiles) {
  ReportConfig cfg;
  cfg.runs_dir = tempDir("empty");
  cfg.plot_width_px = 640;
  cfg.plot_height_px = 480;
  const ReportWriter w{cfg};
  ReportInput in;
  in.run_id = "empty";
  in.metrics = MetricsAccumulator{MetricsConfig{}}.snapshot(0);
  const ReportFiles f = w.write(in);
  const auto j = nlohmann::json::parse(slurp(f.json));
  EXPECT_TRUE(j["table2"]["exploration_time_s"].is_null());
  EXPECT_EQ(j["mission"]["state"], "waiting");
  EXPECT_EQ(f.plots.size(), 3u);
  for (const auto& p : f.plots) {
    const cv::Mat img = cv::imread(p.string());
    ASSERT_FALSE(img.empty());
    EXPECT_EQ(img.cols, 640);
    EXPECT_EQ(img.rows, 480);
  }
  EXPECT_NE(slurp(f.markdown).find("| - | SLIDER | - | 0.00 | - |"), std::string::npos) << slurp(f.markdown);
}

TEST(ReportWriter, RejectsBadRunIdConfigAndUnwritableDir) {
  ReportConfig cfg;
  cfg.runs_dir = tempDir("bad");
  cfg.plots = false;
  const ReportWriter w{cfg};
  ReportInput in;
  for (const char* id : {"", "..", "a/b", "x y"}) {
    in.run_id = id;
    EXPECT_THROW(w.write(in), std::invalid_argument) << id;
  }
  in.run_id = "ok";
  in.config_json = "{\"a\": 1,}";
  try {
    w.write(in);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("config_json"), std::string::npos);
  }
  in.config_json = "[1, 2]";
  EXPECT_THROW(w.write(in), std::invalid_argument);
  in.config_json = "{}";
  // A file where the run directory should be.
  std::ofstream(cfg.runs_dir / "blocked") << "x";
  in.run_id = "blocked";
  EXPECT_THROW(w.write(in), std::runtime_error);
  ReportConfig bad;
  bad.plot_width_px = 10;
  EXPECT_THROW(ReportWriter{bad}, std::invalid_argument);
}

TEST(JsonWriter, EscapesAndChecksSyntax) {
  JsonWriter j;
  j.beginObject().field("s", "a\"b\\c\n\x01").field("nan", std::nan("")).field("n", -3).key("arr").beginArray().endArray().endObject();
  const auto parsed = nlohmann::json::parse(j.str());
  EXPECT_EQ(parsed["s"], "a\"b\\c\n\x01");
  EXPECT_TRUE(parsed["nan"].is_null());
  EXPECT_EQ(parsed["n"], -3);
  EXPECT_EQ(jsonSyntaxError(j.str()), "");
  EXPECT_NE(jsonSyntaxError("{\"a\": }"), "");
  EXPECT_NE(jsonSyntaxError("[1 2]"), "");
  EXPECT_NE(jsonSyntaxError("{} x"), "");
  EXPECT_NE(jsonSyntaxError(std::string(1000, '[')), "");
  EXPECT_EQ(jsonSyntaxError(R"({"a": [1, -2.5e3, true, null, "x\u00e9"]})"), "");
  JsonWriter open;
  open.beginObject();
  EXPECT_THROW((void)open.str(), std::logic_error);
}

}  // namespace
}  // namespace slider::ground_station
