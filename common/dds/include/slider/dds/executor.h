#pragma once
// Single-threaded executor: one waitset, the readers' read conditions, a guard condition
// for shutdown, and timers on the component's mission clock. Every callback runs on the
// thread that calls spin(); DDS's own threads never run component code.
#include <cstdint>
#include <functional>
#include <vector>

#include "slider/dds/participant.h"
#include "slider/dds/reader.h"

namespace slider::dds {

class Executor {
 public:
  using TimeNs = std::int64_t;
  using TimerCallback = std::function<void(TimeNs now_ns)>;
  using Hook = std::function<void(std::size_t handled)>;

  explicit Executor(Participant& p);
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Readers are dispatched in the order they were added (deterministic processing order).
  void add(ReaderBase& reader);
  // A periodic timer on the mission clock (see setClock). The first call happens one period
  // after the first time the clock is seen.
  void addTimer(TimeNs period_ns, TimerCallback cb);
  // The mission clock. With a system clock the waitset timeout follows the next timer;
  // with a simulation clock (driven by a reader), timers fire as ticks arrive.
  void setClock(std::function<TimeNs()> now, bool simulated);
  // Called after every wake-up, with the number of samples handled (lockstep acks, stats).
  void addHook(Hook hook);

  // Thread-safe (not async-signal-safe: it takes Cyclone's locks): wakes spin() and makes it return.
  void requestStop();
  [[nodiscard]] bool stopRequested() const;

  // Runs until requestStop(). Exceptions from callbacks propagate (main() ends the process).
  void spin();
  // One wait (at most max_wait_ns of wall time) + dispatch; returns samples handled.
  std::size_t spinOnce(TimeNs max_wait_ns);

 private:
  struct Timer {
    TimeNs period = 0;
    TimeNs next = -1;  // -1: not started
    TimerCallback cb;
  };
  std::size_t fireTimers();
  [[nodiscard]] TimeNs waitBudget(TimeNs max_wait_ns) const;

  Participant& participant_;
  Entity waitset_;
  Entity guard_;
  std::vector<ReaderBase*> readers_;
  std::vector<Timer> timers_;
  std::vector<Hook> hooks_;
  std::function<TimeNs()> now_;
  bool simulated_clock_ = false;
};

}  // namespace slider::dds
