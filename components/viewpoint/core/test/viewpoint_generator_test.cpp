#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "dense_test_grid.h"
#include "fc_fixtures.h"
#include "slider/viewpoint/viewpoint_generator.h"

namespace slider::viewpoint {
namespace {

using core::Vec3;
using testing::DenseTestGrid;
using testing::wallPatch;

TEST(ViewpointConfig, DefaultsValidateAndBadFieldsAreNamed) {
  ViewpointConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  auto expectBad = [](ViewpointConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ViewpointConfig c = cfg;
  c.camera_range_m = -1;
  expectBad(c, "camera_range_m");
  c = cfg;
  c.distances_m = {2.0, 7.0};
  expectBad(c, "distances_m");
  c = cfg;
  c.fov_min_deg = 60;
  expectBad(c, "fov_min_deg");
  c = cfg;
  c.r_vc_m = std::numeric_limits<double>::quiet_NaN();
  expectBad(c, "r_vc_m");
  c = cfg;
  c.viewpoints_per_cluster = 0;
  expectBad(c, "viewpoints_per_cluster");
  c = cfg;
  c.min_height_m = 5.0;
  expectBad(c, "min_height_m");
}

TEST(CheckCluster, RejectsCorruptClusters) {
  core::FrontierCluster good = wallPatch(1, 0, 5.05, 0, 2, 1, 2, -1);
  EXPECT_FALSE(checkCluster(good));
  core::FrontierCluster c = good;
  c.centroid_w.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(checkCluster(c));
  c = good;
  c.voxels_w.clear();
  c.normals_w.clear();
  EXPECT_TRUE(checkCluster(c));
  c = good;
  c.voxels_w.pop_back();
  EXPECT_TRUE(checkCluster(c));
  c = good;
  c.normals_w.resize(3);
  EXPECT_TRUE(checkCluster(c));
  c = good;
  c.voxels_w[4] = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(checkCluster(c));
  c = good;
  c.normal_w = Vec3::Zero();
  EXPECT_TRUE(checkCluster(c));
}

// A wall at x = 5 with pillars in front of it: every viewpoint must be collision-free in the
// inflated map, inside the flight band, within camera range of and with line of sight to at
// least one voxel of its cluster, and face the cluster.
TEST(GenerateViewpoints, NeverInObstaclesAndAlwaysInSight) {
  DenseTestGrid grid(Vec3(-2, -6, 0), Vec3(12, 6, 5), 0.1, 0.3);
  grid.addBox(Vec3(5.0, -6, 0), Vec3(5.2, 6, 5));
  for (double y = -4; y <= 4; y += 1.0) grid.addCylinder(3.0, y, 0.25, 0, 5);  // a row of pillars
  grid.addBox(Vec3(1.5, -1, 0), Vec3(1.7, 1, 5));                                 // a screen
  ViewpointConfig cfg;
  std::size_t total = 0;
  for (std::uint32_t id = 1; id <= 6; ++id) {
    const double y0 = -5.0 + 1.6 * id;
    core::FrontierCluster fc = wallPatch(id, 0, 5.05, y0, y0 + 1.2, 0.8, 2.4, -1);
    GenerationStats st;
    const auto vps = generateViewpoints(fc, cfg, grid, &st);
    ASSERT_FALSE(vps.empty()) << "cluster " << id;
    EXPECT_LE(vps.size(), cfg.viewpoints_per_cluster);
    EXPECT_GT(st.in_collision, 0u) << "the pillars must have blocked some candidates";
    for (std::size_t k = 0; k < vps.size(); ++k) {
      const auto& vp = vps[k];
      ++total;
      EXPECT_EQ(vp.cluster_id, id);
      EXPECT_FALSE(grid.isInflated(vp.position_w)) << vp.position_w.transpose();
      EXPECT_GE(vp.position_w.z(), cfg.min_height_m);
      EXPECT_LE(vp.position_w.z(), cfg.max_height_m);
      EXPECT_LT(vp.position_w.x(), 5.0) << "viewpoint behind the wall";
      bool sees_one = false;
      for (std::size_t i = 0; i < fc.size() && !sees_one; ++i) {
        const Vec3 v(fc.voxels_w[3 * i], fc.voxels_w[3 * i + 1], fc.voxels_w[3 * i + 2]);
        const Vec3 n(fc.normals_w[3 * i], fc.normals_w[3 * i + 1], fc.normals_w[3 * i + 2]);
        sees_one = (v - vp.position_w).norm() <= cfg.camera_range_m && grid.lineFree(vp.position_w, v + 0.1 * n, false);
      }
      EXPECT_TRUE(sees_one) << "viewpoint out of sight of cluster " << id;
      const double want_yaw = std::atan2(fc.centroid_w.y() - vp.position_w.y(), fc.centroid_w.x() - vp.position_w.x());
      EXPECT_NEAR(core::wrapAngle(vp.yaw_rad - want_yaw), 0.0, 1e-9);
      EXPECT_GT(vp.gain, 0u);
      if (k > 0) {
        EXPECT_LE(vp.gain, vps[k - 1].gain) << "not ranked best first";
      }
    }
  }
  EXPECT_GT(total, 6u);
}

TEST(GenerateViewpoints, EnclosedClusterHasNoViewpoint) {
  DenseTestGrid grid(Vec3(-2, -6, 0), Vec3(12, 6, 5), 0.1, 0.3);
  grid.addBox(Vec3(5.0, -6, 0), Vec3(5.2, 6, 5));
  // A slab just in front of the patch hides it from every position the robot can occupy.
  grid.addBox(Vec3(4.6, -6, 0), Vec3(4.9, 6, 5));
  core::FrontierCluster fc = wallPatch(9, 0, 5.05, 0.0, 2.0, 1.0, 2.0, -1);
  ViewpointConfig cfg;
  GenerationStats st;
  const auto vps = generateViewpoints(fc, cfg, grid, &st);
  EXPECT_TRUE(vps.empty());
  EXPECT_GT(st.candidates, 0u);
  EXPECT_EQ(st.in_collision + st.low_gain, st.candidates);
}

TEST(GenerateViewpoints, GainCountsOnlyVisibleFacingVoxelsInRangeAndFov) {
  DenseTestGrid grid(Vec3(-2, -6, 0), Vec3(12, 6, 5), 0.1, 0.3);
  grid.addBox(Vec3(5.0, -6, 0), Vec3(5.2, 6, 5));
  core::FrontierCluster fc = wallPatch(1, 0, 5.05, -0.5, 0.5, 1.0, 2.0, -1);
  ViewpointConfig cfg;
  cfg.max_gain_samples = 100000;  // exact count
  EXPECT_EQ(observableVoxels(fc, Vec3(3.0, 0.0, 1.5), cfg, grid, false), fc.size());
  EXPECT_EQ(observableVoxels(fc, Vec3(-1.0, 0.0, 1.5), cfg, grid, false), 0u) << "beyond r_camera";
  EXPECT_EQ(observableVoxels(fc, Vec3(7.0, 0.0, 1.5), cfg, grid, false), 0u) << "behind the surface";
  EXPECT_EQ(observableVoxels(fc, Vec3(4.8, 0.0, 4.9), cfg, grid, false), 0u) << "outside the vertical FoV";
  grid.addBox(Vec3(3.5, -2, 0), Vec3(3.7, 2, 5));  // an occluder
  EXPECT_EQ(observableVoxels(fc, Vec3(3.0, 0.0, 1.5), cfg, grid, false), 0u) << "occluded";
  EXPECT_EQ(observableVoxels(fc, Vec3(3.0, 0.0, 1.5), cfg, grid, true), fc.size()) << "upper bound ignores occlusion";
}

// stop_below: the exact gain whenever it reaches stop_below, else something under it, found
// with fewer rays; generation uses it against the k-th best and keeps the same viewpoints.
TEST(GenerateViewpoints, RaysStopOnceTheGainCannotReachTheKthBest) {
  DenseTestGrid grid(Vec3(-2, -6, 0), Vec3(12, 6, 5), 0.1, 0.3);
  grid.addBox(Vec3(5.0, -6, 0), Vec3(5.2, 6, 5));
  core::FrontierCluster fc = wallPatch(1, 0, 5.05, -1.0, 1.0, 1.0, 2.0, -1);
  grid.addBox(Vec3(3.5, 0.0, 0), Vec3(3.7, 2, 5));  // hides the patch's y > 0 half from x = 3
  ViewpointConfig cfg;
  cfg.max_gain_samples = 100000;
  const Vec3 p(3.0, 0.0, 1.5);
  std::size_t full_checks = 0;
  const std::uint32_t g = observableVoxels(fc, p, cfg, grid, false, &full_checks);
  ASSERT_GT(g, 0u);
  ASSERT_LT(g, fc.size());
  std::size_t checks = 0;
  EXPECT_EQ(observableVoxels(fc, p, cfg, grid, false, &checks, g), g) << "reaches stop_below: exact";
  EXPECT_EQ(checks, full_checks);
  checks = 0;
  EXPECT_LT(observableVoxels(fc, p, cfg, grid, false, &checks, g + 1), g + 1);
  EXPECT_LE(checks, full_checks);
  checks = 0;
  EXPECT_LT(observableVoxels(fc, p, cfg, grid, false, &checks, static_cast<std::uint32_t>(fc.size())), fc.size());
  EXPECT_LT(checks, full_checks) << "stops at the first hidden voxel";

  // Generation among seeded thin pillars in front of the wall: some candidates with a high
  // bound see little, the rays stop for them; the viewpoints still hold their exact gains.
  cfg.max_gain_samples = 32;
  std::size_t outranked = 0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(1.0, 4.6), uy(-4.0, 4.0);
  for (int scene = 0; scene < 10; ++scene) {
    DenseTestGrid pillars(Vec3(-2, -6, 0), Vec3(12, 6, 5), 0.1, 0.3);
    pillars.addBox(Vec3(5.0, -6, 0), Vec3(5.2, 6, 5));
    for (int k = 0; k < 12; ++k) {
      const double x = ux(rng), y = uy(rng);
      pillars.addBox(Vec3(x, y, 0), Vec3(x + 0.1, y + 0.1, 5));
    }
    GenerationStats st;
    const auto vps = generateViewpoints(fc, cfg, pillars, &st);
    outranked += st.outranked;
    // Reference: every candidate kept (more slots than the template has), best first.
    ViewpointConfig all = cfg;
    all.viewpoints_per_cluster = 64;
    const auto every = generateViewpoints(fc, all, pillars);
    ASSERT_EQ(vps.size(), std::min(every.size(), cfg.viewpoints_per_cluster)) << "scene " << scene;
    for (std::size_t i = 0; i < vps.size(); ++i) {
      EXPECT_EQ(vps[i].position_w, every[i].position_w) << "scene " << scene << " viewpoint " << i;
      EXPECT_EQ(vps[i].gain, every[i].gain) << "scene " << scene << " viewpoint " << i;
    }
    for (std::size_t i = 0; i < vps.size(); ++i) {
      EXPECT_EQ(vps[i].gain, observableVoxels(fc, vps[i].position_w, cfg, pillars, false)) << "scene " << scene;
      if (i > 0) {
        EXPECT_GE(vps[i - 1].gain, vps[i].gain) << "scene " << scene;
      }
    }
  }
  EXPECT_GT(outranked, 0u);
}
}  // namespace
}  // namespace slider::viewpoint
