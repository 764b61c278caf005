#pragma once
// Simulator ground truth (never available on a real drone).
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

struct TargetTruth {
  std::int32_t tag_id = -1;
  Vec3 position_w = Vec3::Zero();
  Vec3 normal_w = Vec3::UnitX();
  bool seen = false;                   // by the geometric observation model
  TimeNs seen_ns = 0;                  // first time seen (0 if not)
  bool operator==(const TargetTruth&) const = default;
};

struct GroundTruth {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  std::vector<TargetTruth> targets;
  double coverage = 0.0;               // fraction [0,1] of target-relevant surface seen
  std::uint32_t collisions = 0;        // collision events so far
  std::uint32_t velocity_violations = 0;
  std::uint32_t acceleration_violations = 0;
  double distance_m = 0.0;             // flown distance so far
  double max_speed_mps = 0.0;
  Aabb world_bounds_w;
  bool operator==(const GroundTruth&) const = default;
};

}  // namespace slider::core
