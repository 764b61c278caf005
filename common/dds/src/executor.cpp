#include "slider/dds/executor.h"

#include <algorithm>
#include <chrono>

namespace slider::dds {

Executor::Executor(Participant& p) : participant_(p) {
  waitset_ = Entity(check(dds_create_waitset(p.handle()), "create waitset"));
  guard_ = Entity(check(dds_create_guardcondition(p.handle()), "create guard condition"));
  check(dds_waitset_attach(waitset_.get(), guard_.get(), 0), "attach guard condition");
  now_ = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  };
}

void Executor::add(ReaderBase& reader) {
  check(dds_waitset_attach(waitset_.get(), reader.readCondition(), static_cast<dds_attach_t>(readers_.size() + 1)),
        std::string("attach reader ") + reader.topicName());
  readers_.push_back(&reader);
}

void Executor::addTimer(TimeNs period_ns, TimerCallback cb) {
  if (period_ns <= 0) throw std::invalid_argument("timer period must be > 0");
  timers_.push_back(Timer{period_ns, -1, std::move(cb)});
}

void Executor::setClock(std::function<TimeNs()> now, bool simulated) {
  now_ = std::move(now);
  simulated_clock_ = simulated;
}

void Executor::addHook(Hook hook) { hooks_.push_back(std::move(hook)); }

void Executor::requestStop() { dds_set_guardcondition(guard_.get(), true); }

bool Executor::stopRequested() const {
  bool triggered = false;
  dds_read_guardcondition(guard_.get(), &triggered);
  return triggered;
}

Executor::TimeNs Executor::waitBudget(TimeNs max_wait_ns) const {
  if (simulated_clock_ || timers_.empty()) return max_wait_ns;
  const TimeNs now = now_();
  TimeNs budget = max_wait_ns;
  for (const auto& t : timers_) {
    if (t.next < 0) return 0;
    budget = std::min(budget, std::max<TimeNs>(0, t.next - now));
  }
  return budget;
}

std::size_t Executor::fireTimers() {
  const TimeNs now = now_();
  if (simulated_clock_ && now <= 0) return 0;  // no tick seen yet
  std::size_t fired = 0;
  for (auto& t : timers_) {
    if (t.next < 0) { t.next = now + t.period; continue; }
    if (now >= t.next) {
      t.next += t.period;
      if (t.next <= now) t.next = now + t.period;  // skip missed periods, never burst
      t.cb(now);
      ++fired;
    }
  }
  return fired;
}

std::size_t Executor::spinOnce(TimeNs max_wait_ns) {
  std::vector<dds_attach_t> triggered(readers_.size() + 1);
  const dds_return_t n = dds_waitset_wait(waitset_.get(), triggered.data(), triggered.size(), waitBudget(max_wait_ns));
  if (n < 0) throw DdsError("dds_waitset_wait", n);
  if (stopRequested()) return 0;
  std::size_t handled = 0;
  // Drain every reader in registration order, not just the triggered ones: keeps the
  // processing order fixed (determinism in lockstep) and costs one empty take per reader.
  for (auto* r : readers_) handled += r->dispatch();
  handled += fireTimers();
  for (auto& h : hooks_) h(handled);
  return handled;
}

void Executor::spin() {
  while (!stopRequested()) spinOnce(DDS_MSECS(100));
}

}  // namespace slider::dds
