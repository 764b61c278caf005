#include "slider/node/lockstep.h"

#include <algorithm>

namespace slider::node {

LockstepCoordinator::LockstepCoordinator(std::vector<std::string> participants)
    : participants_(participants), expected_(std::move(participants)) {}

void LockstepCoordinator::onAck(const core::LockstepAck& ack) {
  if (std::find(expected_.begin(), expected_.end(), ack.component) == expected_.end()) return;  // not ours
  if (std::find(participants_.begin(), participants_.end(), ack.component) == participants_.end())
    participants_.push_back(ack.component);  // a dropped participant is back (restarted)
  auto& s = seen_[ack.component];
  s.joined = true;
  s.ack = ack;
}

void LockstepCoordinator::drop(const std::string& participant) {
  participants_.erase(std::remove(participants_.begin(), participants_.end(), participant), participants_.end());
  seen_.erase(participant);
}

std::vector<std::string> LockstepCoordinator::laggards(std::uint64_t min_step, const dds::TopicSeqs& own) const {
  std::vector<std::string> out;
  for (const auto& p : participants_) {
    LockstepCoordinator single({p});
    if (auto it = seen_.find(p); it != seen_.end()) single.onAck(it->second.ack);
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
  auto check = [&](const std::string& who, const std::string& topic, std::uint32_t taken) {
    auto w = written.find(topic);
    if (w == written.end() || w->second == taken) return true;
    if (waiting_for) *waiting_for = who + " to take " + topic + " #" + std::to_string(w->second) + " (has #" + std::to_string(taken) + ")";
    return false;
  };
  for (const auto& [topic, taken] : own.taken)
    if (!check("simulator", topic, taken)) return false;
  for (const auto& p : participants_)
    for (const auto& t : seen_.at(p).ack.taken)
      if (!check(p, t.topic, t.last_seq)) return false;
  return true;
}

}  // namespace slider::node
