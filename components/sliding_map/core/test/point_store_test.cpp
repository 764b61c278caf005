#include "slider/sliding_map/point_store.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

namespace slider::sliding_map {
namespace {

std::vector<float> sortedDistances(const std::vector<Vec3f>& pts, const Vec3f& q) {
  std::vector<float> d;
  for (const auto& p : pts) d.push_back((p - q).norm());
  std::sort(d.begin(), d.end());
  return d;
}

class PointStoreTest : public ::testing::TestWithParam<PointStoreBackend> {};

TEST_P(PointStoreTest, RadiusAndKnnEqualBruteForceThroughInsertsAndDeletes) {
  PointStoreConfig cfg;
  cfg.backend = GetParam();
  cfg.compact_min_deleted = 500;  // compaction happens during the test
  LocalPointStore store(cfg);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  std::vector<Vec3f> truth;  // what must be stored
  core::Vec3 centre = core::Vec3::Zero();
  for (int round = 0; round < 12; ++round) {
    std::vector<Vec3f> batch;
    for (int i = 0; i < 800; ++i) batch.emplace_back(u(rng) + static_cast<float>(centre.x()), u(rng), u(rng) * 0.3f);
    const std::size_t added = store.insert(batch);
    EXPECT_GT(added, 700U);
    centre.x() += 1.5;  // slide: box delete
    Aabb box;
    box.min = centre - core::Vec3(9, 9, 9);
    box.max = centre + core::Vec3(9, 9, 9);
    store.removeOutside(box);
    truth = store.points();
    for (const auto& p : truth) ASSERT_TRUE(box.contains(p.cast<double>()));
    for (int q = 0; q < 30; ++q) {
      const Vec3f qp(u(rng) + static_cast<float>(centre.x()), u(rng), u(rng) * 0.3f);
      const float r = 0.3f + static_cast<float>(q % 5) * 0.4f;
      std::vector<Vec3f> brute;
      for (const auto& p : truth)
        if ((p - qp).norm() <= r) brute.push_back(p);
      const auto got = store.radiusSearch(qp, r);
      ASSERT_EQ(got.size(), brute.size());
      EXPECT_EQ(sortedDistances(got, qp), sortedDistances(brute, qp));
      const std::size_t k = 1 + static_cast<std::size_t>(q % 10);
      const auto knn = store.nearestK(qp, k);
      ASSERT_EQ(knn.size(), std::min(k, truth.size()));
      auto all = sortedDistances(truth, qp);
      all.resize(knn.size());
      const auto kd = sortedDistances(knn, qp);
      for (std::size_t j = 0; j < kd.size(); ++j) EXPECT_FLOAT_EQ(kd[j], all[j]);
      for (std::size_t j = 1; j < knn.size(); ++j) EXPECT_LE((knn[j - 1] - qp).norm(), (knn[j] - qp).norm());
    }
  }
  EXPECT_GT(store.size(), 1000U);
  EXPECT_GT(store.memoryBytes().total(), store.size() * sizeof(Vec3f));
}

TEST_P(PointStoreTest, DownsamplesAndSkipsNonFinite) {
  PointStoreConfig cfg;
  cfg.backend = GetParam();
  cfg.leaf_m = 0.1;
  LocalPointStore store(cfg);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(store.insert({Vec3f(0.01f, 0.01f, 0.01f), Vec3f(0.09f, 0.02f, 0.05f), Vec3f(-0.01f, 0.01f, 0.01f),
                          Vec3f(nan, 0, 0), Vec3f(0, std::numeric_limits<float>::infinity(), 0)}),
            2U);
  EXPECT_EQ(store.size(), 2U);
  EXPECT_EQ(store.insert({Vec3f(0.05f, 0.05f, 0.05f)}), 0U);  // voxel taken
  Aabb box;
  box.min = core::Vec3(-1, -1, -1);
  box.max = core::Vec3(0, 1, 1);
  EXPECT_EQ(store.removeInside(box), 1U);
  EXPECT_EQ(store.insert({Vec3f(-0.05f, 0.05f, 0.05f)}), 1U);  // voxel free again
  EXPECT_TRUE(store.radiusSearch(Vec3f(nan, 0, 0), 1.0f).empty());
  EXPECT_TRUE(store.nearestK(Vec3f(0, 0, 0), 0).empty());
  EXPECT_EQ(store.nearestK(Vec3f(0, 0, 0), 10).size(), 2U);
  store.clear();
  EXPECT_EQ(store.size(), 0U);
  EXPECT_TRUE(store.nearestK(Vec3f(0, 0, 0), 3).empty());
  PointStoreConfig bad;
  bad.leaf_m = -1;
  EXPECT_THROW(LocalPointStore{bad}, std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Backends, PointStoreTest,
                         ::testing::Values(PointStoreBackend::kNanoflann, PointStoreBackend::kBruteForce));

}  // namespace
}  // namespace slider::sliding_map
