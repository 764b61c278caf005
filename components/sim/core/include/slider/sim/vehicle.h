#pragma once
// Kinematic vehicle: follows a core::Trajectory exactly (perfect tracking: position and yaw
// are the polynomial's at sim time), hovers at its last pose with no trajectory, before the
// trajectory's start and after its end. Flags collisions (sphere of robot_radius vs the
// voxel world, checked along the motion at <= half-voxel steps) and v/a limit violations as
// EVENTS (counted when the condition starts, not per step), and integrates flown distance.
#include <cstdint>
#include <optional>

#include "slider/core/sensor.h"
#include "slider/core/trajectory.h"
#include "slider/sim/world.h"

namespace slider::sim {

struct VehicleConfig {
  double robot_radius_m = 0.3;       // collision sphere (m), (0, 2]
  double v_max_mps = 5.0;            // speed limit (m/s), (0, 50]
  double a_max_mps2 = 5.0;           // acceleration limit (m/s^2), (0, 100]
  double limit_tolerance = 0.05;     // relative slack before a violation is flagged, [0, 1]
  void validate() const;
};

struct VehicleStats {
  std::uint32_t collisions = 0;              // collision events (entering collision)
  std::uint32_t velocity_violations = 0;     // events: |v| > v_max (1+tol), incl. position jumps
  std::uint32_t acceleration_violations = 0; // events: |a| > a_max (1+tol)
  std::uint32_t out_of_bounds = 0;           // events: left the world bounds / flight volume
  std::uint32_t trajectories_received = 0;
  std::uint32_t trajectories_rejected = 0;   // empty / non-finite
  bool in_collision = false;
  core::Vec3 last_collision_w = core::Vec3::Zero();  // where the last collision event began
  core::TimeNs last_collision_ns = 0;
  double distance_m = 0.0;
  double max_speed_mps = 0.0;
  double max_accel_mps2 = 0.0;
};

class Vehicle {
 public:
  Vehicle(const VehicleConfig& cfg, const core::Pose& start_w, core::TimeNs t0_ns = 0);
  // Replaces the current trajectory. Returns false (and keeps the old one) if it is empty
  // or has non-finite coefficients / durations.
  bool setTrajectory(const core::Trajectory& traj);
  void clearTrajectory() { traj_.reset(); }
  [[nodiscard]] bool hasTrajectory() const { return traj_.has_value(); }
  // Advances to time t_ns (>= now). Checks the world for collisions along the way.
  void advanceTo(core::TimeNs t_ns, const World& world);

  [[nodiscard]] core::TimeNs now() const { return t_ns_; }
  [[nodiscard]] const core::Pose& pose() const { return pose_; }
  [[nodiscard]] const core::Vec3& velocity() const { return vel_; }
  [[nodiscard]] const core::Vec3& acceleration() const { return acc_; }
  [[nodiscard]] core::Odometry odometry(std::uint32_t seq = 0) const;
  [[nodiscard]] const VehicleStats& stats() const { return stats_; }
  [[nodiscard]] const VehicleConfig& config() const { return cfg_; }

 private:
  struct State {
    core::Vec3 p, v, a;
    double yaw, yaw_rate;
  };
  [[nodiscard]] State desired(core::TimeNs t) const;
  VehicleConfig cfg_;
  std::optional<core::Trajectory> traj_;
  core::TimeNs t_ns_;
  core::Pose pose_;
  core::Vec3 vel_ = core::Vec3::Zero(), acc_ = core::Vec3::Zero();
  double yaw_rate_ = 0.0;
  bool over_v_ = false, over_a_ = false, outside_ = false;
  VehicleStats stats_;
};

}  // namespace slider::sim
