#include "slider/viewpoint/viewpoint_core.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_set>
#include <utility>

#include "slider/core/parallel.h"

namespace slider::viewpoint {

ViewpointCore::ViewpointCore(ViewpointConfig cfg, ClusterCostFn cost) : cfg_(std::move(cfg)), cost_fn_(std::move(cost)) {
  cfg_.validate();
}

double ViewpointCore::cost(const core::Vec3& a, const core::Vec3& b) const {
  return cost_fn_ ? cost_fn_(a, b) : (a - b).norm();
}

ViewpointCore::CellKey ViewpointCore::cellOf(const core::Vec3& p) const {
  auto c = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cfg_.r_vc_m)) + (1 << 20); };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

std::vector<std::uint32_t> ViewpointCore::candidateVcs(const core::Vec3& p) const {
  std::vector<std::uint32_t> out;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const core::Vec3 q = p + cfg_.r_vc_m * core::Vec3(dx, dy, dz);
        const auto it = vc_grid_.find(cellOf(q));
        if (it != vc_grid_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void ViewpointCore::generateFor(const std::vector<FcState*>& fcs, const core::OccupancyQuery& map,
                                ViewpointUpdateStats& stats) {
  // Each thread takes every n-th FC with its own counters (a cluster's viewpoints depend on
  // the cluster and the map alone), then the counters are added up in thread order.
  const auto n = static_cast<std::size_t>(std::clamp<int>(cfg_.threads, 1, static_cast<int>(std::max<std::size_t>(fcs.size(), 1))));
  std::vector<GenerationStats> per_thread(n);
  core::runOnThreads(static_cast<int>(n), [&](int ti) {
    const auto t = static_cast<std::size_t>(ti);
    for (std::size_t i = t; i < fcs.size(); i += n) fcs[i]->viewpoints = generateViewpoints(fcs[i]->fc, cfg_, map, &per_thread[t]);
  });
  for (const GenerationStats& g : per_thread) {
    stats.generation.candidates += g.candidates;
    stats.generation.in_collision += g.in_collision;
    stats.generation.low_gain += g.low_gain;
    stats.generation.outranked += g.outranked;
    stats.generation.visibility_checks += g.visibility_checks;
  }
  for (const FcState* st : fcs) {
    ++stats.clusters_evaluated;
    stats.viewpoints_generated += st->viewpoints.size();
    if (st->viewpoints.empty()) ++stats.clusters_without_viewpoint;
  }
}

ViewpointCore::Vc& ViewpointCore::createVc(const core::Vec3& seed_w, bool robot_seeded) {
  Vc vc;
  vc.id = next_vc_id_++;
  vc.center_w = seed_w;
  vc.robot_seeded = robot_seeded;
  if (!free_slots_.empty()) {
    vc.slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    vc.slot = next_slot_++;
  }
  if (vc.slot >= cost_dim_) {  // grow the cost matrix
    const std::size_t dim = std::max<std::size_t>(64, cost_dim_ * 2);
    std::vector<float> grown(dim * dim, 0.0f);
    for (std::size_t r = 0; r < cost_dim_; ++r)
      std::copy(costs_.begin() + static_cast<std::ptrdiff_t>(r * cost_dim_),
                costs_.begin() + static_cast<std::ptrdiff_t>((r + 1) * cost_dim_),
                grown.begin() + static_cast<std::ptrdiff_t>(r * dim));
    costs_.swap(grown);
    cost_dim_ = dim;
  }
  vc_grid_[cellOf(seed_w)].push_back(vc.id);
  auto [it, ok] = vcs_.emplace(vc.id, std::move(vc));
  (void)ok;
  return it->second;
}

void ViewpointCore::dissolve(std::uint32_t vc_id, std::vector<std::uint32_t>& pending) {
  auto it = vcs_.find(vc_id);
  if (it == vcs_.end()) return;
  Vc& vc = it->second;
  for (std::uint32_t fc : vc.fc_ids) {
    fc_to_vc_.erase(fc);
    pending.push_back(fc);  // filtered by the caller (removed / regenerated FCs)
  }
  auto& cell = vc_grid_[cellOf(vc.center_w)];
  cell.erase(std::remove(cell.begin(), cell.end(), vc_id), cell.end());
  if (cell.empty()) vc_grid_.erase(cellOf(vc.center_w));
  free_slots_.push_back(vc.slot);
  if (robot_vc_ == vc_id) robot_vc_.reset();
  vcs_.erase(it);
}

bool ViewpointCore::canJoin(const Vc& vc, const core::Viewpoint& vp, const core::OccupancyQuery& map,
                            ViewpointUpdateStats& stats) const {
  if ((vp.position_w - vc.center_w).norm() > cfg_.r_vc_m) return false;
  if (!cfg_.mutual_visibility) return true;
  if (vc.robot_seeded) {
    ++stats.visibility_checks;
    if (!map.lineFree(vp.position_w, vc.center_w, false)) return false;
  }
  for (const core::Viewpoint& m : vc.viewpoints) {
    ++stats.visibility_checks;
    if (!map.lineFree(vp.position_w, m.position_w, false)) return false;
  }
  return true;
}

void ViewpointCore::join(Vc& vc, std::uint32_t fc_id, const core::Viewpoint& vp) {
  vc.fc_ids.push_back(fc_id);
  vc.viewpoints.push_back(vp);
  fc_to_vc_[fc_id] = vc.id;
}

void ViewpointCore::updateCosts(const std::vector<std::uint32_t>& new_vcs, ViewpointUpdateStats& stats) {
  const std::unordered_set<std::uint32_t> is_new(new_vcs.begin(), new_vcs.end());
  for (std::uint32_t n : new_vcs) {
    const Vc& a = vcs_.at(n);
    for (const auto& [id, b] : vcs_) {
      if (id == n || (is_new.count(id) && id < n)) continue;  // pair already done
      costs_[a.slot * cost_dim_ + b.slot] = static_cast<float>(cost(a.center_w, b.center_w));
      costs_[b.slot * cost_dim_ + a.slot] = static_cast<float>(cost(b.center_w, a.center_w));
      stats.cost_evaluations += 2;
    }
  }
}

ViewpointUpdateStats ViewpointCore::update(const core::FrontierClusterDelta& delta, const core::Vec3& robot_w,
                                           const core::OccupancyQuery& map) {
  ViewpointUpdateStats stats;
  stats.robot_position_valid = core::allFinite(robot_w);
  std::unordered_set<std::uint32_t> invalid;   // FC ids whose VC must be reset
  std::unordered_set<std::uint32_t> evaluated;  // FCs (re)generated in this update

  // 1. Apply the delta to our FC copy.
  auto removeFc = [&](std::uint32_t id) {
    if (fcs_.erase(id) > 0) {
      invalid.insert(id);
      ++stats.clusters_removed;
    } else {
      ++stats.unknown_removed;
    }
  };
  std::map<std::uint32_t, const core::FrontierCluster*> incoming;
  std::vector<FcState*> to_generate;  // in id order
  for (const core::FrontierCluster& fc : delta.changed) {
    if (!incoming.emplace(fc.id, &fc).second) {
      ++stats.duplicate_ids;
      incoming[fc.id] = &fc;
    }
  }
  if (delta.full_state) {
    std::vector<std::uint32_t> gone;
    for (const auto& [id, st] : fcs_)
      if (!incoming.count(id)) gone.push_back(id);
    for (std::uint32_t id : gone) removeFc(id);
  }
  for (std::uint32_t id : delta.removed) removeFc(id);
  for (const auto& [id, fc] : incoming) {
    if (checkCluster(*fc)) {
      ++stats.dropped_invalid;  // keep whatever we held for this id
      continue;
    }
    auto it = fcs_.find(id);
    if (it != fcs_.end()) {
      if (it->second.fc == *fc) continue;  // resent unchanged
      ++stats.clusters_changed;
      invalid.insert(id);
      it->second.fc = *fc;
    } else {
      ++stats.clusters_added;
      it = fcs_.emplace(id, FcState{*fc, {}}).first;
    }
    it->second.fc.normal_w.normalize();
    to_generate.push_back(&it->second);
    evaluated.insert(id);
  }
  generateFor(to_generate, map, stats);
  frontier_version_ = delta.version;

  // 2. Reset VCs.
  std::vector<std::uint32_t> pending(evaluated.begin(), evaluated.end());
  std::vector<std::uint32_t> to_reset;
  const bool recluster = cfg_.mode == ClusteringMode::kRecluster;
  if (recluster) {
    // Star-Searcher style: re-evaluate every FC the map can judge, then start from scratch.
    std::vector<FcState*> again;
    for (auto& [id, st] : fcs_)
      if (!evaluated.count(id) && map.inWindow(st.fc.centroid_w)) {
        again.push_back(&st);
        evaluated.insert(id);
        pending.push_back(id);
      }
    generateFor(again, map, stats);
    for (const auto& [id, vc] : vcs_) to_reset.push_back(id);
  } else {
    for (const auto& [id, vc] : vcs_) {
      const bool near = stats.robot_position_valid && (vc.center_w - robot_w).norm() <= cfg_.r_nbr_m;
      bool holds_invalid = vc.robot_seeded;  // the robot VC is rebuilt at every update
      for (std::uint32_t fc : vc.fc_ids) holds_invalid = holds_invalid || invalid.count(fc) > 0;
      if (near || holds_invalid) {
        to_reset.push_back(id);
        if (near) ++stats.vcs_reset_near_robot;
      }
    }
  }
  stats.vcs_reset = to_reset.size();
  for (std::uint32_t id : to_reset) dissolve(id, pending);
  if (recluster) {
    pending.clear();
    for (const auto& [id, st] : fcs_) pending.push_back(id);
  }
  // Keep live FCs with a viewpoint that are not in a VC, once each, in id order.
  std::sort(pending.begin(), pending.end());
  pending.erase(std::unique(pending.begin(), pending.end()), pending.end());
  pending.erase(std::remove_if(pending.begin(), pending.end(),
                               [&](std::uint32_t id) {
                                 const auto it = fcs_.find(id);
                                 return it == fcs_.end() || it->second.viewpoints.empty() || fc_to_vc_.count(id) > 0;
                               }),
                pending.end());

  // 3. The robot position seeds the first new VC.
  const std::uint32_t first_new = next_vc_id_;
  std::vector<std::uint32_t> new_vcs;
  if (stats.robot_position_valid) {
    robot_vc_ = createVc(robot_w, true).id;
    new_vcs.push_back(*robot_vc_);
  }

  // 4. Extend old VCs.
  std::set<std::uint32_t> extended;
  std::vector<std::uint32_t> remaining;
  for (std::uint32_t fc_id : pending) {
    const core::Viewpoint& vp = fcs_.at(fc_id).viewpoints.front();
    bool placed = false;
    for (std::uint32_t vc_id : candidateVcs(vp.position_w)) {
      if (vc_id >= first_new) break;
      Vc& vc = vcs_.at(vc_id);
      if (canJoin(vc, vp, map, stats)) {
        join(vc, fc_id, vp);
        extended.insert(vc_id);
        placed = true;
        break;
      }
    }
    if (placed) ++stats.viewpoints_clustered;
    else remaining.push_back(fc_id);
  }
  stats.vcs_extended = extended.size();

  // 5. Cluster the rest into new VCs.
  for (std::uint32_t fc_id : remaining) {
    const core::Viewpoint& vp = fcs_.at(fc_id).viewpoints.front();
    bool placed = false;
    for (std::uint32_t vc_id : candidateVcs(vp.position_w)) {
      if (vc_id < first_new) continue;
      Vc& vc = vcs_.at(vc_id);
      if (canJoin(vc, vp, map, stats)) {
        join(vc, fc_id, vp);
        placed = true;
        break;
      }
    }
    if (!placed) {
      Vc& vc = createVc(vp.position_w, false);
      join(vc, fc_id, vp);
      new_vcs.push_back(vc.id);
    }
    ++stats.viewpoints_clustered;
  }
  for (std::uint32_t id : new_vcs)
    if (!vcs_.at(id).fc_ids.empty()) ++stats.vcs_created;

  // 6. Costs only for pairs that involve a new VC.
  updateCosts(new_vcs, stats);

  ++version_;
  stats.live_clusters = fcs_.size();
  for (const auto& [id, st] : fcs_)
    if (st.viewpoints.empty()) ++stats.unreachable_clusters;
  for (const auto& [id, vc] : vcs_)
    if (!vc.fc_ids.empty()) ++stats.total_vcs;
  return stats;
}

core::ViewpointClusterSet ViewpointCore::clusterSet(core::TimeNs stamp_ns) const {
  core::ViewpointClusterSet set;
  set.stamp_ns = stamp_ns;
  set.seq = static_cast<std::uint32_t>(version_);
  set.version = version_;
  set.frontier_version = frontier_version_;
  set.clusters.reserve(vcs_.size());
  for (const auto& [id, vc] : vcs_) {
    if (vc.fc_ids.empty()) continue;
    core::ViewpointCluster out;
    out.id = id;
    out.center_w = vc.center_w;
    out.frontier_ids = vc.fc_ids;
    out.viewpoints = vc.viewpoints;
    set.clusters.push_back(std::move(out));
  }
  return set;
}

std::optional<double> ViewpointCore::clusterCost(std::uint32_t from, std::uint32_t to) const {
  const auto a = vcs_.find(from), b = vcs_.find(to);
  if (a == vcs_.end() || b == vcs_.end()) return std::nullopt;
  if (from == to) return 0.0;
  return static_cast<double>(costs_[a->second.slot * cost_dim_ + b->second.slot]);
}

const std::vector<core::Viewpoint>& ViewpointCore::viewpointsOf(std::uint32_t fc_id) const {
  static const std::vector<core::Viewpoint> kEmpty;
  const auto it = fcs_.find(fc_id);
  return it == fcs_.end() ? kEmpty : it->second.viewpoints;
}

std::vector<std::uint32_t> ViewpointCore::unreachableClusters() const {
  std::vector<std::uint32_t> out;
  for (const auto& [id, st] : fcs_)
    if (st.viewpoints.empty()) out.push_back(id);
  return out;
}

}  // namespace slider::viewpoint
