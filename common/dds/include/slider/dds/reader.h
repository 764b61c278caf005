#pragma once
// Typed, move-only reader over one topic of the table in slider/msg/topics.h. take() deep-
// copies every valid sample out of the loan (the loan is returned before it returns) and
// drops invalid ones (NaN, over-long or inconsistent sequences), counting them.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <dds/ddsi/ddsi_serdata.h>

#include "slider/dds/participant.h"
#include "slider/msg/convert.h"

namespace slider::dds {

// Lockstep delivery: a reader with a gate hands each valid sample of a tracked topic to the
// gate (topic, header seq and stamp, and the deferred callback) instead of calling back at
// once; the gate decides when the callback runs (slider/node/lockstep.h, DeliveryQueue).
class DeliveryGate {
 public:
  virtual ~DeliveryGate() = default;
  virtual void defer(const char* topic, std::size_t order, std::uint32_t seq, std::int64_t stamp_ns, std::function<void()> deliver) = 0;
};

class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  // Takes all available samples, invokes the callback for each valid one; returns the number
  // of valid samples handled.
  virtual std::size_t dispatch() = 0;
  [[nodiscard]] virtual dds_entity_t readCondition() const = 0;
  [[nodiscard]] virtual const char* topicName() const = 0;
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  [[nodiscard]] std::uint64_t received() const { return received_; }
  [[nodiscard]] const std::string& lastError() const { return last_error_; }
  // Serialized (CDR) payload bytes of the valid samples taken, counted only after
  // setCountBytes(true) (dds_readcdr before each take: no extra serialization).
  [[nodiscard]] std::uint64_t receivedBytes() const { return bytes_; }
  void setCountBytes(bool on) { count_bytes_ = on; }
  // Routes this reader's samples through `gate` (only for lockstep-tracked topics); `order`
  // breaks ties between samples of equal stamp (the subscription order).
  void setGate(DeliveryGate* gate, std::size_t order) {
    gate_ = gate;
    order_ = order;
  }

 protected:
  DeliveryGate* gate_ = nullptr;
  std::size_t order_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t bytes_ = 0;
  bool count_bytes_ = false;
  std::string last_error_;
};

template <class Topic>
class Reader final : public ReaderBase {
 public:
  using Core = typename Topic::Core;
  using Callback = std::function<void(Core&&)>;

  Reader(Participant& p, Callback cb) : participant_(&p), cb_(std::move(cb)) {
    dds_qos_t* qos = p.makeQos(Topic::kProfile, Topic::kDepth, false);
    reader_ = Entity(check(dds_create_reader(p.handle(), p.topic(Topic::descriptor(), Topic::kName), qos, nullptr),
                           std::string("create reader for ") + Topic::kName));
    dds_delete_qos(qos);
    // Level-triggered: stays true while unread samples exist (see TOOLCHAIN.md).
    condition_ = Entity(check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), std::string("read condition for ") + Topic::kName));
    p.noteReader(Topic::kName, Topic::kLockstepTracked);
  }

  std::size_t dispatch() override {
    std::size_t handled = 0;
    // One fixed buffer size per reader (Cyclone 0.10.2 loan sizing bug, TOOLCHAIN.md).
    constexpr std::size_t kMax = 16;
    void* samples[kMax] = {};
    dds_sample_info_t infos[kMax];
    for (;;) {
      if (this->count_bytes_) countBytes();
      const dds_return_t n = dds_take(reader_.get(), samples, infos, kMax, kMax);
      if (n < 0) throw DdsError(std::string("dds_take on ") + Topic::kName, n);
      if (n == 0) break;
      struct Item {
        Core core;
        std::uint32_t seq;
        std::int64_t stamp_ns;
      };
      std::vector<Item> batch;
      batch.reserve(static_cast<std::size_t>(n));
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;  // dispose/unregister notifications
        const auto* idl = static_cast<const typename Topic::Idl*>(samples[i]);
        ++received_;
        participant_->noteTaken(Topic::kName, idl->header.seq, Topic::kLockstepTracked);
        Core out;
        std::string err = msg::fromIdl(*idl, out);
        if (!err.empty()) {
          ++dropped_;
          last_error_ = std::string(Topic::kName) + ": " + err;
          continue;
        }
        batch.push_back({std::move(out), idl->header.seq, idl->header.stamp_ns});
      }
      dds_return_loan(reader_.get(), samples, n);
      for (auto& s : batch) {
        if (this->gate_ != nullptr && Topic::kLockstepTracked) {
          auto held = std::make_shared<Core>(std::move(s.core));
          this->gate_->defer(Topic::kName, this->order_, s.seq, s.stamp_ns, [this, held] { cb_(std::move(*held)); });
        } else {
          cb_(std::move(s.core));
        }
        ++handled;
      }
      if (n < static_cast<dds_return_t>(kMax)) break;
    }
    return handled;
  }
  [[nodiscard]] dds_entity_t readCondition() const override { return condition_.get(); }
  [[nodiscard]] const char* topicName() const override { return Topic::kName; }

 private:
  Participant* participant_;
  Callback cb_;
  Entity reader_;
  Entity condition_;

  // The serialized size of the samples not yet read, before they are taken (a sample that
  // arrives between this and the take is taken uncounted).
  void countBytes() {
    constexpr std::uint32_t kMax = 16;
    ddsi_serdata* sds[kMax] = {};
    dds_sample_info_t infos[kMax];
    for (;;) {
      const dds_return_t n = dds_readcdr(reader_.get(), sds, kMax, infos, DDS_NOT_READ_SAMPLE_STATE);
      if (n <= 0) return;
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) this->bytes_ += ddsi_serdata_size(sds[i]);
        ddsi_serdata_unref(sds[i]);
      }
      if (n < static_cast<dds_return_t>(kMax)) return;
    }
  }
};

}  // namespace slider::dds
