#include "slider/frontier/pose_history.h"

#include <algorithm>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wshadow"
#include <nanoflann.hpp>

namespace slider::frontier {

// nanoflann dataset adaptor over the first n history positions (the tree's part).
struct HistoryCloud {
  const std::vector<core::Vec3f>* pts;
  std::size_t n = 0;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return n; }
  [[nodiscard]] float kdtree_get_pt(std::size_t idx, std::size_t dim) const { return (*pts)[idx][static_cast<int>(dim)]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bb*/) const { return false; }
};

struct PoseHistory::Tree {
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, HistoryCloud>, HistoryCloud, 3,
                                                    std::uint32_t>;
  HistoryCloud cloud;
  Index index;
  explicit Tree(const std::vector<core::Vec3f>* pts)
      : cloud{pts, 0}, index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
};

namespace {
// Grows v by a quarter when full.
template <class T>
void reserveForOneMore(std::vector<T>& v) {
  if (v.size() == v.capacity()) v.reserve(v.capacity() + v.capacity() / 4 + 64);
}
constexpr double kQuatRange = 0.70710678118654752;  // the three smallest components lie in [-1/sqrt2, 1/sqrt2]
}  // namespace

std::uint32_t PoseHistory::packQuat(const core::Quat& q_unit) {
  const double c[4] = {q_unit.x(), q_unit.y(), q_unit.z(), q_unit.w()};
  int big = 0;
  for (int i = 1; i < 4; ++i)
    if (std::abs(c[i]) > std::abs(c[big])) big = i;
  const double sign = c[big] < 0.0 ? -1.0 : 1.0;  // q and -q are the same rotation: the dropped one is positive
  std::uint32_t code = static_cast<std::uint32_t>(big) << 30;
  for (int i = 0, slot = 0; i < 4; ++i) {
    if (i == big) continue;
    const double u = std::clamp((sign * c[i] / kQuatRange + 1.0) * 0.5, 0.0, 1.0);
    code |= static_cast<std::uint32_t>(std::lround(u * 1023.0)) << (10 * (2 - slot++));
  }
  return code;
}

core::Quat PoseHistory::unpackQuat(std::uint32_t code) {
  const int big = static_cast<int>(code >> 30);
  double c[4];
  double sum = 0.0;
  for (int i = 0, slot = 0; i < 4; ++i) {
    if (i == big) continue;
    const auto v = (code >> (10 * (2 - slot++))) & 1023U;
    c[i] = (static_cast<double>(v) / 1023.0 * 2.0 - 1.0) * kQuatRange;
    sum += c[i] * c[i];
  }
  c[big] = std::sqrt(std::max(0.0, 1.0 - sum));
  return core::Quat(c[3], c[0], c[1], c[2]).normalized();
}

PoseHistory::PoseHistory(double min_dist_m, double min_angle_deg)
    : min_dist_m_(min_dist_m), min_angle_rad_(min_angle_deg * M_PI / 180.0) {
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
    const double ang = q.angularDistance(orientation(static_cast<std::uint32_t>(positions_.size() - 1)));
    if (d < min_dist_m_ && ang < min_angle_rad_) return false;
  }
  return append(body_pose_w);
}

bool PoseHistory::append(const core::Pose& body_pose_w) {
  if (!body_pose_w.position.allFinite() || !body_pose_w.orientation.coeffs().allFinite() ||
      body_pose_w.orientation.norm() < 1e-6) {
    return false;
  }
  reserveForOneMore(positions_);
  reserveForOneMore(orientations_);
  positions_.push_back(body_pose_w.position.cast<float>());
  orientations_.push_back(packQuat(body_pose_w.orientation.normalized()));
  if (positions_.size() - tree_->cloud.n >= kTail) {
    tree_->cloud.n = positions_.size();
    tree_->index.vAcc.reserve(positions_.capacity());  // the index array grows as the positions do
    tree_->index.buildIndex();
  }
  return true;
}

void PoseHistory::radiusSearch(const core::Vec3& p_w, double radius_m, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (positions_.empty()) return;
  const float q[3] = {static_cast<float>(p_w.x()), static_cast<float>(p_w.y()), static_cast<float>(p_w.z())};
  const auto r2 = static_cast<float>(radius_m * radius_m);
  std::vector<std::pair<std::uint32_t, float>> matches;
  if (tree_->cloud.n > 0) {
    nanoflann::RadiusResultSet<float, std::uint32_t> rs(r2, matches);
    tree_->index.findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
  }
  const Eigen::Vector3f qf(q[0], q[1], q[2]);
  for (std::size_t i = tree_->cloud.n; i < positions_.size(); ++i) {  // the tail, newer than the tree
    const float d2 = (positions_[i] - qf).squaredNorm();
    if (d2 <= r2) matches.emplace_back(static_cast<std::uint32_t>(i), d2);
  }
  std::sort(matches.begin(), matches.end(),
            [](const auto& a, const auto& b) { return a.second < b.second || (a.second == b.second && a.first < b.first); });
  out.reserve(matches.size());
  for (const auto& m : matches) out.push_back(m.first);
}

std::size_t PoseHistory::treeMemoryBytes() const {
  // Positions, the tree's index array and its node pool (used and wasted).
  const auto& idx = tree_->index;
  return positions_.capacity() * sizeof(core::Vec3f) + idx.vAcc.capacity() * sizeof(std::uint32_t) + idx.pool.usedMemory +
         idx.pool.wastedMemory;
}

std::size_t PoseHistory::orientationMemoryBytes() const { return orientations_.capacity() * sizeof(std::uint32_t); }

}  // namespace slider::frontier

#pragma GCC diagnostic pop
