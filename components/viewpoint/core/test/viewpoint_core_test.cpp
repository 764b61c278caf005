#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "dense_test_grid.h"
#include "fc_fixtures.h"
#include "slider/viewpoint/viewpoint_core.h"

namespace slider::viewpoint {
namespace {

using core::Vec3;
using testing::DenseTestGrid;
using testing::partitionOf;
using testing::wallPatch;

// A street of walls: walls along y at x = 0 and x = 12 (60 m long) with pillars between, and
// frontier patches on both inner faces every 2.5 m.
struct Street {
  DenseTestGrid grid{Vec3(-3, -5, 0), Vec3(15, 65, 5), 0.1, 0.3};
  std::vector<core::FrontierCluster> fcs;
  Street() {
    grid.addBox(Vec3(-0.2, -5, 0), Vec3(0.0, 65, 5));
    grid.addBox(Vec3(12.0, -5, 0), Vec3(12.2, 65, 5));
    for (double y = 5; y < 60; y += 10) grid.addBox(Vec3(5.5, y, 0), Vec3(6.5, y + 1, 5));  // pillars
    std::uint32_t id = 1;
    for (double y = 0; y < 58; y += 2.5) {
      fcs.push_back(wallPatch(id++, 0, -0.05, y, y + 1.6, 1.0, 2.0, +1));
      fcs.push_back(wallPatch(id++, 0, 12.05, y + 1.0, y + 2.6, 1.0, 2.0, -1));
    }
  }
  core::FrontierClusterDelta batch(std::size_t from, std::size_t to, std::uint64_t version) const {
    core::FrontierClusterDelta d;
    d.version = version;
    for (std::size_t i = from; i < std::min(to, fcs.size()); ++i) d.changed.push_back(fcs[i]);
    return d;
  }
};

void expectVcInvariants(const core::ViewpointClusterSet& set, const DenseTestGrid& grid, const ViewpointConfig& cfg) {
  std::set<std::uint32_t> seen;
  for (const auto& vc : set.clusters) {
    ASSERT_EQ(vc.frontier_ids.size(), vc.viewpoints.size());
    ASSERT_FALSE(vc.frontier_ids.empty());
    for (std::size_t i = 0; i < vc.viewpoints.size(); ++i) {
      EXPECT_TRUE(seen.insert(vc.frontier_ids[i]).second) << "FC " << vc.frontier_ids[i] << " in two VCs";
      EXPECT_EQ(vc.viewpoints[i].cluster_id, vc.frontier_ids[i]);
      EXPECT_LE((vc.viewpoints[i].position_w - vc.center_w).norm(), cfg.r_vc_m + 1e-9);
      EXPECT_FALSE(grid.isInflated(vc.viewpoints[i].position_w));
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_TRUE(grid.lineFree(vc.viewpoints[i].position_w, vc.viewpoints[j].position_w, false))
            << "VC " << vc.id << " members not mutually visible";
    }
  }
}

TEST(ViewpointCore, RejectsBadConfig) {
  ViewpointConfig cfg;
  cfg.r_nbr_m = -1;
  EXPECT_THROW(ViewpointCore{cfg}, std::invalid_argument);
}

// "Same" = the same partition of FC ids into VCs (VC ids and order are free). On a static scene
// whose FCs arrive in batches while the robot stays away from them (so only the robot VC is
// reset), IVC must give exactly the partition of a full re-clustering after every batch, and the
// same partition as one delta holding everything.
TEST(ViewpointCore, IncrementalEqualsFullReclusteringOnStaticScene) {
  Street s;
  ViewpointConfig ivc_cfg;
  ViewpointConfig re_cfg;
  re_cfg.mode = ClusteringMode::kRecluster;
  ViewpointCore ivc(ivc_cfg), re(re_cfg), once(ivc_cfg);
  const Vec3 robot(6.0, -40.0, 1.5);  // in neither the window nor r_nbr + r_vc of any VC
  const std::size_t batch = 9;
  std::uint64_t version = 0;
  for (std::size_t i = 0; i < s.fcs.size(); i += batch) {
    const auto d = s.batch(i, i + batch, ++version);
    const auto si = ivc.update(d, robot, s.grid);
    const auto sr = re.update(d, robot, s.grid);
    const auto pi = partitionOf(ivc.clusterSet(0)), pr = partitionOf(re.clusterSet(0));
    EXPECT_EQ(pi, pr) << "after batch " << i / batch;
    if (i > 0) {
      EXPECT_EQ(si.vcs_reset, 1u) << "only the robot VC may be reset";
      EXPECT_LT(si.clusters_evaluated, sr.clusters_evaluated);
      EXPECT_LT(si.cost_evaluations, sr.cost_evaluations);
    }
  }
  once.update(s.batch(0, s.fcs.size(), 1), robot, s.grid);
  EXPECT_EQ(partitionOf(once.clusterSet(0)), partitionOf(ivc.clusterSet(0)));
  const auto set = ivc.clusterSet(0);
  EXPECT_GT(set.clusters.size(), 3u);
  EXPECT_LT(set.clusters.size(), s.fcs.size()) << "clustering must group something";
  std::size_t held = 0;
  for (const auto& vc : set.clusters) held += vc.frontier_ids.size();
  EXPECT_EQ(held + ivc.unreachableClusters().size(), s.fcs.size());
  expectVcInvariants(set, s.grid, ivc_cfg);
}

// The viewpoints of an update's clusters are generated on cfg.threads threads; the VC set and
// the counters are the same with any count, in both clustering modes, batch after batch.
TEST(ViewpointCore, ThreadsGiveTheSameClusterSet) {
  Street s;
  for (const ClusteringMode mode : {ClusteringMode::kIncremental, ClusteringMode::kRecluster}) {
    ViewpointConfig one;
    one.mode = mode;
    ViewpointConfig three = one;
    three.threads = 3;
    ViewpointCore a(one), b(three);
    std::uint64_t version = 0;
    for (std::size_t i = 0; i < s.fcs.size(); i += 7) {
      const auto d = s.batch(i, i + 7, ++version);
      const Vec3 robot(6.0, static_cast<double>(i), 1.5);  // moves along the street: VCs near it are reset
      const auto sa = a.update(d, robot, s.grid);
      const auto sb = b.update(d, robot, s.grid);
      ASSERT_EQ(a.clusterSet(0), b.clusterSet(0)) << "batch " << i / 7;
      EXPECT_EQ(sa.clusters_evaluated, sb.clusters_evaluated);
      EXPECT_EQ(sa.viewpoints_generated, sb.viewpoints_generated);
      EXPECT_EQ(sa.generation.visibility_checks, sb.generation.visibility_checks);
      EXPECT_EQ(sa.generation.candidates, sb.generation.candidates);
    }
    EXPECT_GT(a.clusterSet(0).clusters.size(), 3u);
  }
  // A map query that throws on a worker thread reaches the caller, as with one thread.
  struct Throwing final : core::OccupancyQuery {
    const DenseTestGrid& g;
    explicit Throwing(const DenseTestGrid& grid) : g(grid) {}
    double resolution() const override { return g.resolution(); }
    bool inWindow(const Vec3& p) const override { return g.inWindow(p); }
    bool isOccupied(const Vec3& p) const override { return g.isOccupied(p); }
    bool isInflated(const Vec3& p) const override { return g.isInflated(p); }
    bool lineFree(const Vec3& a, const Vec3& b, bool inflated) const override {
      if (a.x() > 6.0) throw std::runtime_error("map gone");  // viewpoints of the east wall's clusters only
      return g.lineFree(a, b, inflated);
    }
    core::Aabb windowBounds() const override { return g.windowBounds(); }
  } throwing(s.grid);
  ViewpointConfig three;
  three.threads = 3;
  ViewpointCore c(three);
  EXPECT_THROW(c.update(s.batch(0, 12, 1), Vec3(6.0, -40.0, 1.5), throwing), std::runtime_error);
  ViewpointConfig bad;
  bad.threads = 0;
  EXPECT_THROW(ViewpointCore{bad}, std::invalid_argument);
}

TEST(ViewpointCore, ResetsClustersNearTheRobotAndSeedsTheRobotCluster) {
  Street s;
  ViewpointConfig cfg;
  ViewpointCore core(cfg);
  core.update(s.batch(0, s.fcs.size(), 1), Vec3(6, -40, 1.5), s.grid);
  const auto before = core.clusterSet(0);
  std::map<std::set<std::uint32_t>, std::uint32_t> id_of;
  for (const auto& vc : before.clusters) id_of[{vc.frontier_ids.begin(), vc.frontier_ids.end()}] = vc.id;
  const Vec3 robot(6.0, 30.0, 1.5);
  const auto st = core.update(core::FrontierClusterDelta{}, robot, s.grid);
  EXPECT_GT(st.vcs_reset_near_robot, 0u);
  const auto after = core.clusterSet(0);
  ASSERT_TRUE(core.robotClusterId());
  bool robot_vc_holds_fc = false;
  for (const auto& vc : after.clusters) {
    const bool near_before = [&] {
      for (const auto& b : before.clusters)
        if (b.id == vc.id) return (b.center_w - robot).norm() <= cfg.r_nbr_m;
      return false;
    }();
    EXPECT_FALSE(near_before) << "VC " << vc.id << " near the robot survived the reset";
    if (vc.id == *core.robotClusterId()) {
      robot_vc_holds_fc = true;
      EXPECT_EQ(vc.center_w, robot);
    }
  }
  EXPECT_TRUE(robot_vc_holds_fc) << "the robot VC should have taken the nearby viewpoints";
  // VCs far from the robot keep their id and content.
  std::size_t kept = 0;
  for (const auto& vc : before.clusters) {
    if ((vc.center_w - robot).norm() <= cfg.r_nbr_m) continue;
    bool found = false;
    for (const auto& a : after.clusters)
      if (a.id == vc.id) {
        found = true;
        EXPECT_TRUE(std::set<std::uint32_t>(vc.frontier_ids.begin(), vc.frontier_ids.end()) ==
                    std::set<std::uint32_t>(a.frontier_ids.begin(), a.frontier_ids.end()) ||
                    a.frontier_ids.size() > vc.frontier_ids.size());
      }
    EXPECT_TRUE(found) << "far VC " << vc.id << " was reset";
    kept += found;
  }
  EXPECT_GT(kept, 0u);
  expectVcInvariants(after, s.grid, cfg);
  // Every live FC with a viewpoint is still in exactly one VC.
  std::size_t held = 0;
  for (const auto& vc : after.clusters) held += vc.frontier_ids.size();
  EXPECT_EQ(held + core.unreachableClusters().size(), s.fcs.size());
}

TEST(ViewpointCore, ChangedAndRemovedClustersResetTheirVc) {
  Street s;
  ViewpointCore core{ViewpointConfig{}};
  const Vec3 robot(6, -40, 1.5);
  core.update(s.batch(0, s.fcs.size(), 1), robot, s.grid);
  const auto before = core.clusterSet(0);
  // Pick a VC with at least two FCs; change one FC and remove another one elsewhere.
  const core::ViewpointCluster* target = nullptr;
  for (const auto& vc : before.clusters)
    if (vc.frontier_ids.size() >= 2) target = &vc;
  ASSERT_NE(target, nullptr);
  const std::uint32_t changed_id = target->frontier_ids[0];
  const std::uint32_t removed_id = before.clusters.front().frontier_ids.back();
  core::FrontierClusterDelta d;
  d.version = 2;
  core::FrontierCluster fc = s.fcs[changed_id - 1];
  fc.voxels_w.resize(fc.voxels_w.size() / 2 / 3 * 3);  // half the voxels observed
  fc.normals_w.resize(fc.voxels_w.size());
  d.changed.push_back(fc);
  d.removed.push_back(removed_id);
  const auto st = core.update(d, robot, s.grid);
  EXPECT_EQ(st.clusters_changed, 1u);
  EXPECT_EQ(st.clusters_removed, 1u);
  EXPECT_EQ(st.clusters_evaluated, 1u) << "only the changed FC gets new viewpoints";
  const auto after = core.clusterSet(0);
  EXPECT_EQ(after.frontier_version, 2u);
  bool changed_held = false;
  for (const auto& vc : after.clusters) {
    EXPECT_NE(vc.id, target->id) << "VC holding the changed FC was not reset";
    EXPECT_NE(vc.id, before.clusters.front().id) << "VC holding the removed FC was not reset";
    for (std::uint32_t id : vc.frontier_ids) {
      EXPECT_NE(id, removed_id);
      changed_held = changed_held || id == changed_id;
    }
  }
  EXPECT_TRUE(changed_held);
  EXPECT_EQ(core.liveClusters(), s.fcs.size() - 1);
}

TEST(ViewpointCore, CorruptInputIsDroppedAndCounted) {
  Street s;
  ViewpointCore core{ViewpointConfig{}};
  core::FrontierClusterDelta d = s.batch(0, 4, 1);
  core::FrontierCluster nan = s.fcs[10];
  nan.centroid_w.y() = std::numeric_limits<double>::quiet_NaN();
  core::FrontierCluster empty = s.fcs[11];
  empty.voxels_w.clear();
  empty.normals_w.clear();
  core::FrontierCluster bad_sizes = s.fcs[12];
  bad_sizes.normals_w.pop_back();
  d.changed.push_back(nan);
  d.changed.push_back(empty);
  d.changed.push_back(bad_sizes);
  d.changed.push_back(s.fcs[0]);  // duplicate id
  d.removed.push_back(999);       // unknown
  const auto st = core.update(d, Vec3(6, -40, 1.5), s.grid);
  EXPECT_EQ(st.dropped_invalid, 3u);
  EXPECT_EQ(st.duplicate_ids, 1u);
  EXPECT_EQ(st.unknown_removed, 1u);
  EXPECT_EQ(st.clusters_added, 4u);
  EXPECT_EQ(core.liveClusters(), 4u);
  // NaN robot position: no crash, no robot VC, nothing reset by distance.
  const auto st2 = core.update(core::FrontierClusterDelta{}, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()), s.grid);
  EXPECT_FALSE(st2.robot_position_valid);
  EXPECT_FALSE(core.robotClusterId());
  EXPECT_EQ(st2.vcs_reset, 1u);  // the previous robot VC
}

TEST(ViewpointCore, UnreachableClusterIsReportedNotDropped) {
  Street s;
  s.grid.addBox(Vec3(0.1, -5.0, 0), Vec3(0.4, 2.2, 5));  // a slab right in front of FC 1
  ViewpointCore core{ViewpointConfig{}};
  const auto st = core.update(s.batch(0, 4, 1), Vec3(6, -40, 1.5), s.grid);
  EXPECT_EQ(st.clusters_without_viewpoint, 1u);
  EXPECT_EQ(st.unreachable_clusters, 1u);
  EXPECT_EQ(core.unreachableClusters(), std::vector<std::uint32_t>{1});
  EXPECT_EQ(core.liveClusters(), 4u);
  for (const auto& vc : core.clusterSet(0).clusters)
    for (std::uint32_t id : vc.frontier_ids) EXPECT_NE(id, 1u);
}

TEST(ViewpointCore, FullStateDeltaDropsOthersAndCostsFollowCallback) {
  Street s;
  int calls = 0;
  ViewpointCore core(ViewpointConfig{}, [&](const Vec3& a, const Vec3& b) {
    ++calls;
    return 2.0 * (a - b).norm();
  });
  core.update(s.batch(0, 20, 1), Vec3(6, -40, 1.5), s.grid);
  core::FrontierClusterDelta full = s.batch(0, 6, 2);
  full.full_state = true;
  const auto st = core.update(full, Vec3(6, -40, 1.5), s.grid);
  EXPECT_EQ(st.clusters_removed, 14u);
  EXPECT_EQ(core.liveClusters(), 6u);
  EXPECT_GT(calls, 0);
  const auto set = core.clusterSet(0);
  ASSERT_GE(set.clusters.size(), 2u);
  const auto& a = set.clusters[0];
  const auto& b = set.clusters[1];
  EXPECT_NEAR(*core.clusterCost(a.id, b.id), 2.0 * (a.center_w - b.center_w).norm(), 1e-3);
  ASSERT_TRUE(core.robotClusterId());
  EXPECT_NEAR(*core.clusterCost(*core.robotClusterId(), a.id), 2.0 * (Vec3(6, -40, 1.5) - a.center_w).norm(), 1e-3);
  EXPECT_FALSE(core.clusterCost(a.id, 123456));
  // A pure robot move far from every VC only recomputes the robot VC's costs.
  const auto st2 = core.update(core::FrontierClusterDelta{}, Vec3(6, -41, 1.5), s.grid);
  EXPECT_EQ(st2.cost_evaluations, 2 * set.clusters.size());
}

}  // namespace
}  // namespace slider::viewpoint
