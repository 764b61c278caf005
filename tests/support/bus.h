#pragma once
// Test-side DDS endpoint: lets a test process feed real messages to a component process and
// collect its outputs on the same private domain.
//
//   Bus bus(domain);                                   // sets CYCLONEDDS_URI (loopback)
//   auto& w = bus.writer<msg::topics::LidarPoints>();
//   auto& got = bus.collect<msg::topics::MapUpdates>();
//   w.write(scan);
//   ASSERT_TRUE(bus.spinUntil([&] { return !got.empty(); }, 5s));
#include <chrono>
#include <cstdlib>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "process.h"
#include "slider/dds/executor.h"
#include "slider/dds/reader.h"
#include "slider/dds/writer.h"
#include "slider/msg/topics.h"

namespace slider::test {

class Bus {
 public:
  explicit Bus(std::uint32_t domain, dds::QosOptions qos = {})
      : participant_((setenv("CYCLONEDDS_URI", ddsEnv(domain).at("CYCLONEDDS_URI").c_str(), 1), domain), qos),
        executor_(participant_) {}

  template <class Topic>
  dds::Writer<Topic>& writer() {
    auto w = std::make_shared<dds::Writer<Topic>>(participant_);
    auto& ref = *w;
    owned_.push_back(std::move(w));
    return ref;
  }

  template <class Topic>
  std::vector<typename Topic::Core>& collect() {
    auto store = std::make_shared<std::vector<typename Topic::Core>>();
    auto& ref = *store;
    auto r = std::make_shared<dds::Reader<Topic>>(participant_, [store](typename Topic::Core&& s) { store->push_back(std::move(s)); });
    executor_.add(*r);
    owned_.push_back(store);
    owned_.push_back(std::move(r));
    return ref;
  }

  void spinFor(std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) executor_.spinOnce(DDS_MSECS(10));
  }
  bool spinUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (pred()) return true;
      executor_.spinOnce(DDS_MSECS(10));
    }
    return pred();
  }
  dds::Participant& participant() { return participant_; }

 private:
  dds::Participant participant_;
  dds::Executor executor_;
  std::vector<std::shared_ptr<void>> owned_;
};

}  // namespace slider::test
