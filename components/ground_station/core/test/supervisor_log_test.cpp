#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "slider/ground_station/report_writer.h"
#include "test_dirs.h"
#include "slider/ground_station/supervisor_log.h"

namespace slider::ground_station {
namespace {

namespace fs = std::filesystem;

// Removed at the end unless SLIDER_KEEP_TEST_DIRS is set (test_dirs.h).
const fs::path kBaseDir = testing::testBaseDir("gs_supervisor_test");
fs::path baseDir() { return kBaseDir; }

fs::path tempDir(const std::string& name) {
  const fs::path d = baseDir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(SupervisorLog, ParsesLinesAndCountsPerComponent) {
  SupervisorLog log;
  parseRestartLog("1765718400 frontier 137\n1765718460 planner 139\n\n1765718500 frontier 1\n", "a.log", log);
  ASSERT_EQ(log.restarts.size(), 3u);
  EXPECT_EQ(log.restarts[0].unix_time_s, 1765718400);
  EXPECT_EQ(log.restarts[0].component, "frontier");
  EXPECT_EQ(log.restarts[0].exit_code, 137);
  EXPECT_EQ(log.restarts[1].exit_code, 139);
  EXPECT_EQ(log.restarts[2].log, "a.log");
  const auto per = log.perComponent();
  EXPECT_EQ(per.at("frontier"), 2u);
  EXPECT_EQ(per.at("planner"), 1u);
  EXPECT_TRUE(log.bad_lines.empty());
}

TEST(SupervisorLog, BadLinesAreSkippedWithFileAndLine) {
  SupervisorLog log;
  parseRestartLog("garbage\n1765718400 frontier x\nsoon planner 137\n1765718400 topology 137 extra\n1765718401 viewpoint 137",
                  "logs/restarts.log", log);
  ASSERT_EQ(log.restarts.size(), 1u);   // the last line (no trailing newline) is fine
  EXPECT_EQ(log.restarts[0].component, "viewpoint");
  ASSERT_EQ(log.bad_lines.size(), 4u);
  EXPECT_EQ(log.bad_lines[0].rfind("logs/restarts.log:1: ", 0), 0u) << log.bad_lines[0];
  EXPECT_NE(log.bad_lines[1].find(":2: bad exit code 'x'"), std::string::npos) << log.bad_lines[1];
  EXPECT_NE(log.bad_lines[2].find(":3: bad unix time 'soon'"), std::string::npos) << log.bad_lines[2];
  EXPECT_NE(log.bad_lines[3].find(":4: expected"), std::string::npos) << log.bad_lines[3];
}

TEST(SupervisorLog, ReadsTheLaunchScriptLayoutAndSkipsMissingFiles) {
  const fs::path run = tempDir("layout");
  writeText(run / "logs" / "companion" / "restarts.log", "1765718400 sliding_map 137\n");
  writeText(run / "logs" / "ground_station" / "restarts.log", "1765718401 ground_station 134\n");
  // logs/restarts.log (run_sim.sh's place) does not exist here: not an error.
  const SupervisorLog log = readRestartLogs(defaultRestartLogs(run));
  EXPECT_EQ(log.logs_read.size(), 2u);
  ASSERT_EQ(log.restarts.size(), 2u);
  EXPECT_EQ(log.restarts[0].component, "sliding_map");
  EXPECT_EQ(log.restarts[1].component, "ground_station");
  EXPECT_TRUE(log.bad_lines.empty());

  fs::create_directories(run / "logs" / "restarts.log");   // a directory where the file should be
  const SupervisorLog bad = readRestartLogs({run / "logs" / "restarts.log"});
  EXPECT_TRUE(bad.logs_read.empty());
  ASSERT_EQ(bad.bad_lines.size(), 1u);
  EXPECT_NE(bad.bad_lines[0].find("not a regular file"), std::string::npos);
}

TEST(SupervisorLog, ReportCarriesTheSupervisorCount) {
  ReportInput in;
  in.run_id = "supervisor-run";
  ReportWriter w{ReportConfig{.runs_dir = tempDir("report"), .plots = false}};

  // No log found: the count is unknown (null), not 0.
  auto j = nlohmann::json::parse(w.toJson(in, {}));
  EXPECT_TRUE(j["health"]["supervisor"]["total_restarts"].is_null());
  EXPECT_NE(w.toMarkdown(in, {}).find("Supervisor restarts (restarts.log): unknown"), std::string::npos);

  in.supervisor.logs_read = {"logs/restarts.log"};
  parseRestartLog("1765718400 frontier 137\n1765718460 frontier 137\n1765718470 planner 137\nbroken\n", "logs/restarts.log",
                  in.supervisor);
  j = nlohmann::json::parse(w.toJson(in, {}));
  const auto& sv = j["health"]["supervisor"];
  EXPECT_EQ(sv["total_restarts"], 3);
  EXPECT_EQ(sv["per_component"]["frontier"], 2);
  EXPECT_EQ(sv["per_component"]["planner"], 1);
  ASSERT_EQ(sv["restarts"].size(), 3u);
  EXPECT_EQ(sv["restarts"][2]["component"], "planner");
  EXPECT_EQ(sv["restarts"][2]["exit_code"], 137);
  EXPECT_EQ(sv["bad_lines"].size(), 1u);
  const std::string md = w.toMarkdown(in, {});
  EXPECT_NE(md.find("Supervisor restarts (restarts.log): 3 (frontier 2, planner 1)."), std::string::npos) << md;
  EXPECT_NE(md.find("restarts.log skipped: logs/restarts.log:4:"), std::string::npos) << md;

  const ReportFiles files = w.write(in);
  EXPECT_TRUE(fs::exists(files.json));
}

}  // namespace
}  // namespace slider::ground_station
