#pragma once
// Geometric sensor model used by the observation-quality checks: FoV in the sensor frame
// (360 deg horizontal by default, elevation band), good-observation range, and an optional
// facing constraint (angle between the surface normal and the direction to the sensor).
#include <cmath>

#include "slider/core/geometry.h"
#include "slider/frontier/frontier_config.h"

namespace slider::frontier {

class SensorModel {
 public:
  SensorModel() = default;
  SensorModel(const SensorFov& fov, double max_incidence_deg);

  // True when p_w lies in the FoV of a sensor at sensor_w and within the good range.
  // *dist_m receives |p - sensor| (also when false).
  [[nodiscard]] bool inFovAndRange(const core::Pose& sensor_w, const core::Vec3& p_w, double* dist_m) const;
  // True when the surface with unit normal n_w at p_w faces the sensor at sensor_pos_w
  // within the incidence limit.
  [[nodiscard]] bool facing(const core::Vec3& sensor_pos_w, const core::Vec3& p_w, const core::Vec3& n_w) const;
  [[nodiscard]] double goodRange() const { return range_m_; }

 private:
  double range_m_ = 0.0;
  double sin_min_el_ = -1.0, sin_max_el_ = 1.0;
  bool full_circle_ = true;
  double half_h_rad_ = M_PI;
  double cos_max_incidence_ = 0.0;
};

}  // namespace slider::frontier
