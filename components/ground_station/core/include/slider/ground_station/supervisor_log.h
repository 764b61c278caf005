#pragma once
// The launch scripts' supervisor log (launch_scripts/lib.sh `supervise`): one line per restart,
// "<unix time s> <component> <exit code>", in <run_dir>/logs/restarts.log (run_sim.sh) or
// <run_dir>/logs/<side>/restarts.log (companion.sh, ground_station.sh). The ground station
// counts restarts itself too (a new pid on diag/stats, HealthMonitor); this is the
// supervisor's own count, which also covers a process that died before it ever reported.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace slider::ground_station {

struct SupervisorRestart {
  std::int64_t unix_time_s = 0;
  std::string component;
  int exit_code = 0;         // 137 = SIGKILL (128 + 9), 139 = SIGSEGV, ...
  std::string log;           // the file it came from
};

struct SupervisorLog {
  std::vector<std::string> logs_read;       // files found and read
  std::vector<SupervisorRestart> restarts;  // in file order
  std::vector<std::string> bad_lines;       // "<file>:<line>: <reason>" (skipped, not fatal)
  [[nodiscard]] std::map<std::string, std::uint32_t> perComponent() const;
};

// Parses the text of one restarts.log into `out` (`source` names it in bad_lines / log).
void parseRestartLog(std::string_view text, const std::string& source, SupervisorLog& out);
// Reads every file of `paths` that exists (a missing file is not an error: no restarts there).
// A file that exists but cannot be read is listed in bad_lines.
SupervisorLog readRestartLogs(const std::vector<std::filesystem::path>& paths);
// The logs the launch scripts write for a run directory: logs/restarts.log,
// logs/companion/restarts.log, logs/ground_station/restarts.log.
std::vector<std::filesystem::path> defaultRestartLogs(const std::filesystem::path& run_dir);

}  // namespace slider::ground_station
