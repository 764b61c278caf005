#pragma once
// Sparse global history (paper Table I): T_hist, the positions of past body poses in a
// kd-tree (nanoflann), and M_hist, their orientations keyed by history index. A pose is
// appended every history_min_dist_m of travel or history_min_angle_deg of rotation since the
// last stored pose, from the start of the mission; nothing is ever removed.
//
// T_hist: poses are only appended, so the tree is a static kd-tree over the first `built`
// poses, rebuilt once kTail newer poses have gathered (a search scans those directly). That
// holds a pose in its 12-byte position, one 4-byte index and a share of the tree's nodes
// (21.5 B/pose with 32-pose leaves, measured on 13k poses), where nanoflann's dynamic index
// kept log2(N) sub-trees whose index arrays keep their capacity after every merge, and one
// more int per pose (38 B/pose measured on 13k poses before session 8). A rebuild
// comes once per kTail appends (~13 m of flight); appending 13k poses, with their 203
// rebuilds, takes 60-90 ms in all (PoseHistory.MemoryCountsEachPoseOnce).
//
// M_hist: the history index is dense (0..N-1), so the hash keyed by it is a plain vector
// (an identity hash with no buckets or collisions); lookups stay O(1). An orientation is
// stored in 32 bits ("smallest three": the largest quaternion component dropped, the other
// three in 10 bits each; error < 0.2 deg, against the history's 10 deg rotation step).
//
// Both arrays grow by a quarter, not by doubling (doubling left up to half their bytes unused).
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
  [[nodiscard]] core::Quat orientation(std::uint32_t i) const { return unpackQuat(orientations_[i]); }
  [[nodiscard]] core::Pose pose(std::uint32_t i) const { return core::Pose{position(i), orientation(i)}; }

  // Bytes of T_hist (points, tree nodes and index arrays) and of M_hist.
  [[nodiscard]] std::size_t treeMemoryBytes() const;
  [[nodiscard]] std::size_t orientationMemoryBytes() const;
  // Poses newer than the tree, scanned directly by radiusSearch; the tree is rebuilt when
  // this many have gathered.
  static constexpr std::size_t kTail = 64;
  // Poses per kd-tree leaf: a search returns tens to hundreds of poses (radius 5-12 m at
  // 0.2 m spacing), so larger leaves cost little and the tree holds a third of the nodes of
  // nanoflann's default 10 (6 -> 2 B per pose).
  static constexpr std::size_t kLeafSize = 32;
  // The 32-bit orientation code (unit quaternion in, unit quaternion out; q and -q alike).
  static std::uint32_t packQuat(const core::Quat& q_unit);
  static core::Quat unpackQuat(std::uint32_t code);

 private:
  struct Tree;  // nanoflann::KDTreeSingleIndexAdaptor over positions_[0, built) (kept out of the header)
  double min_dist_m_;
  double min_angle_rad_;
  std::vector<core::Vec3f> positions_;
  std::vector<std::uint32_t> orientations_;  // M_hist (packQuat)
  std::unique_ptr<Tree> tree_;
};

}  // namespace slider::frontier
