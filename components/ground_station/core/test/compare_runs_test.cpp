// Runs scripts/compare_runs (python3) on reports written by ReportWriter.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "slider/ground_station/report_writer.h"
#include "synthetic_run.h"

namespace slider::ground_station {
namespace {

namespace fs = std::filesystem;

struct ProcResult {
  int status = -1;
  std::string out;   // stdout + stderr
};

ProcResult runCommand(const std::string& cmd) {
  ProcResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string script() {
  const char* src = std::getenv("SLIDER_SOURCE_DIR");
  return "python3 " + (fs::path(src ? src : ".") / "scripts" / "compare_runs").string();
}

class CompareRuns : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gs_compare_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    ReportConfig cfg;
    cfg.runs_dir = dir_;
    cfg.plots = false;
    const ReportWriter w{cfg};
    for (const char* id : {"run-a", "run-b"}) {
      MetricsAccumulator acc{MetricsConfig{}};
      test::feedRun(acc);
      ReportInput in;
      in.run_id = id;
      in.scene = "forest";
      in.method = std::string(id) == "run-a" ? "SLIDER" : "greedy";
      in.metrics = acc.snapshot(core::fromSec(70.0));
      w.write(in);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CompareRuns, PrintsOneMarkdownTable) {
  const ProcResult r = runCommand(script() + " " + (dir_ / "run-a").string() + " " + (dir_ / "run-b" / "report.json").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("| Run | Method | Scene | Exp. Tm. (s) | Flt. Dist. (m) | Avg. Vel. (m/s) | Topo. Tm. (s) | "
                       "Can. Tm. (s) | Sel. Tm. (s) | Topo. CPU (s) | Can. CPU (s) | Sel. CPU (s) | Compl. AprilTag (%) | "
                       "Compl. geometric (%) |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| run-a | SLIDER | forest | 60.00 | 70.00 | 1.17 | 0.020 | 0.030 | 0.014 | 0.016 | 0.024 | 0.011 | 50.0 (2/4) | "
                       "75.0 (3/4) | 5.00 | 1.34 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| run-b | greedy | forest |"), std::string::npos) << r.out;
  int lines = 0;
  for (const char c : r.out) lines += c == '\n';
  EXPECT_EQ(lines, 4);   // header, separator, two rows

  const ProcResult labelled = runCommand(script() + " --label A --label B " + (dir_ / "run-a").string() + " " + (dir_ / "run-b").string());
  ASSERT_EQ(labelled.status, 0) << labelled.out;
  EXPECT_NE(labelled.out.find("| run-b | B | forest |"), std::string::npos) << labelled.out;
}

// Rewrites fields of a run's report.json: every target found, no collision, an exploration time.
void makeGood(const fs::path& run, double exploration_s) {
  const fs::path f = run / "report.json";
  nlohmann::json j;
  { std::ifstream in(f); in >> j; }
  j["table2"]["targets_found_geometric"] = j["table2"]["targets_total"];
  j["table2"]["exploration_time_s"] = exploration_s;
  j["safety"]["collisions"] = 0;
  std::ofstream(f, std::ios::trunc) << j.dump();
}

TEST_F(CompareRuns, OutcomeChecksEveryTargetNoCollisionAndTheSameOutcome) {
  // The synthetic run: 3/4 targets, one collision.
  ProcResult r = runCommand(script() + " --outcome " + (dir_ / "run-a").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("outcome BAD: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3/4 targets, 1 collisions, 0 limit violations, exploration 60.0 s"), std::string::npos) << r.out;

  makeGood(dir_ / "run-a", 60.0);
  makeGood(dir_ / "run-b", 64.0);
  r = runCommand(script() + " --outcome --same-outcome " + (dir_ / "run-a").string() + " " + (dir_ / "run-b").string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("outcome ok: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("same outcome yes: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exploration 60.0 vs 64.0 s"), std::string::npos) << r.out;

  makeGood(dir_ / "run-b", 70.0);   // 14 % longer: not the same outcome
  r = runCommand(script() + " --same-outcome " + (dir_ / "run-a").string() + " " + (dir_ / "run-b").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("same outcome NO: "), std::string::npos) << r.out;

  r = runCommand(script() + " --same-outcome " + (dir_ / "run-a").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("needs at least two runs"), std::string::npos) << r.out;
}

TEST_F(CompareRuns, FailsClearlyOnCorruptOrMissingReport) {
  {
    std::ofstream f(dir_ / "run-b" / "report.json", std::ios::trunc);
    f << "{\"schema\": \"slider.run_report/1\", \"table2\": {";   // truncated
  }
  ProcResult r = runCommand(script() + " " + (dir_ / "run-a").string() + " " + (dir_ / "run-b").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("corrupt report.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run-b"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("| Run |"), std::string::npos) << "no table on error: " << r.out;

  r = runCommand(script() + " " + (dir_ / "nope").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no such report"), std::string::npos) << r.out;

  {
    std::ofstream f(dir_ / "run-b" / "report.json", std::ios::trunc);
    f << R"({"schema": "something/else"})";
  }
  r = runCommand(script() + " " + (dir_ / "run-b").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("schema"), std::string::npos) << r.out;

  {
    std::ofstream f(dir_ / "run-b" / "report.json", std::ios::trunc);
    f << R"({"schema": "slider.run_report/1", "table2": {"exploration_time_s": "fast"}, "table3": {}, "table4": {}})";
  }
  r = runCommand(script() + " " + (dir_ / "run-b").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("exploration_time_s"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace slider::ground_station
