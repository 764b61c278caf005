#include "slider/dds/participant.h"

namespace slider::dds {

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error(what + " failed: " + dds_strretcode(rc)), rc_(rc) {}

dds_entity_t check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

Entity& Entity::operator=(Entity&& o) noexcept {
  if (this != &o) {
    if (h_ > 0) dds_delete(h_);
    h_ = o.h_;
    o.h_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  if (h_ > 0) dds_delete(h_);
}

Participant::Participant(std::uint32_t domain, QosOptions qos_options) : domain_(domain), qos_options_(qos_options) {
  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  if (p < 0) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    throw DdsError("create DDS participant on domain " + std::to_string(domain) +
                       (uri ? std::string(" (CYCLONEDDS_URI=") + uri + ")" : std::string()),
                   p);
  }
  participant_ = Entity(p);
}

dds_entity_t Participant::topic(const dds_topic_descriptor_t* desc, const char* name) {
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  const dds_entity_t t = check(dds_create_topic(participant_.get(), desc, name, nullptr, nullptr), std::string("create topic ") + name);
  topics_.emplace(name, t);
  return t;
}

dds_qos_t* Participant::makeQos(QosProfile profile, int depth, bool for_writer) const {
  dds_qos_t* q = dds_create_qos();
  const bool reliable = profile != QosProfile::kSensor || qos_options_.reliable_sensors;
  if (reliable)
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(for_writer ? 100 : 100));
  else
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q, profile == QosProfile::kState ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (profile == QosProfile::kState && for_writer)
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED);
  return q;
}

void Participant::noteWritten(const char* topic, std::uint32_t seq, bool tracked) {
  if (!tracked) return;
  std::lock_guard lock(*seq_mutex_);
  seqs_.written[topic] = seq;
}
void Participant::noteTaken(const char* topic, std::uint32_t seq, bool tracked) {
  if (!tracked) return;
  std::lock_guard lock(*seq_mutex_);
  seqs_.taken[topic] = seq;
}
void Participant::noteReader(const char* topic, bool tracked) {
  if (!tracked) return;
  std::lock_guard lock(*seq_mutex_);
  seqs_.taken.try_emplace(topic, 0);
}
TopicSeqs Participant::topicSeqs() const {
  std::lock_guard lock(*seq_mutex_);
  return seqs_;
}

}  // namespace slider::dds
