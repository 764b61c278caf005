#include "slider/frontier/pose_history.h"

#include <algorithm>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wshadow"
#include <nanoflann.hpp>

namespace slider::frontier {

// nanoflann dataset adaptor over the history positions.
struct HistoryCloud {
  const std::vector<core::Vec3f>* pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t idx, std::size_t dim) const { return (*pts)[idx][static_cast<int>(dim)]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bb*/) const { return false; }
};

struct PoseHistory::Tree {
  using Index = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<float, HistoryCloud>,
                                                           HistoryCloud, 3, std::uint32_t>;
  HistoryCloud cloud;
  Index index;
  explicit Tree(const std::vector<core::Vec3f>* pts)
      : cloud{pts}, index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10), 1U << 24) {}
};

PoseHistory::PoseHistory(double min_dist_m, double min_angle_deg)
    : min_dist_m_(min_dist_m), min_angle_rad_(min_angle_deg * M_PI / 180.0) {
  // 2^24 poses at 0.2 m = 3355 km of flight: far beyond any mission.
  tree_ = std::make_unique<Tree>(&positions_);
}

PoseHistory::~PoseHistory() = default;

bool PoseHistory::maybeAppend(const core::Pose& body_pose_w) {
  if (!body_pose_w.position.allFinite() || !body_pose_w.orientation.coeffs().allFinite() ||
      body_pose_w.orientation.norm() < 1e-6) {
    return false;
  }
  if (!positions_.empty()) {
    const core::Quat q = body_pose_w.orientation.normalized();
    const double d = (positions_.back().cast<double>() - body_pose_w.position).norm();
    const double ang = q.angularDistance(orientations_.back().cast<double>());
    if (d < min_dist_m_ && ang < min_angle_rad_) return false;
  }
  return append(body_pose_w);
}

bool PoseHistory::append(const core::Pose& body_pose_w) {
  if (!body_pose_w.position.allFinite() || !body_pose_w.orientation.coeffs().allFinite() ||
      body_pose_w.orientation.norm() < 1e-6) {
    return false;
  }
  positions_.push_back(body_pose_w.position.cast<float>());
  orientations_.push_back(body_pose_w.orientation.normalized().cast<float>());
  const auto idx = static_cast<std::uint32_t>(positions_.size() - 1);
  tree_->index.addPoints(idx, idx);
  return true;
}

void PoseHistory::radiusSearch(const core::Vec3& p_w, double radius_m, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (positions_.empty()) return;
  const float q[3] = {static_cast<float>(p_w.x()), static_cast<float>(p_w.y()), static_cast<float>(p_w.z())};
  std::vector<std::pair<std::uint32_t, float>> matches;
  nanoflann::RadiusResultSet<float, std::uint32_t> rs(static_cast<float>(radius_m * radius_m), matches);
  tree_->index.findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
  std::sort(matches.begin(), matches.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  out.reserve(matches.size());
  for (const auto& m : matches) out.push_back(m.first);
}

std::size_t PoseHistory::treeMemoryBytes() const {
  std::size_t bytes = positions_.capacity() * sizeof(core::Vec3f);
  // Each sub-tree: its node pool and its own index array. (nanoflann's usedMemory() adds the
  // whole dataset's point count for every sub-tree, which over-counted T_hist ~5x.)
  for (const auto& idx : tree_->index.getAllIndices()) {
    bytes += idx.pool.usedMemory + idx.pool.wastedMemory + idx.vAcc.capacity() * sizeof(std::uint32_t);
  }
  bytes += positions_.capacity() * sizeof(int);  // treeIndex (one int per point)
  return bytes;
}

std::size_t PoseHistory::orientationMemoryBytes() const {
  return orientations_.capacity() * sizeof(Eigen::Quaternionf);
}

}  // namespace slider::frontier

#pragma GCC diagnostic pop
