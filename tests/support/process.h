#pragma once
// Test support: start real component processes, stop them, and make sure none survives.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace slider::test {

class Process {
 public:
  // Starts argv[0] (absolute path or name inside binDir()) with extra environment variables,
  // stdout+stderr to log_file. The process gets its own process group.
  static Process spawn(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
                       const std::string& log_file);
  Process() = default;
  Process(Process&& o) noexcept;
  Process& operator=(Process&& o) noexcept;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process();  // SIGKILLs the process group if still running, and reaps it

  [[nodiscard]] int pid() const { return pid_; }
  [[nodiscard]] bool running();
  void signal(int sig);
  // Waits for exit; returns the exit code, 128+signal if killed, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout);
  [[nodiscard]] const std::string& logFile() const { return log_; }

 private:
  int pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
  std::string log_;
};

std::string binDir();          // $SLIDER_BIN_DIR (set by CTest)
std::string sourceDir();       // $SLIDER_SOURCE_DIR
std::uint32_t randomDomain();  // a domain id in [1, 99] or [200, 230] claimed for this process (see process.cpp)
// Environment for a loopback-only private DDS domain.
std::map<std::string, std::string> ddsEnv(std::uint32_t domain);
std::string readFile(const std::string& path);
// A fresh directory under $TMPDIR, removed at exit unless a test failed or
// SLIDER_KEEP_TEST_DIRS is set (its path is then printed).
std::string tempDir(const std::string& prefix);
// Polls `pred` every 20 ms until true or timeout; returns pred().
bool waitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

}  // namespace slider::test
