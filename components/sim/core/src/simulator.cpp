#include "slider/sim/simulator.h"

#include <cmath>
#include <stdexcept>

namespace slider::sim {

void SimulatorConfig::validate() const {
  world.validate();
  targets.validate();
  lidar.validate();
  camera.validate();
  observation.validate();
  vehicle.validate();
  if (!(coverage_period_s > 0.0 && coverage_period_s <= 60.0))
    throw std::invalid_argument("SimulatorConfig.coverage_period_s must be in (0, 60]");
  if (!(target_check_period_s > 0.0 && target_check_period_s <= 10.0))
    throw std::invalid_argument("SimulatorConfig.target_check_period_s must be in (0, 10]");
  if (!(reach_step_m > 0.0 && reach_step_m <= 2.0 * (vehicle.robot_radius_m + 0.05)))
    throw std::invalid_argument("SimulatorConfig.reach_step_m must be in (0, 2*(vehicle.robot_radius_m+0.05)]");
}

namespace {
const SimulatorConfig& validated(const SimulatorConfig& c) {
  c.validate();
  return c;
}
}  // namespace

Simulator::Simulator(const SimulatorConfig& cfg)
    : cfg_(validated(cfg)),
      world_(makeWorld(cfg.world)),
      lidar_(cfg.lidar),
      camera_(cfg.camera),
      vehicle_(cfg.vehicle, world_.start_pose_w) {
  reach_ = std::make_unique<Reachability>(world_, cfg_.vehicle.robot_radius_m, cfg_.reach_step_m);
  targets_ = placeTargets(world_, *reach_, cfg_.targets);
  init();
}

Simulator::Simulator(const SimulatorConfig& cfg, World world, std::vector<Target> targets)
    : cfg_(validated(cfg)),
      world_(std::move(world)),
      targets_(std::move(targets)),
      lidar_(cfg.lidar),
      camera_(cfg.camera),
      vehicle_(cfg.vehicle, world_.start_pose_w) {
  reach_ = std::make_unique<Reachability>(world_, cfg_.vehicle.robot_radius_m, cfg_.reach_step_m);
  init();
}

void Simulator::init() {
  truth_.clear();
  for (const Target& t : targets_) truth_.push_back(core::TargetTruth{t.tag_id, t.position_w, t.normal_w, false, 0});
  coverage_ = std::make_unique<CoverageTracker>(world_, cfg_.observation);
  observe();
  next_coverage_ns_ = core::fromSec(cfg_.coverage_period_s);
  next_target_check_ns_ = core::fromSec(cfg_.target_check_period_s);
}

core::Pose Simulator::cameraPose() const {
  const core::Pose& b = vehicle_.pose();
  return core::Pose{b.transform(cfg_.camera.offset_b), b.orientation};
}

void Simulator::observe() {
  const core::Pose cam = cameraPose();
  for (auto& t : truth_) {
    if (t.seen) continue;
    if (targetVisible(world_.grid, cfg_.observation, cam, t.position_w, t.normal_w)) {
      t.seen = true;
      t.seen_ns = now();
    }
  }
}

void Simulator::stepNs(core::TimeNs dt_ns) {
  if (dt_ns <= 0) throw std::invalid_argument("Simulator::step: dt must be > 0");
  vehicle_.advanceTo(now() + dt_ns, world_);
  if (now() >= next_target_check_ns_) {
    observe();
    while (next_target_check_ns_ <= now()) next_target_check_ns_ += core::fromSec(cfg_.target_check_period_s);
  }
  if (now() >= next_coverage_ns_) {
    coverage_->observe(world_.grid, cameraPose());
    while (next_coverage_ns_ <= now()) next_coverage_ns_ += core::fromSec(cfg_.coverage_period_s);
  }
}

void Simulator::step(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) throw std::invalid_argument("Simulator::step: dt_s must be finite and > 0");
  stepNs(std::max<core::TimeNs>(1, core::fromSec(dt_s)));
}

bool Simulator::lidarDue() {
  if (now() < next_lidar_ns_) return false;
  const core::TimeNs period = core::fromSec(1.0 / cfg_.lidar.rate_hz);
  while (next_lidar_ns_ <= now()) next_lidar_ns_ += period;
  return true;
}

bool Simulator::cameraDue() {
  if (now() < next_camera_ns_) return false;
  const core::TimeNs period = core::fromSec(1.0 / cfg_.camera.rate_hz);
  while (next_camera_ns_ <= now()) next_camera_ns_ += period;
  return true;
}

core::LidarScan Simulator::scanLidar() const {
  const core::TimeNs period = core::fromSec(1.0 / cfg_.lidar.rate_hz);
  const auto index = static_cast<std::uint64_t>(now() / std::max<core::TimeNs>(1, period));
  return lidar_.scan(world_.grid, vehicle_.pose(), now(), index);
}

std::vector<core::CameraImage> Simulator::renderCameras() const {
  const core::TimeNs period = core::fromSec(1.0 / cfg_.camera.rate_hz);
  const auto seq = static_cast<std::uint32_t>(now() / std::max<core::TimeNs>(1, period));
  return camera_.renderAll(world_.grid, targets_, vehicle_.pose(), now(), seq);
}

core::CameraImage Simulator::renderCamera(int face) const {
  return camera_.renderFace(world_.grid, targets_, vehicle_.pose(), face, now(), 0);
}

core::Odometry Simulator::odometry() const {
  const core::TimeNs period = core::fromSec(0.01);
  return vehicle_.odometry(static_cast<std::uint32_t>(now() / period));
}

core::GroundTruth Simulator::groundTruth() const {
  core::GroundTruth g;
  g.stamp_ns = now();
  g.seq = truth_seq_++;
  g.targets = truth_;
  g.coverage = coverage_->coverage();
  const VehicleStats& s = vehicle_.stats();
  g.collisions = s.collisions;
  g.velocity_violations = s.velocity_violations;
  g.acceleration_violations = s.acceleration_violations;
  g.distance_m = s.distance_m;
  g.max_speed_mps = s.max_speed_mps;
  g.world_bounds_w = world_.bounds();
  return g;
}

std::size_t Simulator::memoryBytes() const {
  return world_.memoryBytes() + coverage_->memoryBytes() + reach_->memoryBytes();
}

}  // namespace slider::sim
