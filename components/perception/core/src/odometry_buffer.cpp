#include "slider/perception/odometry_buffer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slider::perception {

void OdometryBufferConfig::validate() const {
  if (capacity < 2 || capacity > 1'000'000) {
    throw std::invalid_argument("OdometryBufferConfig.capacity: must be in [2, 1000000] (got " +
                                std::to_string(capacity) + ")");
  }
  if (max_gap_ns <= 0) throw std::invalid_argument("OdometryBufferConfig.max_gap_ns: must be > 0 ns");
  if (end_tolerance_ns < 0 || end_tolerance_ns > max_gap_ns) {
    throw std::invalid_argument("OdometryBufferConfig.end_tolerance_ns: must be in [0, max_gap_ns]");
  }
}

const char* toString(PoseLookupStatus s) {
  switch (s) {
    case PoseLookupStatus::kOk: return "ok";
    case PoseLookupStatus::kEmpty: return "no pose for stamp: odometry buffer empty";
    case PoseLookupStatus::kBeforeSpan: return "no pose for stamp: before the oldest odometry sample";
    case PoseLookupStatus::kAfterSpan: return "no pose for stamp: after the newest odometry sample";
    case PoseLookupStatus::kGap: return "no pose for stamp: odometry gap longer than max_gap_ns";
  }
  return "unknown";
}

core::Pose interpolatePose(const core::Pose& a, const core::Pose& b, double alpha) {
  core::Pose out;
  out.position = a.position + alpha * (b.position - a.position);
  out.orientation = a.orientation.slerp(alpha, b.orientation).normalized();
  return out;
}

OdometryBuffer::OdometryBuffer(const OdometryBufferConfig& config) : config_(config) { config_.validate(); }

core::TimeNs OdometryBuffer::oldestStamp() const { return samples_.empty() ? 0 : samples_.front().stamp_ns; }
core::TimeNs OdometryBuffer::newestStamp() const { return samples_.empty() ? 0 : samples_.back().stamp_ns; }

bool OdometryBuffer::insert(core::TimeNs stamp_ns, const core::Pose& pose_w) {
  const double qn = pose_w.orientation.norm();
  if (!pose_w.position.allFinite() || !pose_w.orientation.coeffs().allFinite() || !(qn > 1e-9)) {
    ++stats_.rejected_invalid;
    return false;
  }
  Sample s{stamp_ns, core::Pose{pose_w.position, pose_w.orientation.normalized()}};
  if (samples_.empty() || stamp_ns > samples_.back().stamp_ns) {
    samples_.push_back(s);
  } else {
    if (stamp_ns < samples_.front().stamp_ns && samples_.size() >= config_.capacity) {
      ++stats_.rejected_too_old;
      return false;
    }
    auto it = std::lower_bound(samples_.begin(), samples_.end(), stamp_ns,
                               [](const Sample& x, core::TimeNs t) { return x.stamp_ns < t; });
    if (it != samples_.end() && it->stamp_ns == stamp_ns) {
      *it = s;
      ++stats_.replaced;
      return true;
    }
    ++stats_.out_of_order;
    samples_.insert(it, s);
  }
  ++stats_.inserted;
  while (samples_.size() > config_.capacity) {
    samples_.pop_front();
    ++stats_.dropped_capacity;
  }
  return true;
}

PoseLookup OdometryBuffer::poseAt(core::TimeNs stamp_ns) const {
  PoseLookup r;
  if (samples_.empty()) return r;
  const Sample& first = samples_.front();
  const Sample& last = samples_.back();
  if (stamp_ns < first.stamp_ns) {
    if (first.stamp_ns - stamp_ns <= config_.end_tolerance_ns) return {PoseLookupStatus::kOk, first.pose_w};
    r.status = PoseLookupStatus::kBeforeSpan;
    return r;
  }
  if (stamp_ns > last.stamp_ns) {
    if (stamp_ns - last.stamp_ns <= config_.end_tolerance_ns) return {PoseLookupStatus::kOk, last.pose_w};
    r.status = PoseLookupStatus::kAfterSpan;
    return r;
  }
  // First sample with stamp >= stamp_ns (exists: stamp_ns <= last.stamp_ns).
  auto hi = std::lower_bound(samples_.begin(), samples_.end(), stamp_ns,
                             [](const Sample& x, core::TimeNs t) { return x.stamp_ns < t; });
  if (hi->stamp_ns == stamp_ns) return {PoseLookupStatus::kOk, hi->pose_w};
  const Sample& b = *hi;
  const Sample& a = *(hi - 1);
  const core::TimeNs dt = b.stamp_ns - a.stamp_ns;
  if (dt > config_.max_gap_ns) {
    r.status = PoseLookupStatus::kGap;
    return r;
  }
  const double alpha = static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(dt);
  return {PoseLookupStatus::kOk, interpolatePose(a.pose_w, b.pose_w, alpha)};
}

}  // namespace slider::perception
