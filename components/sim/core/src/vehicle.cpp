#include "slider/sim/vehicle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slider::sim {

void VehicleConfig::validate() const {
  if (!(robot_radius_m > 0.0 && robot_radius_m <= 2.0)) throw std::invalid_argument("VehicleConfig.robot_radius_m must be in (0, 2]");
  if (!(v_max_mps > 0.0 && v_max_mps <= 50.0)) throw std::invalid_argument("VehicleConfig.v_max_mps must be in (0, 50]");
  if (!(a_max_mps2 > 0.0 && a_max_mps2 <= 100.0)) throw std::invalid_argument("VehicleConfig.a_max_mps2 must be in (0, 100]");
  if (!(limit_tolerance >= 0.0 && limit_tolerance <= 1.0))
    throw std::invalid_argument("VehicleConfig.limit_tolerance must be in [0, 1]");
}

Vehicle::Vehicle(const VehicleConfig& cfg, const core::Pose& start_w, core::TimeNs t0_ns)
    : cfg_(cfg), t_ns_(t0_ns), pose_(start_w) {
  cfg_.validate();
  if (!start_w.position.allFinite()) throw std::invalid_argument("Vehicle: start pose must be finite");
  pose_ = core::Pose::fromYaw(start_w.position, start_w.yaw());
}

bool Vehicle::setTrajectory(const core::Trajectory& traj) {
  ++stats_.trajectories_received;
  bool ok = !traj.pieces.empty();
  for (const auto& pc : traj.pieces)
    ok = ok && std::isfinite(pc.duration_s) && pc.duration_s >= 0.0 && pc.coeffs.allFinite() && pc.yaw_coeffs.allFinite();
  if (!ok) {
    ++stats_.trajectories_rejected;
    return false;
  }
  traj_ = traj;
  return true;
}

Vehicle::State Vehicle::desired(core::TimeNs t) const {
  State s{pose_.position, core::Vec3::Zero(), core::Vec3::Zero(), pose_.yaw(), 0.0};
  if (!traj_ || t < traj_->start_time_ns) return s;  // hover until the trajectory starts
  const core::TrajectoryState ts = traj_->evaluate(t);
  return {ts.position, ts.velocity, ts.acceleration, ts.yaw, ts.yaw_rate};
}

void Vehicle::advanceTo(core::TimeNs t_ns, const World& world) {
  if (t_ns <= t_ns_) return;
  const double dt = core::toSec(t_ns - t_ns_);
  const State s = desired(t_ns);
  const core::Vec3 p0 = pose_.position;
  const core::Vec3 delta = s.p - p0;
  const double dist = delta.norm();
  // Collision sweep along the segment at <= half-voxel steps.
  const int steps = std::max(1, static_cast<int>(std::ceil(dist / (0.5 * world.grid.resolution()))));
  bool collided = false, outside = false;
  core::Vec3 hit = p0;
  for (int k = 1; k <= steps; ++k) {
    const core::Vec3 p = p0 + delta * (static_cast<double>(k) / steps);
    if (!world.grid.bounds().contains(p) || p.z() < world.flight_z_min_m || p.z() > world.flight_z_max_m) outside = true;
    if (world.grid.sphereCollides(p, cfg_.robot_radius_m) || p.z() - cfg_.robot_radius_m < world.grid.bounds().min.z()) {
      collided = true;
      hit = p;
      break;
    }
  }
  if (collided && !stats_.in_collision) {
    ++stats_.collisions;
    stats_.last_collision_w = hit;
    stats_.last_collision_ns = t_ns;
  }
  stats_.in_collision = collided;
  if (outside && !outside_) ++stats_.out_of_bounds;
  outside_ = outside;
  // Limits: the commanded derivatives, and the actual displacement (catches jumps between
  // trajectories that do not start at the current position).
  const double speed = std::max(s.v.norm(), dist / dt);
  const double accel = s.a.norm();
  const bool over_v = speed > cfg_.v_max_mps * (1.0 + cfg_.limit_tolerance);
  const bool over_a = accel > cfg_.a_max_mps2 * (1.0 + cfg_.limit_tolerance);
  if (over_v && !over_v_) ++stats_.velocity_violations;
  if (over_a && !over_a_) ++stats_.acceleration_violations;
  over_v_ = over_v;
  over_a_ = over_a;
  stats_.max_speed_mps = std::max(stats_.max_speed_mps, s.v.norm());
  stats_.max_accel_mps2 = std::max(stats_.max_accel_mps2, accel);
  stats_.distance_m += dist;
  pose_ = core::Pose::fromYaw(s.p, s.yaw);
  vel_ = s.v;
  acc_ = s.a;
  yaw_rate_ = s.yaw_rate;
  t_ns_ = t_ns;
}

core::Odometry Vehicle::odometry(std::uint32_t seq) const {
  core::Odometry o;
  o.stamp_ns = t_ns_;
  o.seq = seq;
  o.pose_w = pose_;
  o.velocity_w = vel_;
  o.angular_velocity_b = core::Vec3(0.0, 0.0, yaw_rate_);
  return o;
}

}  // namespace slider::sim
