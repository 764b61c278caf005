// slider_sim: the simulator component. Owns sim time: publishes sim/clock, odom,
// lidar/points, camera/images and sim/truth, and follows planning/trajectory.
// Clock modes: realtime, scaled (rate x real time) and lockstep (see slider/node/lockstep.h).
#include <chrono>
#include <thread>

#include "slider/node/context.h"
#include "slider/node/lockstep.h"
#include "sim_config_reader.h"
#include "slider/sim/simulator.h"

namespace slider::sim {
namespace {

using Clock = std::chrono::steady_clock;

class SimNode {
 public:
  explicit SimNode(node::Context& ctx) : ctx_(ctx) {
    if (!ctx.simClock()) throw std::invalid_argument("slider_sim needs --clock sim (it publishes and runs on sim/clock)");
    ctx.setLockstepCoordinator();
    readConfig();
    cfg_.validate();
    {
      const auto t0 = Clock::now();
      sim_ = std::make_unique<Simulator>(cfg_);
      const double reachable = 100.0 * sim_->reachability().reachableShare();
      log::info("world '{}' (seed {}) built in {:.2f} s: {} targets, {:.1f} MB, {:.1f} % of the flight volume reachable from the start",
                cfg_.world.kind, cfg_.world.seed, std::chrono::duration<double>(Clock::now() - t0).count(), sim_->targets().size(),
                static_cast<double>(sim_->memoryBytes()) / 1e6, reachable);
      // The targets are placed where the robot can reach: a start boxed in (a closed room, a
      // start inside clutter) puts every target beside it (garage seed 5 before session 24: 0.2 %).
      if (reachable < 10.0)
        log::warn("world '{}' (seed {}): only {:.1f} % of the flight volume is reachable from the start ({:.2f}, {:.2f}, {:.2f}): "
                  "the targets are all placed there",
                  cfg_.world.kind, cfg_.world.seed, reachable, sim_->world().start_pose_w.position.x(),
                  sim_->world().start_pose_w.position.y(), sim_->world().start_pose_w.position.z());
    }
    ctx.stats().setBytes("sim.world", sim_->memoryBytes());

    clock_w_ = &ctx.advertise<msg::topics::SimClock>();
    odom_w_ = &ctx.advertise<msg::topics::Odom>();
    lidar_w_ = &ctx.advertise<msg::topics::LidarPoints>();
    truth_w_ = &ctx.advertise<msg::topics::SimTruth>();
    if (camera_enabled_) camera_w_ = &ctx.advertise<msg::topics::CameraImages>();
    ctx.subscribe<msg::topics::PlanningTrajectory>([this](core::Trajectory&& t) {
      if (!sim_->setTrajectory(t)) {
        ctx_.stats().add("sim.rejected_trajectories");
        limiter_.warn("traj", "rejected trajectory #{} (invalid pieces)", t.id);
      }
    });
    if (mode_ == core::ClockMode::kLockstep) {
      coordinator_ = std::make_unique<node::LockstepCoordinator>(participants_);
      ctx.subscribe<msg::topics::Lockstep>([this](core::LockstepAck&& a) { coordinator_->onAck(a); });
    }
    ctx.setLoop([this] { loopOnce(); });
    wall_start_ = Clock::now();
  }

 private:
  void readConfig() {
    auto c = ctx_.config();
    readWorldConfig(c, cfg_);

    auto l = c.section("lidar");
    l.get("points_per_scan", cfg_.lidar.points_per_scan, {1, 1000000});
    l.get("rate_hz", cfg_.lidar.rate_hz, {0.1, 100.0}, "Hz");
    l.get("fov_min_deg", cfg_.lidar.fov_min_deg, {-90.0, 90.0}, "deg");
    l.get("fov_max_deg", cfg_.lidar.fov_max_deg, {-90.0, 90.0}, "deg");
    l.get("max_range_m", cfg_.lidar.max_range_m, {0.1, 200.0}, "m");
    l.get("range_noise_std_m", cfg_.lidar.range_noise_std_m, {0.0, 1.0}, "m");
    l.get("seed", cfg_.lidar.seed);
    l.get("threads", cfg_.lidar.threads, {1, 16});

    auto cam = c.section("camera");
    cam.get("enabled", camera_enabled_);
    cam.get("faces", cfg_.camera.faces, {1, 8});
    cam.get("width", cfg_.camera.width, {16, 4096}, "px");
    cam.get("height", cfg_.camera.height, {16, 4096}, "px");
    cam.get("rate_hz", cfg_.camera.rate_hz, {0.01, 60.0}, "Hz");
    cam.get("tag_edge_m", cfg_.camera.tag_edge_m, {0.01, 5.0}, "m");
    cam.get("threads", cfg_.camera.threads, {1, 16});
    cam.get("shading_step", cfg_.camera.shading_step, {1, 8});

    c.get("coverage_period_s", cfg_.coverage_period_s, {0.01, 60.0}, "s");

    auto k = c.section("clock");
    std::string mode = "realtime";
    k.getChoice("mode", mode, {"realtime", "scaled", "lockstep"});
    mode_ = mode == "lockstep" ? core::ClockMode::kLockstep : mode == "scaled" ? core::ClockMode::kScaled : core::ClockMode::kRealTime;
    k.get("rate", rate_, {0.01, 1000.0});
    k.get("step_s", step_s_, {0.001, 0.1}, "s");
    k.get("odom_rate_hz", odom_rate_hz_, {1.0, 1000.0}, "Hz");
    k.get("truth_rate_hz", truth_rate_hz_, {0.1, 100.0}, "Hz");
    k.get("max_sim_time_s", max_sim_time_s_, {0.0, 1e6}, "s");
    auto ls = c.section("lockstep");
    ls.get("participants", participants_);
    ls.get("step_timeout_s", step_timeout_s_, {0.1, 600.0}, "s");
    ls.get("join_timeout_s", join_timeout_s_, {0.1, 600.0}, "s");
    ls.get("settle_s", settle_s_, {0.0, 10.0}, "s");
    if (mode_ == core::ClockMode::kLockstep && !ctx_.options().lockstep)
      c.fail("clock.mode", "lockstep needs the --lockstep flag (reliable sensor QoS)");
    if (mode_ != core::ClockMode::kScaled) rate_ = 1.0;
  }

  // ---- the loop -----------------------------------------------------------------------

  void loopOnce() {
    if (mode_ == core::ClockMode::kLockstep && !joined_) {
      join();
      return;
    }
    if (max_sim_time_s_ > 0 && core::toSec(sim_->now()) >= max_sim_time_s_) {
      log::info("max_sim_time_s {} reached: stopping", max_sim_time_s_);
      ctx_.requestStop(0);
      return;
    }
    stepOnce();
    if (mode_ == core::ClockMode::kLockstep) {
      waitQuiescent(step_ > 0 ? step_ - 1 : 0, "data");
      publishTick();
      waitQuiescent(step_, "tick");
    } else {
      publishTick();
      // Pace against the wall clock; handle incoming trajectories while waiting.
      const auto due = wall_start_ + std::chrono::nanoseconds(static_cast<std::int64_t>(core::toSec(sim_->now()) / rate_ * 1e9));
      do {
        const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(due - Clock::now()).count();
        ctx_.executor().spinOnce(std::max<std::int64_t>(0, std::min<std::int64_t>(left, DDS_MSECS(5))));
      } while (Clock::now() < due && !ctx_.stopRequested());
    }
    ctx_.stats().set("sim.sim_time_ms", static_cast<std::uint64_t>(sim_->now() / 1000000));
    ctx_.stats().set("sim.wall_time_ms",
                     static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - wall_start_).count()));
  }

  void join() {
    // Tick 0 until every participant acked it, then let discovery settle.
    if (join_started_.time_since_epoch().count() == 0) {
      join_started_ = Clock::now();
      log::info("lockstep: waiting for {} participant(s)", participants_.size());
    }
    // Tick 0 every 100 ms (spinOnce returns early on our own tick: wait out the period).
    publishTick();
    const auto next_tick = Clock::now() + std::chrono::milliseconds(100);
    while (Clock::now() < next_tick && !ctx_.stopRequested()) ctx_.executor().spinOnce(DDS_MSECS(20));
    if (!coordinator_->allJoined()) {
      if (std::chrono::duration<double>(Clock::now() - join_started_).count() < join_timeout_s_) return;
      log::warn("lockstep: join timeout after {} s, starting without the participants that did not join", join_timeout_s_);
      dropLaggards(0);
    }
    const auto settle_end = Clock::now() + std::chrono::milliseconds(static_cast<int>(settle_s_ * 1000));
    while (Clock::now() < settle_end && !ctx_.stopRequested()) {
      publishTick();
      ctx_.executor().spinOnce(DDS_MSECS(50));
    }
    log::info("lockstep: {} participant(s) joined, starting", coordinator_->participants().size());
    joined_ = true;
    wall_start_ = Clock::now();
  }

  void stepOnce() {
    {
      auto t = ctx_.stats().time("sim.step");
      sim_->stepNs(static_cast<core::TimeNs>(step_s_ * 1e9));
    }
    ++step_;
    const core::TimeNs now = sim_->now();
    if (now >= next_odom_ns_) {
      odom_w_->write(sim_->odometry());
      next_odom_ns_ = now + static_cast<core::TimeNs>(1e9 / odom_rate_hz_) - 1000;
    }
    if (sim_->lidarDue()) {
      core::LidarScan scan;
      {
        auto t = ctx_.stats().time("sim.lidar");
        scan = sim_->scanLidar();
      }
      lidar_w_->write(scan);
    }
    if (camera_enabled_ && sim_->cameraDue()) {
      std::vector<core::CameraImage> images;
      {
        auto t = ctx_.stats().time("sim.camera");
        images = sim_->renderCameras();
      }
      for (const auto& im : images) camera_w_->write(im);
    }
    if (now >= next_truth_ns_) {
      core::GroundTruth gt;
      {
        auto t = ctx_.stats().time("sim.truth");
        gt = sim_->groundTruth();
      }
      truth_w_->write(gt);
      next_truth_ns_ = now + static_cast<core::TimeNs>(1e9 / truth_rate_hz_) - 1000;
      ctx_.stats().set("sim.collisions", gt.collisions);
      if (gt.collisions > logged_collisions_) {
        const auto& vs = sim_->vehicle().stats();
        log::warn("collision #{} at t={:.2f}s, position ({:.2f}, {:.2f}, {:.2f})", gt.collisions,
                        core::toSec(vs.last_collision_ns), vs.last_collision_w.x(), vs.last_collision_w.y(),
                        vs.last_collision_w.z());
        logged_collisions_ = gt.collisions;
      }
    }
  }

  void publishTick() {
    core::ClockTick tick;
    tick.sim_time_ns = sim_->now();
    tick.step = step_;
    tick.mode = mode_;
    tick.rate = rate_;
    if (coordinator_) tick.released = coordinator_->released(ctx_.participant().topicSeqs());
    clock_w_->write(tick);
  }

  void waitQuiescent(std::uint64_t min_step, const char* phase) {
    auto t = ctx_.stats().time("sim.lockstep_wait");
    const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<int>(step_timeout_s_ * 1000));
    std::string why;
    while (!ctx_.stopRequested()) {
      if (coordinator_->quiescent(min_step, ctx_.participant().topicSeqs(), &why)) return;
      if (Clock::now() >= deadline) break;
      ctx_.executor().spinOnce(DDS_MSECS(2));
    }
    if (ctx_.stopRequested()) return;
    ctx_.stats().add("sim.lockstep_timeouts");
    log::warn("lockstep step {} ({} phase): no quiescence after {} s, waiting for {}; dropping laggards", step_, phase,
                    step_timeout_s_, why);
    dropLaggards(min_step);
  }

  void dropLaggards(std::uint64_t min_step) {
    // A participant that blocks is dropped; it rejoins with its next ack (e.g. restarted).
    for (const auto& p : coordinator_->laggards(min_step, ctx_.participant().topicSeqs())) {
      log::warn("lockstep: dropping participant {} until it acks again", p);
      coordinator_->drop(p);
    }
  }

  node::Context& ctx_;
  SimulatorConfig cfg_;
  std::unique_ptr<Simulator> sim_;
  bool camera_enabled_ = true;
  core::ClockMode mode_ = core::ClockMode::kRealTime;
  double rate_ = 1.0, step_s_ = 0.02, odom_rate_hz_ = 50.0, truth_rate_hz_ = 1.0, max_sim_time_s_ = 0.0;
  std::vector<std::string> participants_;
  double step_timeout_s_ = 10.0, join_timeout_s_ = 30.0, settle_s_ = 1.0;
  std::unique_ptr<node::LockstepCoordinator> coordinator_;
  bool joined_ = false;
  Clock::time_point join_started_{};
  Clock::time_point wall_start_{};
  std::uint64_t step_ = 0;
  core::TimeNs next_odom_ns_ = 0, next_truth_ns_ = 0;
  std::uint32_t logged_collisions_ = 0;
  dds::Writer<msg::topics::SimClock>* clock_w_ = nullptr;
  dds::Writer<msg::topics::Odom>* odom_w_ = nullptr;
  dds::Writer<msg::topics::LidarPoints>* lidar_w_ = nullptr;
  dds::Writer<msg::topics::CameraImages>* camera_w_ = nullptr;
  dds::Writer<msg::topics::SimTruth>* truth_w_ = nullptr;
  log::RateLimiter limiter_;
};

}  // namespace
}  // namespace slider::sim

int main(int argc, char** argv) { return slider::node::run<slider::sim::SimNode>(argc, argv, "sim"); }
