#include "slider/map/grid_replica.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slider::map {

const char* toString(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::kOk: return "ok";
    case UpdateStatus::kNeedsKeyframe: return "needs_keyframe";
    case UpdateStatus::kStale: return "stale";
    case UpdateStatus::kInvalid: return "invalid";
  }
  return "unknown";
}

std::string validateMapUpdate(const core::MapUpdate& u) {
  if (!std::isfinite(u.resolution_m) || u.resolution_m <= 0.0 || u.resolution_m > 100.0)
    return "resolution_m must be finite in (0, 100]";
  std::int64_t cells = 1;
  for (int ax = 0; ax < 3; ++ax) {
    const int s = u.window_size_i[ax];
    if (s < 1 || s > SlidingIndex::kMaxCellsPerAxis || s % 2 == 0) return "window_size_i must be odd in [1, 4095]";
    cells *= s;
    if (std::abs(static_cast<std::int64_t>(u.window_center_i[ax])) > 1'000'000'000) return "window_center_i out of range";
  }
  if (cells > SlidingIndex::kMaxCells) return "window_size_i: too many cells";
  if (!std::isfinite(u.inflation_radius_m) || u.inflation_radius_m < 0.0 ||
      u.inflation_radius_m / u.resolution_m > 25.0)
    return "inflation_radius_m must be finite in [0, 25 * resolution_m]";
  if (u.occupied_added.size() % 3 != 0) return "occupied_added length is not a multiple of 3";
  if (u.occupied_removed.size() % 3 != 0) return "occupied_removed length is not a multiple of 3";
  if (u.keyframe && !u.occupied_removed.empty()) return "keyframe with occupied_removed";
  const Vec3i half = (u.window_size_i - Vec3i::Ones()) / 2;
  auto inside = [&](const std::vector<std::int32_t>& v) {
    for (std::size_t i = 0; i < v.size(); i += 3) {
      const Vec3i c(v[i], v[i + 1], v[i + 2]);
      if (((c - u.window_center_i).cast<std::int64_t>().cwiseAbs().array() > half.cast<std::int64_t>().array()).any())
        return false;
    }
    return true;
  };
  if (!inside(u.occupied_added)) return "occupied_added holds a cell outside the window";
  if (!inside(u.occupied_removed)) return "occupied_removed holds a cell outside the window";
  return {};
}

ApplyResult GridReplica::applyUpdate(const core::MapUpdate& u) {
  ApplyResult r;
  r.reason = validateMapUpdate(u);
  if (!r.reason.empty()) {
    r.status = UpdateStatus::kInvalid;
    return r;
  }
  const auto seq_diff = static_cast<std::int32_t>(u.seq - last_seq_);
  const bool same_layout = grid_ && grid_->index().resolution() == u.resolution_m &&
                           grid_->index().size() == u.window_size_i &&
                           inflation_radius_m_ == u.inflation_radius_m;
  if (anchored_by_stamp_ && synced_ && u.stamp_ns <= last_stamp_ns_) {
    r.status = UpdateStatus::kStale;
    r.reason = "not newer than the keyframe applied from the state topic";
    return r;
  }
  if (u.keyframe) {
    if (synced_ && !anchored_by_stamp_ && seq_diff <= 0) {
      r.status = UpdateStatus::kStale;
      r.reason = "keyframe seq " + std::to_string(u.seq) + " not newer than " + std::to_string(last_seq_);
      return r;
    }
    if (same_layout) {
      // The grid's counts depend only on the occupied set inside the window, so sliding to the
      // keyframe's window and changing the cells that differ ends in the state a reset would.
      r.slid = u.window_center_i != grid_->index().center();
      grid_->slideTo(u.window_center_i);
      const OccupancyGrid::Assigned a = grid_->assignOccupied(u.occupied_added);
      r.cells_added = a.added;
      r.cells_removed = a.removed;
    } else {
      grid_.emplace(u.resolution_m, u.window_size_i, u.window_center_i,
                    layers_ == ReplicaLayers::kOccupancyOnly ? 0.0 : u.inflation_radius_m);
      for (std::size_t i = 0; i < u.occupied_added.size(); i += 3)
        r.cells_added += grid_->setOccupied(Vec3i(u.occupied_added[i], u.occupied_added[i + 1], u.occupied_added[i + 2]));
    }
    inflation_radius_m_ = u.inflation_radius_m;
    synced_ = true;
    anchored_by_stamp_ = false;
    last_seq_ = u.seq;
    last_stamp_ns_ = u.stamp_ns;
    return r;
  }
  if (!grid_ || !synced_) {
    r.status = UpdateStatus::kNeedsKeyframe;
    r.reason = grid_ ? "lost sync: waiting for a keyframe" : "no keyframe received yet";
    return r;
  }
  if (anchored_by_stamp_) {
    anchored_by_stamp_ = false;  // newer stamp (checked above): the successor of the keyframe
  } else if (seq_diff <= 0) {
    r.status = UpdateStatus::kStale;
    r.reason = "delta seq " + std::to_string(u.seq) + " not newer than " + std::to_string(last_seq_);
    return r;
  } else if (seq_diff != 1) {
    synced_ = false;
    r.status = UpdateStatus::kNeedsKeyframe;
    r.reason = "gap: expected seq " + std::to_string(last_seq_ + 1) + ", got " + std::to_string(u.seq);
    return r;
  }
  if (!same_layout) {
    synced_ = false;
    r.status = UpdateStatus::kNeedsKeyframe;
    r.reason = "delta with a different resolution / window size / inflation radius";
    return r;
  }
  r.slid = u.window_center_i != grid_->index().center();
  grid_->slideTo(u.window_center_i);
  for (std::size_t i = 0; i < u.occupied_removed.size(); i += 3)
    r.cells_removed +=
        grid_->clearOccupied(Vec3i(u.occupied_removed[i], u.occupied_removed[i + 1], u.occupied_removed[i + 2]));
  for (std::size_t i = 0; i < u.occupied_added.size(); i += 3)
    r.cells_added += grid_->setOccupied(Vec3i(u.occupied_added[i], u.occupied_added[i + 1], u.occupied_added[i + 2]));
  last_seq_ = u.seq;
  last_stamp_ns_ = u.stamp_ns;
  return r;
}

ApplyResult GridReplica::applyKeyframe(const core::MapUpdate& keyframe) {
  if (!keyframe.keyframe) {
    ApplyResult r;
    r.status = UpdateStatus::kInvalid;
    r.reason = "applyKeyframe() needs a keyframe";
    return r;
  }
  if (synced_ && keyframe.stamp_ns <= last_stamp_ns_) {
    ApplyResult r;
    r.status = UpdateStatus::kStale;
    r.reason = "keyframe not newer than the current state";
    return r;
  }
  synced_ = false;  // forget the numbering: applyUpdate() takes it as a fresh keyframe
  anchored_by_stamp_ = false;
  ApplyResult r = applyUpdate(keyframe);
  if (r.ok()) anchored_by_stamp_ = true;
  return r;
}

double GridReplica::resolution() const { return grid_ ? grid_->index().resolution() : 0.1; }
bool GridReplica::inWindow(const Vec3& p_w) const { return grid_ && grid_->index().inWindow(p_w); }
bool GridReplica::isOccupied(const Vec3& p_w) const {
  return grid_ && p_w.allFinite() && grid_->occupiedAt(grid_->index().toGlobal(p_w));
}
void GridReplica::requireInflation(const char* query) const {
  if (layers_ == ReplicaLayers::kOccupancyOnly)
    throw std::logic_error(std::string("GridReplica::") + query + ": inflated query on a replica kept without the inflated layer");
}
bool GridReplica::isInflated(const Vec3& p_w) const {
  requireInflation("isInflated");
  return grid_ && p_w.allFinite() && grid_->inflatedAt(grid_->index().toGlobal(p_w));
}
bool GridReplica::isInflated(const Vec3i& idx_g) const {
  requireInflation("isInflated");
  return grid_ && grid_->inflatedAt(idx_g);
}
bool GridReplica::lineFree(const Vec3& a_w, const Vec3& b_w, bool inflated) const {
  if (inflated) requireInflation("lineFree");
  if (!grid_) return a_w.allFinite() && b_w.allFinite();
  return grid_->lineFree(a_w, b_w, inflated);
}
std::optional<int> GridReplica::firstOccupiedInColumn(double x_w, double y_w, int k_from, int k_to) const {
  if (!grid_ || !std::isfinite(x_w) || !std::isfinite(y_w)) return std::nullopt;
  const Vec3i g = grid_->index().toGlobal(Vec3(x_w, y_w, 0.0));
  return grid_->firstOccupiedInColumn(g.x(), g.y(), k_from, k_to);
}
bool GridReplica::boxFree(const Aabb& b) const {
  requireInflation("boxFree");
  if (!b.min.allFinite() || !b.max.allFinite()) return false;
  if (!grid_) return true;
  // The cells of the interface's lattice, per axis as runs of consecutive indices (almost
  // always one run: the samples are a cell apart), then every (x, y, z) run box; no storage
  // (a hot path: the corridor's and the guide path's test).
  const core::BoxLattice l(b, resolution());
  const SlidingIndex& idx = grid_->index();
  auto forEachRun = [&](int k, auto&& fn) {  // fn(first, last) -> false stops
    int c0 = idx.axisIndex(l.at(k, 0)), c1 = c0;
    for (int i = 1; i <= l.n[k]; ++i) {
      const int c = idx.axisIndex(l.at(k, i));
      if (c <= c1 + 1) { c1 = std::max(c1, c); continue; }
      if (!fn(c0, c1)) return false;
      c0 = c1 = c;
    }
    return fn(c0, c1);
  };
  return forEachRun(0, [&](int x0, int x1) {
    return forEachRun(1, [&](int y0, int y1) {
      return forEachRun(2, [&](int z0, int z1) {
        return !grid_->anyInflatedIn(IndexBox{Vec3i(x0, y0, z0), Vec3i(x1, y1, z1)});
      });
    });
  });
}
Aabb GridReplica::windowBounds() const { return grid_ ? grid_->index().bounds() : Aabb{}; }
std::optional<RayHit> GridReplica::raycast(const Vec3& origin_w, const Vec3& dir_w, double max_range_m,
                                           bool inflated) const {
  if (inflated) requireInflation("raycast");
  if (!grid_) return std::nullopt;
  return grid_->raycast(origin_w, dir_w, max_range_m, inflated);
}
std::vector<Vec3i> GridReplica::occupiedIn(const Aabb& box_w) const {
  return grid_ ? grid_->occupiedIn(box_w) : std::vector<Vec3i>{};
}
std::vector<Vec3i> GridReplica::occupiedCells() const {
  return grid_ ? grid_->occupiedCells() : std::vector<Vec3i>{};
}

}  // namespace slider::map
