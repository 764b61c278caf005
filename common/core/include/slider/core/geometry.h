#pragma once
// Shared geometric types. Frames: "world" (w) is the fixed map frame, z up, metres;
// "body" (b) is the vehicle frame (x forward, y left, z up); sensors have their own frames
// given by an extrinsic pose T_b_s (sensor in body).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>

namespace slider::core {

using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Vec3i = Eigen::Vector3i;
using Quat = Eigen::Quaterniond;

// A rigid transform: position of the child frame's origin and its orientation, both
// expressed in the parent frame (T_parent_child).
struct Pose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();

  [[nodiscard]] Vec3 transform(const Vec3& p_child) const { return orientation * p_child + position; }
  [[nodiscard]] Pose operator*(const Pose& child) const {
    return Pose{transform(child.position), (orientation * child.orientation).normalized()};
  }
  [[nodiscard]] Pose inverse() const {
    const Quat qi = orientation.conjugate();
    return Pose{-(qi * position), qi};
  }
  [[nodiscard]] double yaw() const;
  static Pose fromYaw(const Vec3& p, double yaw_rad);
  bool operator==(const Pose& o) const {
    return position == o.position && orientation.coeffs() == o.orientation.coeffs();
  }
};

inline double Pose::yaw() const {
  const Quat& q = orientation;
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}
inline Pose Pose::fromYaw(const Vec3& p, double yaw_rad) {
  return Pose{p, Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()))};
}

// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Vec3& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  void extend(const Aabb& b) { if (!b.empty()) { min = min.cwiseMin(b.min); max = max.cwiseMax(b.max); } }
  [[nodiscard]] bool intersects(const Aabb& b) const {
    return !empty() && !b.empty() && (min.array() <= b.max.array()).all() && (b.min.array() <= max.array()).all();
  }
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  // Shrunk by `margin` on every side; an axis thinner than 2 * margin collapses to its centre.
  [[nodiscard]] Aabb shrunk(double margin) const {
    Aabb s{min + Vec3::Constant(margin), max - Vec3::Constant(margin)};
    for (int k = 0; k < 3; ++k)
      if (s.min[k] > s.max[k]) s.min[k] = s.max[k] = 0.5 * (min[k] + max[k]);
    return s;
  }
  bool operator==(const Aabb& o) const { return min == o.min && max == o.max; }
};

// The lattice over box b at step res (both faces included): the samples of the box tests
// (OccupancyQuery::boxFree, SeenFloor::allowsBox).
struct BoxLattice {
  BoxLattice(const Aabb& b, double res) : box(b), step(res) {
    for (int k = 0; k < 3; ++k) n[k] = static_cast<int>(std::ceil((b.max[k] - b.min[k]) / res - 1e-9));
  }
  // The i-th sample (0 .. n[k]) on axis k.
  [[nodiscard]] double at(int k, int i) const { return std::min(box.min[k] + i * step, box.max[k]); }
  Aabb box;
  double step;
  int n[3] = {0, 0, 0};
};

// True when every component is finite (no NaN / inf).
template <class Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& m) { return m.allFinite(); }

}  // namespace slider::core
