#pragma once
// Lockstep coordination (used by the simulator). Protocol (idl/clock.idl):
//  1. data phase: the simulator writes the sensor samples of step k, then waits until the
//     system is quiescent: every reader of every tracked topic has taken the last sample
//     its writer wrote (as reported by each participant's sim/lockstep ack, plus the
//     simulator's own counts), and every participant has acked step >= k-1;
//  2. tick phase: it writes sim/clock tick k, carrying the last seq written on every tracked
//     topic (`released`), and waits for quiescence again with every participant having
//     acked step k.
// A participant takes samples as they arrive (so quiescence is reached) but runs their
// callbacks only at a tick: exactly the samples up to that tick's `released` seqs, in
// (stamp, subscription order), then its timers (DeliveryQueue below). Samples written by
// others while handling tick k are held for tick k+1. What every callback sees is fixed by
// the protocol and not by delivery timing: the same seed gives the same run. The price is
// one step (sim.step_s) of latency per stage of the pipeline.
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "slider/core/clock.h"
#include "slider/dds/participant.h"
#include "slider/dds/reader.h"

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
  // The last seq written on every tracked topic (participants' acks and `own`): what a tick
  // written now releases.
  [[nodiscard]] std::vector<core::TopicCount> released(const dds::TopicSeqs& own) const;
  [[nodiscard]] const std::vector<std::string>& participants() const { return participants_; }

 private:
  struct Seen {
    bool joined = false;
    core::LockstepAck ack;
    // A participant re-admitted after a drop (restarted) cannot take volatile samples written
    // before it came back: the written seqs when it rejoined (captured by the next
    // quiescence check) are its floor; a topic it never took is not waited for until a new
    // sample is written. Initial joins have no floor (start-up stays deterministic).
    bool rejoined = false;
    bool floor_pending = false;
    std::map<std::string, std::uint32_t> floor;
  };
  std::vector<std::string> participants_;
  std::vector<std::string> expected_;
  mutable std::map<std::string, Seen> seen_;  // mutable: floors are captured lazily in quiescent()
  std::vector<std::string> dropped_;
};

// Holds the samples a participant has taken until the tick that releases them (see above).
class DeliveryQueue final : public dds::DeliveryGate {
 public:
  void defer(const char* topic, std::size_t order, std::uint32_t seq, std::int64_t stamp_ns, std::function<void()> deliver) override;
  // Runs the callbacks of every held sample with seq <= released[topic] (all held samples of
  // a topic not listed), merged by (stamp, order) with each topic's own order kept; returns how many ran.
  std::size_t release(const std::vector<core::TopicCount>& released);
  // Runs every held callback (leaving lockstep).
  std::size_t releaseAll();
  [[nodiscard]] std::size_t held() const;

 private:
  struct Held {
    std::int64_t stamp_ns;
    std::size_t order;
    std::uint32_t seq;
    std::function<void()> deliver;
  };
  static std::size_t run(std::vector<std::deque<Held>>& due);
  std::map<std::string, std::deque<Held>> held_;  // per topic, in arrival (= seq) order
};

}  // namespace slider::node
