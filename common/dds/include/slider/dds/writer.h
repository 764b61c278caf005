#pragma once
// Typed, move-only writer over one topic of the table in slider/msg/topics.h.
#include <string>

#include "slider/dds/participant.h"
#include "slider/msg/convert.h"
#include "slider/msg/arena.h"

namespace slider::dds {

template <class Topic>
class Writer {
 public:
  using Core = typename Topic::Core;

  explicit Writer(Participant& p) : participant_(&p) {
    dds_qos_t* qos = p.makeQos(Topic::kProfile, Topic::kDepth, true);
    writer_ = Entity(check(dds_create_writer(p.handle(), p.topic(Topic::descriptor(), Topic::kName), qos, nullptr),
                           std::string("create writer for ") + Topic::kName));
    dds_delete_qos(qos);
  }
  Writer(Writer&&) noexcept = default;
  Writer& operator=(Writer&&) noexcept = default;

  // Serialises and sends one sample; sets header.seq (per writer, from 1) and frame_id.
  // Returns the seq used. Throws DdsError if the write fails.
  std::uint32_t write(const Core& sample) {
    typename Topic::Idl idl{};
    arena_.clear();
    msg::toIdl(sample, idl, arena_);
    idl.header.seq = ++seq_;
    idl.header.frame_id = const_cast<char*>(Topic::kFrameId);
    const dds_return_t rc = dds_write(writer_.get(), &idl);
    if (rc < 0) throw DdsError(std::string("dds_write on ") + Topic::kName, rc);
    participant_->noteWritten(Topic::kName, seq_, Topic::kLockstepTracked);
    return seq_;
  }
  [[nodiscard]] std::uint32_t lastSeq() const { return seq_; }
  // Readers currently matched (for tests / health).
  [[nodiscard]] std::uint32_t matchedReaders() const {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(writer_.get(), &st);
    return st.current_count;
  }

 private:
  Participant* participant_;
  Entity writer_;
  msg::Arena arena_;
  std::uint32_t seq_ = 0;
};

}  // namespace slider::dds
