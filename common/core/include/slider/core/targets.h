#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

// A confirmed target (fused AprilTag sightings).
struct TargetDetection {
  std::int32_t tag_id = -1;
  std::string family = "tag36h11";
  Vec3 position_w = Vec3::Zero();      // mean tag centre (m)
  Vec3 normal_w = Vec3::UnitX();       // mean outward normal of the tag plane
  std::uint32_t sightings = 0;
  TimeNs first_seen_ns = 0;
  TimeNs last_seen_ns = 0;
  double spread_m = 0.0;               // RMS distance of sightings from the mean
  double best_margin = 0.0;            // best decision margin seen
  bool operator==(const TargetDetection&) const = default;
};

struct TargetList {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  std::vector<TargetDetection> targets;
  bool operator==(const TargetList&) const = default;
};

}  // namespace slider::core
