#pragma once
// Lockstep coordination (used by the simulator). Protocol (idl/clock.idl):
//  1. data phase: the simulator writes the sensor samples of step k, then waits until the
//     system is quiescent: every reader of every tracked topic has taken the last sample
//     its writer wrote (as reported by each participant's sim/lockstep ack, plus the
//     simulator's own counts), and every participant has acked step >= k-1;
//  2. tick phase: it writes sim/clock tick k (timers fire in every component) and waits for
//     quiescence again with every participant having acked step k.
// Processing is event-driven (on data) and timer-driven (on ticks), so the two phases make
// every component see the same inputs in the same order on every run: determinism.
#include <map>
#include <string>
#include <vector>

#include "slider/core/clock.h"
#include "slider/dds/participant.h"

namespace slider::node {

class LockstepCoordinator {
 public:
  explicit LockstepCoordinator(std::vector<std::string> participants);

  void onAck(const core::LockstepAck& ack);
  // See above. `own` are the coordinator process's own seqs. When not quiescent and
  // `waiting_for` is given, it names what is missing (for the timeout warning).
  [[nodiscard]] bool quiescent(std::uint64_t min_step, const dds::TopicSeqs& own, std::string* waiting_for = nullptr) const;
  // Participants that block quiescence: no ack, an ack older than min_step, or a sample
  // they have not taken.
  [[nodiscard]] std::vector<std::string> laggards(std::uint64_t min_step, const dds::TopicSeqs& own) const;
  // Removes a participant (it stopped acking: it died or hangs); it is re-added by its next ack.
  void drop(const std::string& participant);
  [[nodiscard]] bool allJoined() const;
  [[nodiscard]] const std::vector<std::string>& participants() const { return participants_; }

 private:
  struct Seen {
    bool joined = false;
    core::LockstepAck ack;
  };
  std::vector<std::string> participants_;
  std::vector<std::string> expected_;
  std::map<std::string, Seen> seen_;
};

}  // namespace slider::node
