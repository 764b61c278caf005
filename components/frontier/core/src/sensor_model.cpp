#include "slider/frontier/sensor_model.h"

namespace slider::frontier {

SensorModel::SensorModel(const SensorFov& fov, double max_incidence_deg)
    : range_m_(fov.good_range_m),
      sin_min_el_(std::sin(fov.min_elevation_deg * M_PI / 180.0)),
      sin_max_el_(std::sin(fov.max_elevation_deg * M_PI / 180.0)),
      full_circle_(fov.horizontal_deg >= 360.0),
      half_h_rad_(0.5 * fov.horizontal_deg * M_PI / 180.0),
      cos_max_incidence_(std::cos(max_incidence_deg * M_PI / 180.0)) {}

bool SensorModel::inFovAndRange(const core::Pose& sensor_w, const core::Vec3& p_w, double* dist_m) const {
  const core::Vec3 d_w = p_w - sensor_w.position;
  const double r = d_w.norm();
  if (dist_m != nullptr) *dist_m = r;
  if (r > range_m_) return false;
  if (r < 1e-9) return true;
  const core::Vec3 d_s = sensor_w.orientation.conjugate() * d_w;
  const double s = d_s.z() / r;
  if (s < sin_min_el_ || s > sin_max_el_) return false;
  if (!full_circle_ && std::abs(std::atan2(d_s.y(), d_s.x())) > half_h_rad_) return false;
  return true;
}

bool SensorModel::facing(const core::Vec3& sensor_pos_w, const core::Vec3& p_w, const core::Vec3& n_w) const {
  const core::Vec3 to_sensor = sensor_pos_w - p_w;
  const double r = to_sensor.norm();
  if (r < 1e-9) return true;
  // cos_max_incidence_ == cos(90 deg) ~ 0 still rejects back faces.
  return n_w.dot(to_sensor) >= std::max(cos_max_incidence_, 1e-6) * r;
}

}  // namespace slider::frontier
