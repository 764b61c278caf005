#include "slider/node/context.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <pthread.h>
#include <thread>

#ifndef SLIDER_SOURCE_CONFIG_DIR
#define SLIDER_SOURCE_CONFIG_DIR "config"
#endif

namespace slider::node {
namespace {

std::mutex g_executor_mutex;  // the signal thread uses g_executor only under it (spin's end clears it)
dds::Executor* g_executor = nullptr;
bool g_spun = false;  // a Context has spun: a signal after it is a stop already under way

config::Config loadConfig(const NodeOptions& o) {
  return config::Config::loadFiles(o.config_files, o.overrides);
}

}  // namespace

void takeStopSignals() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread created after this
    std::thread([set] {
      for (;;) {
        int sig = 0;
        if (sigwait(&set, &sig) != 0) continue;
        const std::lock_guard<std::mutex> lock(g_executor_mutex);
        if (g_executor != nullptr) g_executor->requestStop();  // an ordinary thread: Cyclone's locks are fine here
        else if (!g_spun) std::_Exit(128 + sig);              // not spinning yet: as the default action
        // after spin: the process is already stopping
      }
    }).detach();
  });
}

std::string defaultConfigDir() {
  if (const char* d = std::getenv("SLIDER_CONFIG_DIR")) return d;
  return SLIDER_SOURCE_CONFIG_DIR;
}

Context::Context(NodeOptions options)
    : options_(std::move(options)),
      config_(loadConfig(options_)),
      stats_(options_.name),
      participant_(options_.domain, dds::QosOptions{options_.lockstep}),
      executor_(participant_) {
  if (options_.lockstep && !options_.sim_clock) throw std::invalid_argument("--lockstep needs --clock sim");
  stats_writer_ = &advertise<msg::topics::DiagStats>();
  if (options_.sim_clock) {
    executor_.setClock([this] { return last_tick_ ? last_tick_->sim_time_ns : TimeNs{0}; }, true);
    subscribe<msg::topics::SimClock>([this](core::ClockTick&& t) {
      if (last_tick_ && t.step <= last_tick_->step && t.sim_time_ns >= last_tick_->sim_time_ns && t.step != 0) return;
      last_tick_ = t;
      ack_dirty_ = true;
      // Before this tick's timers (the executor fires them after the readers).
      const std::size_t n = t.mode == core::ClockMode::kLockstep ? held_.release(t.released) : held_.releaseAll();
      if (n > 0) stats_.add("lockstep.released", n);
    });
  }
  if (options_.lockstep) {
    ack_writer_ = &advertise<msg::topics::Lockstep>();
    executor_.addHook([this](std::size_t handled) { publishAck(handled); });
  }
  subscribe<msg::topics::MissionCommands>([this](core::MissionCommand&& c) { handleMission(std::move(c)); });
  every(options_.stats_period_s, [this](TimeNs now) { publishStats(now); });
}

Context::~Context() = default;

TimeNs Context::now() const {
  if (options_.sim_clock) return last_tick_ ? last_tick_->sim_time_ns : 0;
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void Context::every(double period_s, std::function<void(TimeNs)> cb) {
  if (!(period_s > 0)) throw std::invalid_argument("timer period must be > 0 s");
  executor_.addTimer(static_cast<TimeNs>(period_s * 1e9), std::move(cb));
}

void Context::onMissionCommand(std::function<void(const core::MissionCommand&)> cb) { mission_cbs_.push_back(std::move(cb)); }
void Context::onShutdown(std::function<void()> cb) { shutdown_cbs_.push_back(std::move(cb)); }

void Context::requestStop(int exit_code) {
  exit_code_ = exit_code;
  executor_.requestStop();
}

void Context::handleMission(core::MissionCommand&& cmd) {
  for (auto& cb : mission_cbs_) cb(cmd);
  if (options_.exit_on_mission_end &&
      (cmd.command == core::MissionCommandKind::kEnd || cmd.command == core::MissionCommandKind::kAbort)) {
    log::info("mission {} by {} ({}): stopping", cmd.command == core::MissionCommandKind::kEnd ? "ended" : "aborted",
              cmd.issuer, cmd.reason);
    requestStop(0);
  }
}

void Context::publishStats(TimeNs now) {
  std::uint64_t dropped = 0;
  for (auto* r : readers_) {
    if (r->dropped()) stats_.set(std::string("dropped.") + r->topicName(), r->dropped());
    dropped += r->dropped();
  }
  if (dropped > dropped_reported_) {
    for (auto* r : readers_)
      if (r->dropped()) log::warn("dropped {} invalid sample(s) on {} so far; last: {}", r->dropped(), r->topicName(), r->lastError());
    dropped_reported_ = dropped;
  }
  if (stats_.state() == core::ComponentState::kStarting) stats_.setState(core::ComponentState::kRunning);
  stats_writer_->write(stats_.snapshot(now));
}

void Context::publishAck(std::size_t handled) {
  // The coordinator (the simulator) reads its own seqs directly and nobody waits for its ack;
  // acking would also make it take its own ack and ack that again, a busy loop between steps.
  if (coordinator_) return;
  if (!last_tick_ || last_tick_->mode != core::ClockMode::kLockstep) return;
  if (handled == 0 && !ack_dirty_ && acked_step_ == last_tick_->step) return;
  const dds::TopicSeqs seqs = participant_.topicSeqs();
  core::LockstepAck ack;
  ack.component = options_.name;
  ack.step = last_tick_->step;
  for (const auto& [t, s] : seqs.written) ack.written.push_back({t, s});
  for (const auto& [t, s] : seqs.taken) ack.taken.push_back({t, s});
  ack_writer_->write(ack);
  acked_step_ = ack.step;
  ack_dirty_ = false;
}

void Context::spin() {
  if (loop_) spinWith(loop_);
  else spinWith([this] { executor_.spinOnce(DDS_MSECS(100)); });
}

void Context::spinWith(const std::function<void()>& body) {
  {
    const std::lock_guard<std::mutex> lock(g_executor_mutex);
    g_executor = &executor_;
    g_spun = true;
  }
  while (!executor_.stopRequested()) body();
  stats_.setState(core::ComponentState::kStopping);
  for (auto& cb : shutdown_cbs_) cb();
  publishStats(now());
  const std::lock_guard<std::mutex> lock(g_executor_mutex);
  g_executor = nullptr;
}

int runNode(int argc, char** argv, const std::string& name, const std::function<std::shared_ptr<void>(Context&)>& factory) {
  const std::string prog = "slider_" + name;
  takeStopSignals();  // before the first DDS thread
  NodeOptions o;
  o.name = name;
  CLI::App app{prog + ": SLIDER-DDS " + name + " component"};
  std::string clock = "system";
  std::vector<std::string> configs;
  app.add_option("--config", configs, "YAML config file(s); later files override earlier ones (default: " +
                                          defaultConfigDir() + "/" + name + ".yaml)");
  app.add_option("--set", o.overrides, "override a config key: --set " + name + ".key=value (repeatable)");
  o.domain = 0;
  if (const char* d = std::getenv("SLIDER_DOMAIN")) o.domain = static_cast<std::uint32_t>(std::strtoul(d, nullptr, 10));
  app.add_option("--domain", o.domain, "DDS domain id (default $SLIDER_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--clock", clock, "mission clock: sim (sim/clock topic) or system")->check(CLI::IsMember({"sim", "system"}));
  app.add_flag("--lockstep", o.lockstep, "take part in lockstep simulation (needs --clock sim)");
  bool keep_running = false;
  app.add_flag("--keep-running", keep_running, "do not exit on mission END/ABORT");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  o.sim_clock = clock == "sim";
  o.exit_on_mission_end = !keep_running;
  if (configs.empty()) {
    const std::string def = defaultConfigDir() + "/" + name + ".yaml";
    if (std::filesystem::exists(def)) configs.push_back(def);
  }
  o.config_files = configs;
  log::init(name, o.log_level);

  std::unique_ptr<Context> ctx;
  std::shared_ptr<void> node;
  try {
    ctx = std::make_unique<Context>(o);
    node = factory(*ctx);
    ctx->configDocument().checkAllUsed({name});
  } catch (const std::exception& e) {
    std::cerr << prog << ": error: " << e.what() << std::endl;
    return 2;
  }
  log::info("started (domain {}, clock {}{}, config {})", o.domain, clock, o.lockstep ? ", lockstep" : "",
            ctx->configDocument().source());
  try {
    ctx->spin();
  } catch (const std::exception& e) {
    std::cerr << prog << ": fatal: " << e.what() << std::endl;
    return 3;
  }
  node.reset();
  const int code = ctx->exitCode();
  log::info("stopped");
  return code;
}

}  // namespace slider::node
