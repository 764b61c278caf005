#pragma once
// Sparse global history (paper Table I): T_hist, the positions of past body poses in an
// incremental kd-tree (nanoflann's dynamic index), and M_hist, their orientations keyed by
// history index. A pose is appended every history_min_dist_m of travel or
// history_min_angle_deg of rotation since the last stored pose, from the start of the
// mission; nothing is ever removed.
//
// M_hist: the history index is dense (0..N-1), so the hash keyed by it is a plain vector
// (an identity hash with no buckets or collisions); lookups stay O(1).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "slider/core/geometry.h"

namespace slider::frontier {

class PoseHistory {
 public:
  PoseHistory(double min_dist_m, double min_angle_deg);
  ~PoseHistory();
  PoseHistory(const PoseHistory&) = delete;
  PoseHistory& operator=(const PoseHistory&) = delete;

  // Appends body_pose_w if it is far enough (distance or rotation) from the last stored pose.
  // Returns true when appended. Non-finite poses are rejected (returns false).
  bool maybeAppend(const core::Pose& body_pose_w);
  // Appends without the distance / rotation test (restoring a saved history). Non-finite
  // poses are rejected (returns false).
  bool append(const core::Pose& body_pose_w);

  // Indices of stored poses within radius_m of p_w, nearest first.
  void radiusSearch(const core::Vec3& p_w, double radius_m, std::vector<std::uint32_t>& out) const;

  [[nodiscard]] std::size_t size() const { return positions_.size(); }
  [[nodiscard]] core::Vec3 position(std::uint32_t i) const { return positions_[i].cast<double>(); }
  [[nodiscard]] core::Quat orientation(std::uint32_t i) const { return orientations_[i].cast<double>(); }
  [[nodiscard]] core::Pose pose(std::uint32_t i) const { return core::Pose{position(i), orientation(i)}; }

  // Bytes of T_hist (points, tree nodes and index arrays) and of M_hist.
  [[nodiscard]] std::size_t treeMemoryBytes() const;
  [[nodiscard]] std::size_t orientationMemoryBytes() const;

 private:
  struct Tree;  // nanoflann::KDTreeSingleIndexDynamicAdaptor over positions_ (kept out of the header)
  double min_dist_m_;
  double min_angle_rad_;
  std::vector<core::Vec3f> positions_;
  std::vector<Eigen::Quaternionf> orientations_;  // M_hist
  std::unique_ptr<Tree> tree_;
};

}  // namespace slider::frontier
