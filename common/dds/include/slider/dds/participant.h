#pragma once
// Move-only RAII ownership of Cyclone DDS entities. No component sees a raw dds_entity_t:
// only this library and the typed Writer/Reader templates do.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "slider/dds/qos.h"

namespace slider::dds {

// Thrown when a DDS call fails; what() names the call and the entity.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  dds_return_t code() const { return rc_; }

 private:
  dds_return_t rc_;
};

// Checks a dds_create_* / dds_* result; throws DdsError naming `what` when negative.
dds_entity_t check(dds_entity_t rc, const std::string& what);

// One owned entity handle (deleted with dds_delete on destruction).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t h) : h_(h) {}
  Entity(Entity&& o) noexcept : h_(o.h_) { o.h_ = 0; }
  Entity& operator=(Entity&& o) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity();
  [[nodiscard]] dds_entity_t get() const { return h_; }
  explicit operator bool() const { return h_ > 0; }

 private:
  dds_entity_t h_ = 0;
};

// Per-topic lockstep bookkeeping: header.seq of the last sample written / taken.
struct TopicSeqs {
  std::map<std::string, std::uint32_t> written;
  std::map<std::string, std::uint32_t> taken;
};

class Participant {
 public:
  // Creates a participant on `domain`. The Cyclone configuration comes from CYCLONEDDS_URI
  // as usual (see config/dds/). Throws DdsError with a clear message on failure.
  explicit Participant(std::uint32_t domain, QosOptions qos_options = {});
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) noexcept = default;

  [[nodiscard]] std::uint32_t domain() const { return domain_; }
  [[nodiscard]] const QosOptions& qosOptions() const { return qos_options_; }

  // Internal API for Writer/Reader/Executor.
  [[nodiscard]] dds_entity_t handle() const { return participant_.get(); }
  dds_entity_t topic(const dds_topic_descriptor_t* desc, const char* name);
  [[nodiscard]] dds_qos_t* makeQos(QosProfile profile, int depth, bool for_writer) const;
  void noteWritten(const char* topic, std::uint32_t seq, bool tracked);
  void noteTaken(const char* topic, std::uint32_t seq, bool tracked);
  void noteReader(const char* topic, bool tracked);
  [[nodiscard]] TopicSeqs topicSeqs() const;

 private:
  std::uint32_t domain_ = 0;
  QosOptions qos_options_;
  Entity participant_;
  std::map<std::string, dds_entity_t> topics_;  // owned by the participant (deleted with it)
  std::unique_ptr<std::mutex> seq_mutex_ = std::make_unique<std::mutex>();
  TopicSeqs seqs_;
};

}  // namespace slider::dds
