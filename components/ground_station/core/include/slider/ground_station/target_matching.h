#pragma once
// Matching perceived AprilTag targets against the simulator's ground truth.
#include <cstdint>
#include <vector>

#include "slider/core/targets.h"
#include "slider/core/truth.h"

namespace slider::ground_station {

enum class DetectionVerdict : std::uint8_t {
  kMatched = 0,       // id of a ground-truth target, within the position tolerance
  kUnknownId = 1,     // no ground-truth target has this id
  kOffPosition = 2,   // id known, but farther than the tolerance from that target
  kDuplicate = 3,     // a second detection of an already matched target
  kInvalid = 4,       // non-finite position
};

const char* toString(DetectionVerdict v);

struct DetectionMatch {
  core::TargetDetection detection;
  DetectionVerdict verdict = DetectionVerdict::kInvalid;
  double error_m = 0.0;               // distance to the truth target with that id (NaN if none)
  int truth_index = -1;               // index into GroundTruth::targets (-1 if none)
};

struct TargetMatchResult {
  std::vector<DetectionMatch> detections;   // one per input detection, same order
  std::vector<bool> truth_perceived;        // per truth target: matched by a detection
  std::vector<core::TimeNs> truth_perceived_ns;  // first_seen_ns of the matching detection (0 if none)
  std::size_t perceived = 0;                // truth targets matched
  std::size_t geometric = 0;                // truth targets seen by the geometric model
  std::size_t false_positives = 0;          // detections not matched (unknown id / off position)
};

// Each truth target is matched at most once (by the closest detection with its id).
TargetMatchResult matchTargets(const std::vector<core::TargetTruth>& truth,
                               const std::vector<core::TargetDetection>& detections,
                               double position_tolerance_m);

}  // namespace slider::ground_station
