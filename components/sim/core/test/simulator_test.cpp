#include <gtest/gtest.h>

#include "slider/sim/simulator.h"
#include "test_worlds.h"

using namespace slider::sim;
using slider::core::fromSec;
using slider::core::PolyPiece;
using slider::core::Pose;
using slider::core::Trajectory;

namespace {

SimulatorConfig smallConfig() {
  SimulatorConfig c;
  c.world.kind = "forest";
  c.camera.width = 160;   // small faces keep the test fast
  c.camera.height = 270;
  return c;
}

}  // namespace

TEST(Observation, GeometricTargetModel) {
  World w = test::boxWorld(20, 20, 4);
  w.grid.fillBox(Vec3(10.0, 0, 0), Vec3(10.4, 20, 4));
  const ObservationConfig cfg;
  const Vec3 p(9.99, 10, 2), n(-1, 0, 0);
  auto cam = [](Vec3 c) { return Pose::fromYaw(c, 0.3); };
  EXPECT_TRUE(targetVisible(w.grid, cfg, cam(Vec3(6, 10, 2)), p, n));          // 4 m, head on
  EXPECT_FALSE(targetVisible(w.grid, cfg, cam(Vec3(4.5, 10, 2)), p, n));       // 5.5 m > r_good
  EXPECT_FALSE(targetVisible(w.grid, cfg, cam(Vec3(9.5, 7, 2)), p, n));        // 80 deg oblique
  EXPECT_TRUE(targetVisible(w.grid, cfg, cam(Vec3(8.0, 8.5, 2)), p, n));       // ~37 deg
  EXPECT_FALSE(targetVisible(w.grid, cfg, cam(Vec3(8.5, 10, 3.8)), p, n));     // elevation -50.2 deg
  EXPECT_FALSE(targetVisible(w.grid, cfg, cam(Vec3(12, 10, 2)), p, n));        // behind the wall
  w.grid.fillBox(Vec3(8, 9.5, 0), Vec3(8.3, 10.5, 4));
  EXPECT_FALSE(targetVisible(w.grid, cfg, cam(Vec3(6, 10, 2)), p, n));         // occluded
}

TEST(Observation, CoverageGrowsIncrementallyAndSaturates) {
  World w = test::boxWorld(20, 20, 4);
  w.grid.fillBox(Vec3(10.0, 5, 0), Vec3(10.4, 15, 3));
  CoverageTracker cov(w, ObservationConfig{});
  // Surface voxels: the wall block without the ground layer (it is not in the flight band).
  EXPECT_GT(cov.surfaceVoxels(), 2000u);
  EXPECT_DOUBLE_EQ(cov.coverage(), 0.0);
  const std::size_t a = cov.observe(w.grid, Pose::fromYaw(Vec3(7, 10, 1.5), 0));
  EXPECT_GT(a, 100u);
  const double c1 = cov.coverage();
  EXPECT_EQ(cov.observe(w.grid, Pose::fromYaw(Vec3(7, 10, 1.5), 0)), 0u);  // nothing new
  cov.observe(w.grid, Pose::fromYaw(Vec3(7, 6, 1.5), 0));
  EXPECT_GT(cov.coverage(), c1);
  // Far away: nothing.
  EXPECT_EQ(cov.observe(w.grid, Pose::fromYaw(Vec3(1, 1, 1.5), 0)), 0u);
  // Seen voxels face the camera side: the back face (x = 10.35) stays unseen.
  for (std::size_t i = 0; i < cov.surfaceVoxels(); ++i)
    if (cov.seen(i)) {
      EXPECT_LT(cov.voxelCenter(i).x(), 10.1);
    }
  ObservationConfig bad;
  bad.r_camera_m = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Simulator, DeterministicGivenSeed) {
  const SimulatorConfig cfg = smallConfig();
  Simulator a(cfg), b(cfg);
  EXPECT_TRUE(a.world() == b.world());
  EXPECT_EQ(a.targets(), b.targets());
  ASSERT_EQ(a.targets().size(), 16u);
  Trajectory tr;
  PolyPiece pc;
  pc.duration_s = 3.0;
  pc.coeffs.col(0) = a.world().start_pose_w.position;
  pc.coeffs.col(1) = Vec3(1.0, 0, 0);
  tr.pieces.push_back(pc);
  ASSERT_TRUE(a.setTrajectory(tr));
  ASSERT_TRUE(b.setTrajectory(tr));
  for (int k = 0; k < 20; ++k) {
    a.step(0.05);
    b.step(0.05);
    EXPECT_EQ(a.odometry(), b.odometry());
    if (a.lidarDue() && b.lidarDue()) {
      EXPECT_EQ(a.scanLidar(), b.scanLidar());
    }
  }
  EXPECT_EQ(a.now(), fromSec(1.0));
  EXPECT_TRUE(a.odometry().pose_w.position.isApprox(a.world().start_pose_w.position + Vec3(1.0, 0, 0), 1e-9));
  EXPECT_EQ(a.renderCameras(), b.renderCameras());
  EXPECT_EQ(a.groundTruth().targets, b.groundTruth().targets);
  EXPECT_DOUBLE_EQ(a.groundTruth().coverage, b.groundTruth().coverage);
  EXPECT_GT(a.groundTruth().coverage, 0.0);
  // Another seed: other world.
  SimulatorConfig other = cfg;
  other.world.seed = 2;
  Simulator c(other);
  EXPECT_FALSE(a.world() == c.world());
}

TEST(Simulator, GroundTruthSeesATargetWhenFlownTo) {
  World w = test::boxWorld(20, 20, 4);
  w.grid.fillBox(Vec3(10.0, 0, 0), Vec3(10.4, 20, 4));
  const std::vector<Target> targets = {{3, Vec3(9.99, 10, 2), Vec3(-1, 0, 0)}};
  SimulatorConfig cfg = smallConfig();
  w.start_pose_w = Pose::fromYaw(Vec3(2, 10, 2), 0.0);
  Simulator sim(cfg, w, targets);
  EXPECT_FALSE(sim.groundTruth().targets.at(0).seen);  // 8 m away
  Trajectory tr;
  PolyPiece pc;
  pc.duration_s = 4.0;
  pc.coeffs.col(0) = Vec3(2, 10, 2);
  pc.coeffs.col(1) = Vec3(1.0, 0, 0);
  tr.pieces.push_back(pc);
  ASSERT_TRUE(sim.setTrajectory(tr));
  for (int k = 0; k < 50; ++k) sim.step(0.1);
  const auto gt = sim.groundTruth();
  ASSERT_EQ(gt.targets.size(), 1u);
  EXPECT_TRUE(gt.targets[0].seen);
  // Seen when the distance first drops to <= 5 m: x >= 4.99 at t ~ 3.0 s (checked every 0.1 s).
  EXPECT_NEAR(slider::core::toSec(gt.targets[0].seen_ns), 3.0, 0.11);
  EXPECT_EQ(gt.collisions, 0u);
  EXPECT_NEAR(gt.distance_m, 4.0, 1e-9);
  EXPECT_GT(gt.coverage, 0.0);
  EXPECT_THROW(sim.step(0.0), std::invalid_argument);
  EXPECT_THROW(sim.step(NAN), std::invalid_argument);
  // Sensors at the current time.
  const auto scan = sim.scanLidar();
  EXPECT_EQ(scan.stamp_ns, sim.now());
  EXPECT_GT(scan.size(), 1000u);
  const auto imgs = sim.renderCameras();
  ASSERT_EQ(imgs.size(), 4u);
  EXPECT_EQ(imgs[0].stamp_ns, sim.now());
}

TEST(Simulator, ConfigValidation) {
  SimulatorConfig c = smallConfig();
  c.coverage_period_s = 0;
  EXPECT_THROW(Simulator{c}, std::invalid_argument);
  c = smallConfig();
  c.lidar.max_range_m = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}
