#include "process.h"

#include <signal.h>
#include <sys/types.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace slider::test {

Process Process::spawn(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
                       const std::string& log_file) {
  if (argv.empty()) throw std::invalid_argument("spawn: empty argv");
  std::string exe = argv[0];
  if (exe.find('/') == std::string::npos) exe = binDir() + "/" + exe;
  if (!std::filesystem::exists(exe)) throw std::runtime_error("spawn: no such executable " + exe);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) { dup2(fd, 1); dup2(fd, 2); close(fd); }
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> args;
    args.push_back(const_cast<char*>(exe.c_str()));
    for (std::size_t i = 1; i < argv.size(); ++i) args.push_back(const_cast<char*>(argv[i].c_str()));
    args.push_back(nullptr);
    execv(exe.c_str(), args.data());
    _exit(127);
  }
  setpgid(pid, pid);
  Process p;
  p.pid_ = pid;
  p.log_ = log_file;
  return p;
}

Process::Process(Process&& o) noexcept : pid_(o.pid_), status_(o.status_), reaped_(o.reaped_), log_(std::move(o.log_)) { o.pid_ = -1; }
Process& Process::operator=(Process&& o) noexcept {
  if (this != &o) {
    this->~Process();
    pid_ = o.pid_; status_ = o.status_; reaped_ = o.reaped_; log_ = std::move(o.log_);
    o.pid_ = -1;
  }
  return *this;
}

Process::~Process() {
  if (pid_ <= 0) return;
  if (!reaped_) {
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
    reaped_ = true;
  }
  pid_ = -1;
}

bool Process::running() {
  if (pid_ <= 0 || reaped_) return false;
  const pid_t r = waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) { reaped_ = true; return false; }
  return true;
}

void Process::signal(int sig) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, sig);
}

int Process::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (pid_ <= 0) return -1;
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

std::string binDir() {
  const char* d = std::getenv("SLIDER_BIN_DIR");
  if (!d) throw std::runtime_error("SLIDER_BIN_DIR is not set (run the test through ctest)");
  return d;
}

std::string sourceDir() {
  const char* d = std::getenv("SLIDER_SOURCE_DIR");
  if (!d) throw std::runtime_error("SLIDER_SOURCE_DIR is not set (run the test through ctest)");
  return d;
}

std::uint32_t randomDomain() {
  // Domain ids 1..99 and 200..230 (Cyclone's range is 0..232; launch_scripts/lib.sh's
  // claim_domain gives run_sim.sh stacks 100..199), claimed as claim_domain does: a lock
  // directory ${TMPDIR:-/tmp}/slider-domains/<id> holding the owner's pid, a claim whose owner
  // is gone taken over. Test processes running in parallel (ctest -j) then never share one; a
  // process keeps its claims until it exits (removed then; forked children exit with _exit).
  // Random start, seeded from the device, the pid and the time.
  std::random_device rd;
  std::seed_seq seq{rd(), static_cast<unsigned>(getpid()),
                    static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count())};
  std::mt19937 rng(seq);
  std::vector<std::uint32_t> ids;
  for (std::uint32_t d = 1; d <= 230; ++d)
    if (d < 100 || d > 199) ids.push_back(d);
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path base = std::filesystem::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") / "slider-domains";
  std::error_code ec;
  std::filesystem::create_directories(base, ec);
  const std::size_t start = rng() % ids.size();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::uint32_t d = ids[(start + i) % ids.size()];
    const std::filesystem::path dir = base / std::to_string(d);
    bool mine = ::mkdir(dir.c_str(), 0755) == 0;
    if (!mine) {  // held: take it over when its owner is gone
      pid_t owner = 0;
      std::ifstream(dir / "pid") >> owner;
      if (owner > 0 && (::kill(owner, 0) == 0 || errno != ESRCH)) continue;
      std::filesystem::remove_all(dir, ec);
      mine = ::mkdir(dir.c_str(), 0755) == 0;
    }
    if (!mine) continue;
    std::ofstream(dir / "pid") << getpid() << "\n";
    static std::vector<std::filesystem::path> claimed;  // released at exit (a crash leaves a stale claim)
    if (claimed.empty()) std::atexit([] {
      std::error_code e;
      for (const auto& c : claimed) std::filesystem::remove_all(c, e);
    });
    claimed.push_back(dir);
    return d;
  }
  throw std::runtime_error("randomDomain: no free DDS domain in 1..99, 200..230 (see " + base.string() + ")");
}

std::map<std::string, std::string> ddsEnv(std::uint32_t domain) {
  return {{"CYCLONEDDS_URI", "file://" + sourceDir() + "/config/dds/loopback.xml"},
          {"SLIDER_DOMAIN", std::to_string(domain)},
          {"SLIDER_CONFIG_DIR", sourceDir() + "/config"}};
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tempDir(const std::string& prefix) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp " + tmpl + ": " + std::strerror(errno));
  // Removed when the process exits, unless a test of it failed (the logs are then the evidence)
  // or SLIDER_KEEP_TEST_DIRS is set. Forked children exit with _exit and never run this.
  static std::vector<std::string> made;
  if (made.empty()) std::atexit([] {
    const char* keep = std::getenv("SLIDER_KEEP_TEST_DIRS");
    const auto* unit = ::testing::UnitTest::GetInstance();
    if ((keep != nullptr && *keep != '\0') || unit->Failed()) {
      for (const auto& d : made) std::fprintf(stderr, "test directory kept: %s\n", d.c_str());
      return;
    }
    std::error_code e;
    for (const auto& d : made) std::filesystem::remove_all(d, e);
  });
  made.push_back(tmpl);
  return tmpl;
}

bool waitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

}  // namespace slider::test
