#include <gtest/gtest.h>

#include <cmath>

#include "slider/sim/lidar.h"
#include "test_worlds.h"

using namespace slider::sim;
using slider::core::Pose;

namespace {

double distToOccupied(const VoxelWorld& g, const Vec3& p) {
  const Vec3i c = g.index(p);
  double best = 1e9;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Vec3i v = c + Vec3i(dx, dy, dz);
        if (!g.isOccupied(v.x(), v.y(), v.z())) continue;
        const Vec3 lo = g.bounds().min + v.cast<double>() * g.resolution();
        const Vec3 q = p.cwiseMax(lo).cwiseMin(lo + Vec3::Constant(g.resolution()));
        best = std::min(best, (q - p).norm());
      }
  return best;
}

void checkScan(const World& w, const Pose& pose) {
  LidarConfig cfg;
  cfg.range_noise_std_m = 0.0;
  cfg.extrinsic_b.position = Vec3(0.05, 0, 0.1);
  const Lidar lidar(cfg);
  LidarScanStats stats;
  const auto scan = lidar.scan(w.grid, pose, 123, 4, &stats);
  EXPECT_EQ(stats.rays, 20000u);
  EXPECT_EQ(stats.returns, scan.size());
  ASSERT_GT(scan.size(), 2000u) << w.name;
  EXPECT_EQ(scan.stamp_ns, 123);
  EXPECT_FLOAT_EQ(scan.max_range_m, 13.0f);
  const Pose s = scan.sensor_pose_w;
  EXPECT_TRUE(s.position.isApprox(pose.transform(cfg.extrinsic_b.position)));
  std::size_t off_surface = 0, out_fov = 0, out_range = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Vec3 p = scan.point(i).cast<double>();
    if (distToOccupied(w.grid, p) > 0.5 * w.grid.resolution()) ++off_surface;
    const Vec3 d = s.orientation.conjugate() * (p - s.position);
    const double el = std::asin(d.z() / d.norm()) * 180.0 / M_PI;
    if (el < -7.0 - 1e-3 || el > 52.0 + 1e-3) ++out_fov;
    if (d.norm() > 13.0 + 1e-4 || d.norm() < 0.1 - 1e-4) ++out_range;
  }
  EXPECT_EQ(off_surface, 0u) << w.name;
  EXPECT_EQ(out_fov, 0u) << w.name;
  EXPECT_EQ(out_range, 0u) << w.name;
}

}  // namespace

TEST(Lidar, PointsOnSurfacesInFovAndRange) {
  checkScan(test::forest(), test::forest().start_pose_w);
  checkScan(test::garage(), Pose::fromYaw(test::garage().start_pose_w.position, 0.7));
  checkScan(test::campus(), Pose::fromYaw(test::campus().start_pose_w.position, -2.0));
}

TEST(Lidar, FovSamplingCoversTheBand) {
  const Lidar lidar{LidarConfig{}};
  double el_min = 90, el_max = -90;
  int quadrant[4] = {0, 0, 0, 0};
  for (std::uint64_t k = 0; k < 20000; ++k) {
    const Vec3 d = lidar.direction(k);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    const double el = std::asin(d.z()) * 180.0 / M_PI;
    el_min = std::min(el_min, el);
    el_max = std::max(el_max, el);
    const double az = std::atan2(d.y(), d.x());
    ++quadrant[std::clamp(static_cast<int>((az + M_PI) / (M_PI / 2)), 0, 3)];
  }
  EXPECT_LT(el_min, -6.5);
  EXPECT_GT(el_max, 51.5);
  for (int q : quadrant) EXPECT_NEAR(q, 5000, 250);
}

TEST(Lidar, NonRepetitiveDeterministicThreadIndependent) {
  const World& w = test::forest();
  LidarConfig cfg;
  const Lidar a(cfg);
  cfg.threads = 2;
  const Lidar b(cfg);
  const Pose p = w.start_pose_w;
  const auto s0 = a.scan(w.grid, p, 0, 0), s0b = a.scan(w.grid, p, 0, 0), s0t = b.scan(w.grid, p, 0, 0);
  const auto s1 = a.scan(w.grid, p, 100'000'000, 1);
  EXPECT_EQ(s0, s0b);
  EXPECT_EQ(s0.xyz_w, s0t.xyz_w);
  EXPECT_NE(s0.xyz_w, s1.xyz_w);
  // The ray directions themselves differ between consecutive scans.
  int same = 0;
  for (std::uint64_t k = 0; k < 1000; ++k) same += a.direction(k).isApprox(a.direction(k + 20000), 1e-6);
  EXPECT_EQ(same, 0);
}

TEST(Lidar, MaxRangeAndNoise) {
  World w = test::boxWorld(40, 40, 40);
  w.grid.fillBox(Vec3(0, 0, 0), Vec3(40, 40, 40), false);
  w.grid.fillBox(Vec3(30, 0, 0), Vec3(31, 40, 40));  // wall 20 m away from x = 10
  LidarConfig cfg;
  cfg.range_noise_std_m = 0.0;
  const Pose p = Pose::fromYaw(Vec3(10, 20, 20), 0.0);
  EXPECT_EQ(Lidar(cfg).scan(w.grid, p, 0, 0).size(), 0u) << "returns beyond max range";
  cfg.max_range_m = 60.0;
  const auto exact = Lidar(cfg).scan(w.grid, p, 0, 0);
  ASSERT_GT(exact.size(), 500u);
  for (std::size_t i = 0; i < exact.size(); ++i) EXPECT_NEAR(exact.point(i).x(), 30.0f, 1e-3);
  cfg.range_noise_std_m = 0.05;
  const auto noisy = Lidar(cfg).scan(w.grid, p, 0, 0);
  ASSERT_EQ(noisy.size(), exact.size());
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    const double e = (noisy.point(i) - exact.point(i)).cast<double>().norm() *
                     ((noisy.point(i).x() > exact.point(i).x()) ? 1.0 : -1.0);
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(noisy.size());
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, 0.05, 0.01);
  EXPECT_NEAR(sum / n, 0.0, 0.01);
}

TEST(Lidar, ConfigValidation) {
  LidarConfig c;
  c.points_per_scan = 0;
  EXPECT_THROW(Lidar{c}, std::invalid_argument);
  c = LidarConfig{};
  c.fov_min_deg = 60;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = LidarConfig{};
  c.max_range_m = -1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = LidarConfig{};
  c.range_noise_std_m = NAN;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}
