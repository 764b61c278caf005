#include "slider/ground_station/target_matching.h"

#include <cmath>
#include <limits>

namespace slider::ground_station {

const char* toString(DetectionVerdict v) {
  switch (v) {
    case DetectionVerdict::kMatched: return "matched";
    case DetectionVerdict::kUnknownId: return "unknown_id";
    case DetectionVerdict::kOffPosition: return "off_position";
    case DetectionVerdict::kDuplicate: return "duplicate";
    case DetectionVerdict::kInvalid: return "invalid";
  }
  return "?";
}

TargetMatchResult matchTargets(const std::vector<core::TargetTruth>& truth,
                               const std::vector<core::TargetDetection>& detections,
                               double position_tolerance_m) {
  TargetMatchResult r;
  r.truth_perceived.assign(truth.size(), false);
  r.truth_perceived_ns.assign(truth.size(), 0);
  for (const auto& t : truth)
    if (t.seen) ++r.geometric;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.detections.resize(detections.size());
  // Best detection per truth target: index into detections and its error.
  std::vector<int> best(truth.size(), -1);
  std::vector<double> best_err(truth.size(), std::numeric_limits<double>::infinity());
  for (std::size_t d = 0; d < detections.size(); ++d) {
    DetectionMatch& m = r.detections[d];
    m.detection = detections[d];
    m.error_m = nan;
    if (!detections[d].position_w.allFinite()) {
      m.verdict = DetectionVerdict::kInvalid;
      continue;
    }
    // Closest truth target with the same id (ids should be unique, but be robust).
    int ti = -1;
    double err = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < truth.size(); ++t) {
      if (truth[t].tag_id != detections[d].tag_id) continue;
      const double e = (truth[t].position_w - detections[d].position_w).norm();
      if (e < err) { err = e; ti = static_cast<int>(t); }
    }
    if (ti < 0) {
      m.verdict = DetectionVerdict::kUnknownId;
      continue;
    }
    m.truth_index = ti;
    m.error_m = err;
    if (!(err <= position_tolerance_m)) {
      m.verdict = DetectionVerdict::kOffPosition;
      continue;
    }
    m.verdict = DetectionVerdict::kMatched;
    const auto ut = static_cast<std::size_t>(ti);
    if (err < best_err[ut]) {
      if (best[ut] >= 0) r.detections[static_cast<std::size_t>(best[ut])].verdict = DetectionVerdict::kDuplicate;
      best[ut] = static_cast<int>(d);
      best_err[ut] = err;
    } else {
      m.verdict = DetectionVerdict::kDuplicate;
    }
  }
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (best[t] < 0) continue;
    r.truth_perceived[t] = true;
    r.truth_perceived_ns[t] = detections[static_cast<std::size_t>(best[t])].first_seen_ns;
    ++r.perceived;
  }
  for (const auto& m : r.detections)
    if (m.verdict == DetectionVerdict::kUnknownId || m.verdict == DetectionVerdict::kOffPosition) ++r.false_positives;
  return r;
}

}  // namespace slider::ground_station
