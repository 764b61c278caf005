#include "slider/ground_station/supervisor_log.h"

#include <charconv>
#include <fstream>
#include <sstream>

namespace slider::ground_station {

namespace {

std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > b) f.push_back(line.substr(b, i - b));
  }
  return f;
}

template <typename T>
bool parseInt(std::string_view s, T& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::map<std::string, std::uint32_t> SupervisorLog::perComponent() const {
  std::map<std::string, std::uint32_t> m;
  for (const auto& r : restarts) ++m[r.component];
  return m;
}

void parseRestartLog(std::string_view text, const std::string& source, SupervisorLog& out) {
  std::size_t line_no = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    const auto f = fields(line);
    if (f.empty()) continue;
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    SupervisorRestart r;
    if (f.size() != 3) {
      out.bad_lines.push_back(where + "expected '<unix time> <component> <exit code>', got " +
                              std::to_string(f.size()) + " fields");
      continue;
    }
    if (!parseInt(f[0], r.unix_time_s) || r.unix_time_s < 0) {
      out.bad_lines.push_back(where + "bad unix time '" + std::string(f[0]) + "'");
      continue;
    }
    if (!parseInt(f[2], r.exit_code)) {
      out.bad_lines.push_back(where + "bad exit code '" + std::string(f[2]) + "'");
      continue;
    }
    r.component = std::string(f[1]);
    r.log = source;
    out.restarts.push_back(std::move(r));
  }
}

SupervisorLog readRestartLogs(const std::vector<std::filesystem::path>& paths) {
  SupervisorLog out;
  for (const auto& p : paths) {
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) continue;
    if (!std::filesystem::is_regular_file(p, ec)) {
      out.bad_lines.push_back(p.string() + ": not a regular file");
      continue;
    }
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    if (f && f.peek() != std::ifstream::traits_type::eof()) s << f.rdbuf();
    if (!f.is_open() || f.bad()) {
      out.bad_lines.push_back(p.string() + ": cannot be read");
      continue;
    }
    out.logs_read.push_back(p.string());
    parseRestartLog(s.str(), p.string(), out);
  }
  return out;
}

std::vector<std::filesystem::path> defaultRestartLogs(const std::filesystem::path& run_dir) {
  const auto logs = run_dir / "logs";
  return {logs / "restarts.log", logs / "companion" / "restarts.log", logs / "ground_station" / "restarts.log"};
}

}  // namespace slider::ground_station
