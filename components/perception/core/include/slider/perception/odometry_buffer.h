#pragma once
// A time-ordered buffer of vehicle poses (T_world_body) that answers "where was the body at
// time t" by interpolation: linear in position, slerp in orientation. Stamps outside the
// buffered span, or inside a gap longer than max_gap_ns, give a typed "no pose" result.
#include <cstddef>
#include <cstdint>
#include <deque>

#include "slider/core/geometry.h"
#include "slider/core/sensor.h"
#include "slider/core/time.h"

namespace slider::perception {

struct OdometryBufferConfig {
  // Samples kept; the oldest are dropped first, [2, 1'000'000]. 2000 = 20 s at 100 Hz.
  std::size_t capacity = 2000;
  // Largest time between two neighbouring samples that is still interpolated, ns, > 0.
  // Default 0.5 s.
  core::TimeNs max_gap_ns = 500'000'000;
  // A stamp at most this far past the newest (or before the oldest) sample gets that end
  // sample's pose (no extrapolation), ns, [0, max_gap_ns]. Default 0: exact span only.
  core::TimeNs end_tolerance_ns = 0;

  void validate() const;  // throws std::invalid_argument naming the field
};

enum class PoseLookupStatus : std::uint8_t {
  kOk,
  kEmpty,        // no samples yet
  kBeforeSpan,   // stamp earlier than the oldest sample
  kAfterSpan,    // stamp later than the newest sample
  kGap,          // neighbouring samples further apart than max_gap_ns
};

const char* toString(PoseLookupStatus s);

struct PoseLookup {
  PoseLookupStatus status = PoseLookupStatus::kEmpty;
  core::Pose pose_w;  // valid only when status == kOk
  [[nodiscard]] bool ok() const { return status == PoseLookupStatus::kOk; }
};

struct OdometryBufferStats {
  std::size_t inserted = 0;
  std::size_t replaced = 0;          // same stamp as a buffered sample: newest wins
  std::size_t out_of_order = 0;      // older than the newest sample (still inserted in order)
  std::size_t rejected_invalid = 0;  // NaN / inf position, zero or non-finite quaternion
  std::size_t rejected_too_old = 0;  // older than the oldest sample of a full buffer
  std::size_t dropped_capacity = 0;  // oldest samples dropped to stay within capacity
};

class OdometryBuffer {
 public:
  explicit OdometryBuffer(const OdometryBufferConfig& config = {});  // validates config

  // Adds one sample. Returns false (and counts it) when the pose is not finite or the
  // quaternion has (near) zero norm; the quaternion is normalised on insert.
  bool insert(core::TimeNs stamp_ns, const core::Pose& pose_w);
  bool insert(const core::Odometry& odom) { return insert(odom.stamp_ns, odom.pose_w); }

  [[nodiscard]] PoseLookup poseAt(core::TimeNs stamp_ns) const;

  [[nodiscard]] std::size_t size() const { return samples_.size(); }
  [[nodiscard]] bool empty() const { return samples_.empty(); }
  [[nodiscard]] core::TimeNs oldestStamp() const;  // 0 when empty
  [[nodiscard]] core::TimeNs newestStamp() const;  // 0 when empty
  [[nodiscard]] const OdometryBufferStats& stats() const { return stats_; }
  void clear() { samples_.clear(); }

 private:
  struct Sample {
    core::TimeNs stamp_ns;
    core::Pose pose_w;
  };
  OdometryBufferConfig config_;
  std::deque<Sample> samples_;  // strictly increasing stamps
  OdometryBufferStats stats_;
};

// Linear position / slerp orientation between a (alpha = 0) and b (alpha = 1).
core::Pose interpolatePose(const core::Pose& a, const core::Pose& b, double alpha);

}  // namespace slider::perception
