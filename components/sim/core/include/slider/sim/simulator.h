#pragma once
// Simulator: owns the world, the targets, the vehicle and the sensors, and advances sim time
// deterministically. No clock is read: time moves only through step(). Same config (seeds
// included) + same sequence of calls -> identical outputs.
//
// Typical node loop (lockstep or timed):
//   Simulator sim(cfg);
//   sim.setTrajectory(traj);                  // whenever planning/trajectory arrives
//   sim.step(dt);                             // advance sim time
//   if (sim.lidarDue())  publish(sim.scanLidar());
//   if (sim.cameraDue()) publish(sim.renderCameras());
//   publish(sim.odometry());
//   if (truth due)       publish(sim.groundTruth());
#include <cstdint>
#include <memory>
#include <vector>

#include "slider/core/sensor.h"
#include "slider/core/trajectory.h"
#include "slider/core/truth.h"
#include "slider/sim/camera.h"
#include "slider/sim/lidar.h"
#include "slider/sim/observation.h"
#include "slider/sim/targets.h"
#include "slider/sim/vehicle.h"
#include "slider/sim/world.h"

namespace slider::sim {

struct SimulatorConfig {
  WorldConfig world;
  TargetConfig targets;
  LidarConfig lidar;
  CameraConfig camera;
  ObservationConfig observation;
  VehicleConfig vehicle;
  double coverage_period_s = 0.5;    // coverage update period in sim time (s), (0, 60]
  double target_check_period_s = 0.1;  // target-visibility check period (s), (0, 10]
  double reach_step_m = 0.5;         // reachability lattice step (m), (0, 2*(robot_radius+0.05)]
  void validate() const;             // validates every sub-config
};

class Simulator {
 public:
  // Builds the world from cfg.world, places the targets, puts the vehicle at the start.
  explicit Simulator(const SimulatorConfig& cfg);
  // Uses a prepared world and targets (tests, custom scenes); cfg.world is ignored.
  Simulator(const SimulatorConfig& cfg, World world, std::vector<Target> targets);

  // Advances sim time by dt (> 0): vehicle motion, collision / limit checks, target
  // observation (every target_check_period_s) and coverage (every coverage_period_s).
  // Throws std::invalid_argument for dt <= 0 or non-finite.
  void step(double dt_s);
  void stepNs(core::TimeNs dt_ns);
  [[nodiscard]] core::TimeNs now() const { return vehicle_.now(); }

  // Trajectory input (planning/trajectory). Returns false for an invalid trajectory (kept
  // counted in vehicle stats; the previous one stays active).
  bool setTrajectory(const core::Trajectory& traj) { return vehicle_.setTrajectory(traj); }
  void clearTrajectory() { vehicle_.clearTrajectory(); }

  // Sensors at the current sim time. scanLidar() uses scan index now/period, so repeated
  // calls at one time give the same scan. lidarDue()/cameraDue() are true once per period
  // (they advance the internal schedule when they return true).
  [[nodiscard]] bool lidarDue();
  [[nodiscard]] bool cameraDue();
  [[nodiscard]] core::LidarScan scanLidar() const;
  [[nodiscard]] std::vector<core::CameraImage> renderCameras() const;
  [[nodiscard]] core::CameraImage renderCamera(int face) const;
  [[nodiscard]] core::Odometry odometry() const;
  // Ground truth: targets seen by the geometric model (and when), coverage, collisions,
  // limit violations, distance flown.
  [[nodiscard]] core::GroundTruth groundTruth() const;

  [[nodiscard]] const World& world() const { return world_; }
  [[nodiscard]] const std::vector<Target>& targets() const { return targets_; }
  [[nodiscard]] const Vehicle& vehicle() const { return vehicle_; }
  [[nodiscard]] const CameraRig& cameraRig() const { return camera_; }
  [[nodiscard]] const Lidar& lidar() const { return lidar_; }
  [[nodiscard]] const CoverageTracker& coverage() const { return *coverage_; }
  [[nodiscard]] const Reachability& reachability() const { return *reach_; }
  [[nodiscard]] const SimulatorConfig& config() const { return cfg_; }
  [[nodiscard]] core::Pose cameraPose() const;   // omni camera centre, body orientation
  // Bytes held by the world grid, the coverage structure and the reachability lattice.
  [[nodiscard]] std::size_t memoryBytes() const;

 private:
  void init();
  void observe();
  SimulatorConfig cfg_;
  World world_;
  std::unique_ptr<Reachability> reach_;
  std::vector<Target> targets_;
  std::vector<core::TargetTruth> truth_;
  Lidar lidar_;
  CameraRig camera_;
  Vehicle vehicle_;
  std::unique_ptr<CoverageTracker> coverage_;
  core::TimeNs next_coverage_ns_ = 0, next_target_check_ns_ = 0, next_lidar_ns_ = 0, next_camera_ns_ = 0;
  mutable std::uint32_t truth_seq_ = 0;
};

}  // namespace slider::sim
