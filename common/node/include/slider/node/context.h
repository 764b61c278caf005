#pragma once
// The component runtime every node uses. A node is a class constructed from a Context:
//
//   class FrontierNode {
//    public:
//     explicit FrontierNode(slider::node::Context& ctx);   // read config, create I/O here
//   };
//   int main(int argc, char** argv) { return slider::node::run<FrontierNode>(argc, argv, "frontier"); }
//
// The Context owns the participant, the executor (one thread: every callback runs on it),
// the mission clock (sim/clock with --clock sim, else the system clock), diag/stats
// publishing at 1 Hz, mission/command handling (END/ABORT stop the process) and the
// lockstep acks and delivery (--lockstep: callbacks of tracked topics run at the tick that
// releases their samples, see lockstep.h).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slider/core/clock.h"
#include "slider/core/diag.h"
#include "slider/core/mission.h"
#include "slider/dds/executor.h"
#include "slider/dds/reader.h"
#include "slider/dds/writer.h"
#include "slider/msg/topics.h"
#include "slider/node/config.h"
#include "slider/node/lockstep.h"
#include "slider/node/log.h"
#include "slider/node/stats.h"

namespace slider::node {

using core::TimeNs;

struct NodeOptions {
  std::string name;                    // component name (config section, diag/stats key)
  std::vector<std::string> config_files;
  std::vector<std::string> overrides;  // --set key=value
  std::uint32_t domain = 0;
  bool sim_clock = false;              // --clock sim
  bool lockstep = false;               // --lockstep: reliable sensors + acks on sim/lockstep
  bool exit_on_mission_end = true;
  std::string log_level = "info";
  double stats_period_s = 1.0;
};

class Context {
 public:
  explicit Context(NodeOptions options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  [[nodiscard]] const std::string& name() const { return options_.name; }
  [[nodiscard]] const NodeOptions& options() const { return options_; }
  // This component's config section (config/<name>.yaml, top-level key <name>).
  [[nodiscard]] config::Section config() { return config_.section(options_.name); }
  [[nodiscard]] config::Config& configDocument() { return config_; }
  [[nodiscard]] Stats& stats() { return stats_; }
  [[nodiscard]] dds::Participant& participant() { return participant_; }
  [[nodiscard]] dds::Executor& executor() { return executor_; }

  // Mission time (ns): last sim/clock tick with --clock sim, else the system clock.
  [[nodiscard]] TimeNs now() const;
  [[nodiscard]] bool simClock() const { return options_.sim_clock; }
  [[nodiscard]] std::optional<core::ClockTick> lastTick() const { return last_tick_; }

  template <class Topic>
  dds::Writer<Topic>& advertise() {
    auto w = std::make_shared<dds::Writer<Topic>>(participant_);
    auto& ref = *w;
    owned_.push_back(std::move(w));
    return ref;
  }

  template <class Topic>
  void subscribe(std::function<void(typename Topic::Core&&)> cb) {
    auto r = std::make_shared<dds::Reader<Topic>>(participant_, std::move(cb));
    if (options_.lockstep && !coordinator_) r->setGate(&held_, readers_.size());  // see lockstep.h
    r->setCountBytes(count_bytes_);
    executor_.add(*r);
    readers_.push_back(r.get());
    owned_.push_back(std::move(r));
  }

  // What this process has received, per subscribed topic (bytes only after
  // countReceivedBytes(): the ground station counts what would cross the radio link).
  void countReceivedBytes() {
    count_bytes_ = true;
    for (auto* r : readers_) r->setCountBytes(true);
  }
  [[nodiscard]] std::vector<core::TopicTraffic> receivedTraffic() const {
    std::vector<core::TopicTraffic> out;
    for (const auto* r : readers_) out.push_back({r->topicName(), r->received(), r->receivedBytes()});
    return out;
  }

  // This process drives the lockstep (the simulator): its callbacks run as samples arrive.
  // Call before subscribing.
  void setLockstepCoordinator() { coordinator_ = true; }

  // Periodic callback on the mission clock.
  void every(double period_s, std::function<void(TimeNs now)> cb);
  // Called for every mission/command (before the default END/ABORT handling).
  void onMissionCommand(std::function<void(const core::MissionCommand&)> cb);
  // Called once when the process is about to stop (flush files, final stats).
  void onShutdown(std::function<void()> cb);

  void setState(core::ComponentState s) { stats_.setState(s); }
  void requestStop(int exit_code = 0);
  [[nodiscard]] int exitCode() const { return exit_code_; }

  // Runs the executor until stop; publishes final stats.
  void spin();
  // Like spin(), but calls `body` in the loop instead of a plain executor wait (the
  // simulator drives time itself). `body` must call executor().spinOnce() regularly.
  void spinWith(const std::function<void()>& body);
  [[nodiscard]] bool stopRequested() const { return executor_.stopRequested(); }
  // Replaces the default loop body used by runNode (set from the node's constructor).
  void setLoop(std::function<void()> body) { loop_ = std::move(body); }

 private:
  void publishStats(TimeNs now);
  void publishAck(std::size_t handled);
  void handleMission(core::MissionCommand&& cmd);

  NodeOptions options_;
  config::Config config_;
  Stats stats_;
  dds::Participant participant_;
  dds::Executor executor_;
  std::vector<std::shared_ptr<void>> owned_;
  std::vector<dds::ReaderBase*> readers_;
  dds::Writer<msg::topics::DiagStats>* stats_writer_ = nullptr;
  dds::Writer<msg::topics::Lockstep>* ack_writer_ = nullptr;
  std::optional<core::ClockTick> last_tick_;
  DeliveryQueue held_;
  bool count_bytes_ = false;
  bool coordinator_ = false;  // --lockstep: samples taken but not yet released by a tick
  std::uint64_t acked_step_ = 0;
  bool ack_dirty_ = false;
  std::vector<std::function<void(const core::MissionCommand&)>> mission_cbs_;
  std::vector<std::function<void()>> shutdown_cbs_;
  std::uint64_t dropped_reported_ = 0;
  std::function<void()> loop_;
  int exit_code_ = 0;
};

// Parses the command line, sets up logging, builds the Context and the node, spins, and
// turns start-up failures into one clear line on stderr and a non-zero exit code.
// SIGINT and SIGTERM stop the spinning Context (requestStop; before the first spin they end
// the process, as their default action; after it they are ignored: it is stopping). They are
// blocked in every thread and taken by a thread of their own with sigwait, not by a handler:
// a handler that set the executor's guard condition could interrupt the main thread inside
// Cyclone holding that guard's lock and wait on it for ever (session 16: a lockstep frontier
// stopped by run_sim.sh hung 25 min with SIGTERM blocked in its handler). Call it first in
// main(), before any DDS entity exists; runNode does.
void takeStopSignals();

int runNode(int argc, char** argv, const std::string& name, const std::function<std::shared_ptr<void>(Context&)>& factory);

template <class Node>
int run(int argc, char** argv, const std::string& name) {
  return runNode(argc, argv, name, [](Context& ctx) { return std::static_pointer_cast<void>(std::make_shared<Node>(ctx)); });
}

// Where component configs live: $SLIDER_CONFIG_DIR, else the source tree's config/.
std::string defaultConfigDir();

}  // namespace slider::node
