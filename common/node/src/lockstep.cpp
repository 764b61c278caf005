#include "slider/node/lockstep.h"

#include <algorithm>
#include <utility>

namespace slider::node {

LockstepCoordinator::LockstepCoordinator(std::vector<std::string> participants)
    : participants_(participants), expected_(std::move(participants)) {}

void LockstepCoordinator::onAck(const core::LockstepAck& ack) {
  if (std::find(expected_.begin(), expected_.end(), ack.component) == expected_.end()) return;  // not ours
  if (std::find(participants_.begin(), participants_.end(), ack.component) == participants_.end())
    participants_.push_back(ack.component);  // a dropped participant is back (restarted)
  auto& s = seen_[ack.component];
  bool restarted = false;
  if (!s.joined) {
    auto d = std::find(dropped_.begin(), dropped_.end(), ack.component);
    if (d != dropped_.end()) {
      dropped_.erase(d);
      restarted = true;  // back after a drop
    }
  } else {
    // A new process under the same name (restarted before it was dropped): its counts start over.
    for (const auto& t : ack.taken)
      for (const auto& o : s.ack.taken)
        if (o.topic == t.topic && t.last_seq < o.last_seq) restarted = true;
  }
  if (restarted) {
    s.rejoined = true;
    s.floor_pending = true;
  }
  s.joined = true;
  s.ack = ack;
}

void LockstepCoordinator::drop(const std::string& participant) {
  participants_.erase(std::remove(participants_.begin(), participants_.end(), participant), participants_.end());
  seen_.erase(participant);
  if (std::find(dropped_.begin(), dropped_.end(), participant) == dropped_.end()) dropped_.push_back(participant);
}

std::vector<std::string> LockstepCoordinator::laggards(std::uint64_t min_step, const dds::TopicSeqs& own) const {
  std::vector<std::string> out;
  for (const auto& p : participants_) {
    LockstepCoordinator single({p});
    if (auto it = seen_.find(p); it != seen_.end()) single.seen_[p] = it->second;
    // Seqs written by everyone else count for this participant's readers.
    dds::TopicSeqs others = own;
    others.taken.clear();
    for (const auto& q : participants_)
      if (auto it = seen_.find(q); it != seen_.end())
        for (const auto& w : it->second.ack.written) others.written[w.topic] = w.last_seq;
    if (!single.quiescent(min_step, others)) out.push_back(p);
  }
  return out;
}

bool LockstepCoordinator::allJoined() const {
  return std::all_of(participants_.begin(), participants_.end(), [&](const std::string& p) {
    auto it = seen_.find(p);
    return it != seen_.end() && it->second.joined;
  });
}

std::vector<core::TopicCount> LockstepCoordinator::released(const dds::TopicSeqs& own) const {
  std::map<std::string, std::uint32_t> written = own.written;
  for (const auto& p : participants_)
    if (auto it = seen_.find(p); it != seen_.end())
      for (const auto& w : it->second.ack.written) written[w.topic] = w.last_seq;
  std::vector<core::TopicCount> out;
  out.reserve(written.size());
  for (const auto& [topic, seq] : written) out.push_back({topic, seq});
  return out;
}

bool LockstepCoordinator::quiescent(std::uint64_t min_step, const dds::TopicSeqs& own, std::string* waiting_for) const {
  auto missing = [&](const std::string& what) {
    if (waiting_for) *waiting_for = what;
    return false;
  };
  std::map<std::string, std::uint32_t> written = own.written;
  for (const auto& p : participants_) {
    auto it = seen_.find(p);
    if (it == seen_.end()) return missing(p + " (no ack yet)");
    if (it->second.ack.step < min_step)
      return missing(p + " (acked step " + std::to_string(it->second.ack.step) + " < " + std::to_string(min_step) + ")");
    for (const auto& w : it->second.ack.written) written[w.topic] = w.last_seq;
  }
  for (const auto& p : participants_) {
    Seen& s = seen_.at(p);
    if (s.floor_pending) {
      s.floor = written;
      s.floor_pending = false;
    }
  }
  auto check = [&](const std::string& who, const std::string& topic, std::uint32_t taken, const Seen* s) {
    auto w = written.find(topic);
    if (w == written.end() || w->second == taken) return true;
    if (s != nullptr && s->rejoined && taken == 0) {
      auto f = s->floor.find(topic);
      if (f != s->floor.end() && f->second == w->second) return true;  // nothing new since it rejoined
    }
    if (waiting_for) *waiting_for = who + " to take " + topic + " #" + std::to_string(w->second) + " (has #" + std::to_string(taken) + ")";
    return false;
  };
  for (const auto& [topic, taken] : own.taken)
    if (!check("simulator", topic, taken, nullptr)) return false;
  for (const auto& p : participants_) {
    const Seen& s = seen_.at(p);
    for (const auto& t : s.ack.taken)
      if (!check(p, t.topic, t.last_seq, &s)) return false;
  }
  return true;
}

// ---- DeliveryQueue --------------------------------------------------------------------

void DeliveryQueue::defer(const char* topic, std::size_t order, std::uint32_t seq, std::int64_t stamp_ns,
                          std::function<void()> deliver) {
  held_[topic].push_back({stamp_ns, order, seq, std::move(deliver)});
}

std::size_t DeliveryQueue::release(const std::vector<core::TopicCount>& released) {
  std::vector<std::deque<Held>> due;
  for (auto& [topic, q] : held_) {
    auto r = std::find_if(released.begin(), released.end(), [&](const core::TopicCount& c) { return c.topic == topic; });
    std::deque<Held> d;
    while (!q.empty() && (r == released.end() || q.front().seq <= r->last_seq)) {
      d.push_back(std::move(q.front()));
      q.pop_front();
    }
    if (!d.empty()) due.push_back(std::move(d));
  }
  return run(due);
}

std::size_t DeliveryQueue::releaseAll() {
  std::vector<std::deque<Held>> due;
  for (auto& [topic, q] : held_)
    if (!q.empty()) due.push_back(std::exchange(q, {}));
  return run(due);
}

std::size_t DeliveryQueue::run(std::vector<std::deque<Held>>& due) {
  // Merge the per-topic queues by (stamp, order) of their heads: each topic keeps its own
  // order (a writer's stamps need not be monotonic), ties go to the earlier subscription.
  std::size_t n = 0;
  for (;;) {
    std::deque<Held>* next = nullptr;
    for (auto& q : due) {
      if (q.empty()) continue;
      if (next == nullptr || q.front().stamp_ns < next->front().stamp_ns ||
          (q.front().stamp_ns == next->front().stamp_ns && q.front().order < next->front().order))
        next = &q;
    }
    if (next == nullptr) return n;
    Held h = std::move(next->front());
    next->pop_front();
    h.deliver();  // may defer() more samples: held_ is not touched here
    ++n;
  }
}

std::size_t DeliveryQueue::held() const {
  std::size_t n = 0;
  for (const auto& [topic, q] : held_) n += q.size();
  return n;
}

}  // namespace slider::node
