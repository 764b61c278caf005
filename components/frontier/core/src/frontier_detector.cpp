#include "slider/frontier/frontier_detector.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace slider::frontier {
namespace {

inline std::uint64_t mix64(std::uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

core::FrontierType toType(FrontierTier t) {
  return t == FrontierTier::kCamera ? core::FrontierType::kCamera : core::FrontierType::kLidar;
}

core::Vec3 clusterVoxel(const core::FrontierCluster& fc, std::size_t i) {
  return {fc.voxels_w[3 * i], fc.voxels_w[3 * i + 1], fc.voxels_w[3 * i + 2]};
}
core::Vec3 clusterNormal(const core::FrontierCluster& fc, std::size_t i) {
  return {fc.normals_w[3 * i], fc.normals_w[3 * i + 1], fc.normals_w[3 * i + 2]};
}

}  // namespace

FrontierDetector::FrontierDetector(const FrontierConfig& config)
    : cfg_((config.validate(), config)),
      spec_{config.voxel_size_m},
      lidar_model_(config.lidar, 90.0),
      camera_model_(config.camera, config.camera_max_incidence_deg),
      hist_(config.history_min_dist_m, config.history_min_angle_deg) {
  const double down = std::max(0.0, std::sin(-cfg_.lidar.min_elevation_deg * M_PI / 180.0));
  const double reach = cfg_.lidar_reach_m > 0.0 ? cfg_.lidar_reach_m : cfg_.lidar.good_range_m;
  lidar_floor_z_m_ = cfg_.lowest_view_height_m + cfg_.lidar_in_body.position.z() - reach * down;
  const double nr = cfg_.cluster_neighbor_radius_m;
  const int k = static_cast<int>(std::ceil(nr / spec_.size_m));
  for (int dx = -k; dx <= k; ++dx)
    for (int dy = -k; dy <= k; ++dy)
      for (int dz = -k; dz <= k; ++dz)
        if ((dx || dy || dz) && core::Vec3(dx, dy, dz).norm() * spec_.size_m <= nr + 1e-9) offsets_.emplace_back(dx, dy, dz);
}

// ------------------------------------------------------------------------------------------
// Frames

FrontierDetector::SensorPoses FrontierDetector::posesFromLidar(const core::Pose& lidar_w) const {
  return posesFromBody(lidar_w * cfg_.lidar_in_body.inverse());
}

FrontierDetector::SensorPoses FrontierDetector::posesFromBody(const core::Pose& body_w) const {
  return SensorPoses{body_w, body_w * cfg_.lidar_in_body, body_w * cfg_.camera_in_body};
}

FrontierTier FrontierDetector::tierOf(const ObsVoxel& v, const core::Vec3& center) const {
  if (center.z() < cfg_.surface_min_z_m || center.z() > cfg_.surface_max_z_m ||
      std::abs(v.normal().z()) > cfg_.surface_max_normal_z)
    return FrontierTier::kNone;  // not a surface a target can be on
  if (v.lidar != Quality::kGood && center.z() >= lidar_floor_z_m_) return FrontierTier::kLidar;
  if (v.camera != Quality::kGood) return FrontierTier::kCamera;
  return FrontierTier::kNone;
}

// ------------------------------------------------------------------------------------------
// Main entry

FrontierUpdate FrontierDetector::processScan(const core::LidarScan& scan, const core::OccupancyQuery& grid) {
  FrontierUpdate out;
  FrontierStats& st = out.stats;
  st.input_points = scan.size();
  out.delta.stamp_ns = scan.stamp_ns;
  out.delta.seq = seq_++;
  processed_scan_ = true;

  const core::Pose& sp = scan.sensor_pose_w;
  if (!sp.position.allFinite() || !sp.orientation.coeffs().allFinite() || sp.orientation.norm() < 1e-6) {
    st.rejected = true;
    st.reject_reason = "sensor pose is not finite";
    out.delta.version = version_;
    out.delta.total_clusters = static_cast<std::uint32_t>(clusters_.size());
    return out;
  }
  if (scan.xyz_w.size() % 3 != 0) {
    st.rejected = true;
    st.reject_reason = "xyz_w length is not a multiple of 3";
    out.delta.version = version_;
    out.delta.total_clusters = static_cast<std::uint32_t>(clusters_.size());
    return out;
  }
  core::Pose lidar_w{sp.position, sp.orientation.normalized()};
  const SensorPoses cur = posesFromLidar(lidar_w);

  const core::Aabb window = grid.windowBounds();
  if (cfg_.mode == FrontierMode::kLocalHistory) {
    if (!last_window_ || !(*last_window_ == window)) {
      st.pruned_voxels = obs_.prune(window, spec_);
      last_window_ = window;
    }
  }
  changed_ids_.clear();
  removed_ids_.clear();
  to_remove_.clear();
  frt_.clear();
  box_.clear();
  nearby_due_ = nearbyCheckDue(cur);
  ReadmitNearbyClusterVoxels(cur, grid, st);  // before any ObsVoxel pointer is held

  // Lines 1-8.
  ObtainUpdatedPoints(scan, window, st);
  UpdateObservationbyCur(cur, st);
  for (const std::size_t i : rem_) {
    ObsVoxel* v = upd_[i].obs;
    const bool had_l = v->lidar == Quality::kGood, had_c = v->camera == Quality::kGood;
    if (SearchLocalHistory(upd_[i].center, *v, nbr_scratch_)) {
      UpdateObservationbyHis(upd_[i].center, *v, nbr_scratch_, grid, st);
    }
    v->hist_checked = static_cast<std::uint32_t>(hist_.size());
    if ((!had_l && v->lidar == Quality::kGood) || (!had_c && v->camera == Quality::kGood)) {
      ++st.inferred_by_history;
    }
    if (!v->wellObserved()) {
      MarkPtFrontier(*v);
      ++st.marked_frontier;
    }
  }
  RecheckNearbyClusters(cur, grid, st);  // extension, see FrontierConfig::recheck_nearby_clusters
  // Lines 9-12.
  const core::Aabb b_upd = ObtainUpdateFrontier(st);
  removeVoxelsFromClusters(st);
  ResetOldFrtCluster(b_upd, st);
  ReCheckObservation(cur, grid, st);
  ClusterFrt(st);

  // Delta.
  std::sort(changed_ids_.begin(), changed_ids_.end());
  changed_ids_.erase(std::unique(changed_ids_.begin(), changed_ids_.end()), changed_ids_.end());
  for (const std::uint32_t id : changed_ids_) {
    auto it = clusters_.find(id);
    if (it != clusters_.end()) out.delta.changed.push_back(it->second.fc);
  }
  std::sort(removed_ids_.begin(), removed_ids_.end());
  removed_ids_.erase(std::unique(removed_ids_.begin(), removed_ids_.end()), removed_ids_.end());
  for (const std::uint32_t id : removed_ids_) {
    if (clusters_.count(id) == 0) out.delta.removed.push_back(id);
  }
  st.clusters_removed = out.delta.removed.size();
  if (!out.delta.changed.empty() || !out.delta.removed.empty()) ++version_;
  out.delta.version = version_;
  out.delta.total_clusters = static_cast<std::uint32_t>(clusters_.size());
  st.pending_voxels = pending_.size();

  st.history_appended = hist_.maybeAppend(cur.body);
  return out;
}

bool FrontierDetector::addHistoryPose(const core::Pose& body_pose_w) { return hist_.maybeAppend(body_pose_w); }

// ------------------------------------------------------------------------------------------
// Line 1: ObtainUpdatedPoints. Voxelise the scan (open-addressing table with per-voxel point
// moments for the normals), skip voxels already well observed, collect P_upd and S_old.

const FrontierDetector::ScanCell* FrontierDetector::findCell(VoxelKey key) const {
  const std::size_t mask = cells_.size() - 1;
  for (std::size_t h = mix64(key) & mask;; h = (h + 1) & mask) {
    if (cell_gen_[h] != gen_) return nullptr;
    if (cells_[h].key == key) return &cells_[h];
  }
}

void FrontierDetector::growCells(std::size_t cap) {
  // Fresh table of `cap` slots holding the cells listed so far (re-inserted in list order).
  std::vector<ScanCell> old;
  old.reserve(cell_list_.size());
  for (const std::uint32_t h : cell_list_) old.push_back(cells_[h]);
  cells_.assign(cap, ScanCell{});
  cell_gen_.assign(cap, 0);
  gen_ = 1;
  cell_list_.clear();
  const std::size_t mask = cap - 1;
  for (const ScanCell& c : old) {
    std::size_t h = mix64(c.key) & mask;
    while (cell_gen_[h] == gen_) h = (h + 1) & mask;
    cell_gen_[h] = gen_;
    cells_[h] = c;
    cell_list_.push_back(static_cast<std::uint32_t>(h));
  }
}

void FrontierDetector::ObtainUpdatedPoints(const core::LidarScan& scan, const core::Aabb& window, FrontierStats& st) {
  const std::size_t n = scan.size();
  // Sized for the previous scan's voxel count (a scan has ~8x fewer voxels than points),
  // grown when it passes half full.
  std::size_t cap = 1024;
  while (cap < 4 * cell_list_.size()) cap <<= 1;
  cell_list_.clear();
  if (cells_.size() != cap) {
    cells_.assign(cap, ScanCell{});
    cell_gen_.assign(cap, 0);
    gen_ = 0;
  }
  if (++gen_ == 0) {  // wrapped: clear generations
    std::fill(cell_gen_.begin(), cell_gen_.end(), 0);
    gen_ = 1;
  }
  std::size_t mask = cells_.size() - 1;
  const core::Vec3 sensor = scan.sensor_pose_w.position;
  const double max_r2 = cfg_.max_range_m * cfg_.max_range_m;
  const float* xyz = scan.xyz_w.data();
  VoxelKey last_key = 0;
  std::size_t last_h = std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec3 p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!p.allFinite()) {
      ++st.dropped_nonfinite;
      continue;
    }
    const double r2 = (p - sensor).squaredNorm();
    if (r2 > max_r2) {
      ++st.dropped_out_of_range;
      continue;
    }
    if (!window.contains(p)) {
      ++st.dropped_out_of_window;
      continue;
    }
    const core::Vec3i idx = spec_.index(p);
    if (!VoxelGridSpec::representable(idx)) {
      ++st.dropped_out_of_window;
      continue;
    }
    const VoxelKey key = VoxelGridSpec::pack(idx);
    std::size_t h;
    if (key == last_key && last_h != std::numeric_limits<std::size_t>::max()) {
      h = last_h;  // consecutive returns of a ring often share a voxel
    } else {
      h = mix64(key) & mask;
      while (cell_gen_[h] == gen_ && cells_[h].key != key) h = (h + 1) & mask;
      if (cell_gen_[h] != gen_) {
        if (2 * (cell_list_.size() + 1) > cells_.size()) {
          growCells(2 * cells_.size());
          mask = cells_.size() - 1;
          h = mix64(key) & mask;
          while (cell_gen_[h] == gen_) h = (h + 1) & mask;
        }
        cell_gen_[h] = gen_;
        cells_[h] = ScanCell{key, 0, std::numeric_limits<float>::infinity(), {0, 0, 0}, {0, 0, 0, 0, 0, 0}};
        cell_list_.push_back(static_cast<std::uint32_t>(h));
      }
      last_key = key;
      last_h = h;
    }
    ScanCell& c = cells_[h];
    const core::Vec3 d = p - spec_.center(idx);
    ++c.count;
    c.min_range = std::min(c.min_range, static_cast<float>(std::sqrt(r2)));
    c.s[0] += d.x(); c.s[1] += d.y(); c.s[2] += d.z();
    c.ss[0] += d.x() * d.x(); c.ss[1] += d.x() * d.y(); c.ss[2] += d.x() * d.z();
    c.ss[3] += d.y() * d.y(); c.ss[4] += d.y() * d.z(); c.ss[5] += d.z() * d.z();
  }

  upd_.clear();
  upd_old_.clear();
  st.scan_voxels = cell_list_.size();
  const int refine_until = 3 * cfg_.normal_min_points;
  // Insert first, then take pointers: an insert moves the voxels of its block.
  inserted_.resize(cell_list_.size());
  for (std::size_t i = 0; i < cell_list_.size(); ++i) inserted_[i] = obs_.emplace(cells_[cell_list_[i]].key).second ? 1 : 0;
  for (std::size_t i = 0; i < cell_list_.size(); ++i) {
    const ScanCell& c = cells_[cell_list_[i]];
    ObsVoxel* v = obs_.find(c.key);
    const bool inserted = inserted_[i] != 0;
    if (!inserted && v->wellObserved()) {
      ++st.skipped_well_observed;
      continue;
    }
    const ScanVoxel sv{c.key, v, spec_.center(c.key), static_cast<double>(c.min_range), static_cast<int>(c.count)};
    if (inserted) {
      // A voxel re-entering the window may already be held by L_clu or the pending pool.
      if (auto it = owner_.find(c.key); it != owner_.end()) {
        const Cluster& cl = clusters_.at(it->second);
        v->recorded = cl.fc.type == core::FrontierType::kCamera ? FrontierTier::kCamera : FrontierTier::kLidar;
      } else if (auto pit = pending_.find(c.key); pit != pending_.end()) {
        v->recorded = pit->second.tier;
      }
    }
    if (inserted || v->normal_support < refine_until) estimateNormal(sv, sensor, *v);
    upd_.push_back(sv);
    upd_old_.push_back(inserted ? 0 : 1);
    if (!inserted) ++st.old_voxels;
  }
  st.updated_voxels = upd_.size();
}

void FrontierDetector::estimateNormal(const ScanVoxel& sv, const core::Vec3& sensor_pos, ObsVoxel& v) const {
  // PCA over the scan points of the 3x3x3 voxel neighbourhood, moments shifted to this
  // voxel's centre; the eigenvector of the smallest eigenvalue, oriented towards the sensor.
  const core::Vec3i idx = VoxelGridSpec::unpack(sv.key);
  double n = 0;
  core::Vec3 s = core::Vec3::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const ScanCell* c = findCell(VoxelGridSpec::pack(idx + core::Vec3i(dx, dy, dz)));
        if (c == nullptr) continue;
        const core::Vec3 o = core::Vec3(dx, dy, dz) * spec_.size_m;
        const core::Vec3 cs(c->s[0], c->s[1], c->s[2]);
        Eigen::Matrix3d css;
        css << c->ss[0], c->ss[1], c->ss[2], c->ss[1], c->ss[3], c->ss[4], c->ss[2], c->ss[4], c->ss[5];
        const double cn = c->count;
        // sum (d + o)(d + o)^T = css + o cs^T + cs o^T + n o o^T
        ss += css + o * cs.transpose() + cs * o.transpose() + cn * o * o.transpose();
        s += cs + cn * o;
        n += cn;
      }
    }
  }
  const core::Vec3 to_sensor = (sensor_pos - sv.center).normalized();
  const int support = static_cast<int>(n);
  if (support < cfg_.normal_min_points) {
    if (v.normal_support == 0) v.setNormal(to_sensor);  // fallback: face the sensor
    return;
  }
  if (support <= v.normal_support) return;
  const core::Vec3 mean = s / n;
  const Eigen::Matrix3d cov = ss / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  core::Vec3 normal = es.eigenvectors().col(0);
  if (!normal.allFinite() || normal.norm() < 0.5) return;
  normal.normalize();
  if (normal.dot(to_sensor) < 0) normal = -normal;
  v.setNormal(normal);
  v.normal_support = static_cast<std::uint8_t>(std::min(support, 255));
}

// ------------------------------------------------------------------------------------------
// Line 2: UpdateObservationbyCur. The scan itself proves visibility: no raycast.

void FrontierDetector::UpdateObservationbyCur(const SensorPoses& cur, FrontierStats& st) {
  rem_.clear();
  const double r_lidar = cfg_.lidar.good_range_m;
  for (std::size_t i = 0; i < upd_.size(); ++i) {
    const ScanVoxel& sv = upd_[i];
    ObsVoxel& v = *sv.obs;
    // LiDAR: the point was measured, so it is in the LiDAR's FoV and visible; only the range
    // decides (the nearest return inside the voxel).
    if (sv.min_range <= r_lidar) v.lidar = Quality::kGood;
    // Camera: FoV + range at the current camera pose, and the facing constraint.
    double d_cam = 0;
    const bool in_fov = camera_model_.inFovAndRange(cur.camera, sv.center, &d_cam);
    const core::Vec3 n = v.normal();
    if (in_fov && camera_model_.facing(cur.camera.position, sv.center, n)) {
      v.camera = Quality::kGood;
    }
    if (!v.wellObserved()) rem_.push_back(i);
  }
  st.remaining_after_current = rem_.size();
}

// ------------------------------------------------------------------------------------------
// Lines 3-8: history inference.

bool FrontierDetector::SearchLocalHistory(const core::Vec3& p_w, const ObsVoxel& v,
                                          std::vector<std::uint32_t>& out) const {
  out.clear();
  if (cfg_.mode == FrontierMode::kGlobalMap) return false;  // F_global keeps everything in M_obs
  const std::size_t n = hist_.size();
  if (v.hist_checked >= n) return false;
  const double offset = std::max(cfg_.lidar_in_body.position.norm(), cfg_.camera_in_body.position.norm());
  const double r = (v.lidar != Quality::kGood ? cfg_.lidar.good_range_m : cfg_.camera.good_range_m) + offset;
  const std::size_t fresh = n - v.hist_checked;
  if (fresh <= 64) {
    // Only the poses appended since this voxel's last check: scan them directly.
    std::vector<std::pair<double, std::uint32_t>> cand;
    for (std::uint32_t i = v.hist_checked; i < n; ++i) {
      const double d2 = (hist_.position(i) - p_w).squaredNorm();
      if (d2 <= r * r) cand.emplace_back(d2, i);
    }
    std::sort(cand.begin(), cand.end());
    for (const auto& c : cand) out.push_back(c.second);
  } else {
    hist_.radiusSearch(p_w, r, out);  // nearest first
    if (v.hist_checked > 0) {
      out.erase(std::remove_if(out.begin(), out.end(), [&](std::uint32_t i) { return i < v.hist_checked; }),
                out.end());
    }
  }
  return !out.empty();
}

bool FrontierDetector::UpdateObservationbyHis(const core::Vec3& p_w, ObsVoxel& v,
                                              const std::vector<std::uint32_t>& nbr,
                                              const core::OccupancyQuery& grid, FrontierStats& st) const {
  const core::Vec3 n = v.normal();
  int raycasts = 0;
  bool improved = false;
  auto visible = [&](const core::Vec3& sensor_pos) {
    const core::Vec3 to_s = sensor_pos - p_w;
    const double len = to_s.norm();
    const core::Vec3 end = len > cfg_.occlusion_backoff_m ? core::Vec3(p_w + to_s * (cfg_.occlusion_backoff_m / len))
                                                          : sensor_pos;
    ++raycasts;
    ++st.history_raycasts;
    return grid.lineFree(sensor_pos, end, false);
  };
  for (const std::uint32_t idx : nbr) {
    const bool need_l = v.lidar != Quality::kGood, need_c = v.camera != Quality::kGood;
    if (!need_l && !need_c) break;
    if (raycasts >= cfg_.max_history_raycasts) break;
    ++st.history_candidates;
    const SensorPoses ps = posesFromBody(hist_.pose(idx));
    double d_l = 0, d_c = 0;
    const bool ok_l = need_l && lidar_model_.inFovAndRange(ps.lidar, p_w, &d_l) &&
                      lidar_model_.facing(ps.lidar.position, p_w, n);
    const bool ok_c = need_c && camera_model_.inFovAndRange(ps.camera, p_w, &d_c) &&
                      camera_model_.facing(ps.camera.position, p_w, n);
    if (!ok_l && !ok_c) continue;
    const bool same_origin = (ps.lidar.position - ps.camera.position).squaredNorm() < 1e-12;
    if (same_origin) {
      if (!visible(ps.lidar.position)) continue;
      if (ok_l) v.lidar = Quality::kGood;
      if (ok_c) v.camera = Quality::kGood;
      improved = true;
    } else {
      if (ok_l && visible(ps.lidar.position)) {
        v.lidar = Quality::kGood;
        improved = true;
      }
      if (ok_c && raycasts < cfg_.max_history_raycasts && visible(ps.camera.position)) {
        v.camera = Quality::kGood;
        improved = true;
      }
    }
  }
  return improved;
}

void FrontierDetector::MarkPtFrontier(ObsVoxel& v) {
  if (v.lidar != Quality::kGood) v.lidar = Quality::kFrontier;
  if (v.camera != Quality::kGood) v.camera = Quality::kFrontier;
}

void FrontierDetector::evaluateHistory(VoxelKey key, ObsVoxel& v, const core::OccupancyQuery& grid,
                                       FrontierStats& st) {
  const core::Vec3 c = spec_.center(key);
  if (SearchLocalHistory(c, v, nbr_scratch_)) UpdateObservationbyHis(c, v, nbr_scratch_, grid, st);
  v.hist_checked = static_cast<std::uint32_t>(hist_.size());
}

// ------------------------------------------------------------------------------------------
// Line 9: ObtainUpdateFrontier. New frontier voxels (tier changed into a frontier tier) and
// their AABB; clustered voxels that are now good or changed tier are scheduled for removal.

core::Aabb FrontierDetector::ObtainUpdateFrontier(FrontierStats& st) {
  core::Aabb b_upd;
  for (std::size_t i = 0; i < upd_.size() + nearby_changed_.size(); ++i) {
    const ScanVoxel& sv = i < upd_.size() ? upd_[i] : nearby_changed_[i - upd_.size()];
    ObsVoxel& v = *sv.obs;
    const FrontierTier tier = tierOf(v, sv.center);
    if (tier == v.recorded) continue;
    if (v.recorded != FrontierTier::kNone) {
      if (auto it = owner_.find(sv.key); it != owner_.end()) {
        to_remove_[it->second].push_back(sv.key);
      } else {
        pending_.erase(sv.key);
      }
      ++st.resolved_frontiers;
    }
    v.recorded = tier;
    if (tier != FrontierTier::kNone) {
      frt_.push_back(FrtVoxel{sv.key, sv.center, v.normal(), tier});
      b_upd.extend(sv.center);
    }
  }
  st.new_frontiers = frt_.size();
  return b_upd;
}

void FrontierDetector::removeVoxelsFromClusters(FrontierStats& st) {
  for (auto& [id, keys] : to_remove_) {
    auto it = clusters_.find(id);
    if (it == clusters_.end()) continue;
    Cluster& c = it->second;
    std::unordered_set<VoxelKey> gone(keys.begin(), keys.end());
    Cluster kept;
    kept.fc.id = c.fc.id;
    kept.fc.type = c.fc.type;
    for (std::size_t i = 0; i < c.keys.size(); ++i) {
      if (gone.count(c.keys[i]) != 0) {
        owner_.erase(c.keys[i]);
        continue;
      }
      kept.keys.push_back(c.keys[i]);
      for (int k = 0; k < 3; ++k) {
        kept.fc.voxels_w.push_back(c.fc.voxels_w[3 * i + k]);
        kept.fc.normals_w.push_back(c.fc.normals_w[3 * i + k]);
      }
    }
    if (static_cast<int>(kept.keys.size()) < cfg_.min_cluster_voxels) {
      c = std::move(kept);
      eraseCluster(id, true);
    } else {
      rebuildClusterSummary(kept);
      c = std::move(kept);
      changed_ids_.push_back(id);
      ++st.clusters_modified;
    }
  }
}

void FrontierDetector::eraseCluster(std::uint32_t id, bool to_pending) {
  auto it = clusters_.find(id);
  if (it == clusters_.end()) return;
  const Cluster& c = it->second;
  const FrontierTier tier = c.fc.type == core::FrontierType::kCamera ? FrontierTier::kCamera : FrontierTier::kLidar;
  for (std::size_t i = 0; i < c.keys.size(); ++i) {
    owner_.erase(c.keys[i]);
    if (to_pending) pending_[c.keys[i]] = Pending{clusterNormal(c.fc, i).cast<float>(), tier};
  }
  clusters_.erase(it);
  removed_ids_.push_back(id);
}

// ------------------------------------------------------------------------------------------
// Line 10: ResetOldFrtCluster. Clusters whose AABB intersects B_upd (grown by the clustering
// neighbourhood so that adjacent new voxels can merge) are reset; their voxels still in the
// frontier state form P_box. Pending voxels inside the box join P_box as well.

void FrontierDetector::ResetOldFrtCluster(const core::Aabb& b_upd, FrontierStats& st) {
  if (b_upd.empty()) return;
  std::vector<std::uint32_t> reset;
  if (cfg_.single_update_box) {
    core::Aabb box = b_upd;
    box.min.array() -= cfg_.cluster_neighbor_radius_m;
    box.max.array() += cfg_.cluster_neighbor_radius_m;
    for (const auto& [id, c] : clusters_) {
      if (c.fc.box_w.intersects(box)) reset.push_back(id);
    }
    for (auto it = pending_.begin(); it != pending_.end();) {
      const core::Vec3 ctr = spec_.center(it->first);
      if (box.contains(ctr)) {
        box_.push_back(FrtVoxel{it->first, ctr, it->second.normal.cast<double>(), it->second.tier});
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  } else {
    if (cfg_.grow_clusters_in_place) GrowClustersInPlace(st);
    // B_upd as the union of the new voxels' neighbourhoods; pending voxels are pulled in
    // transitively (a small group grows into a cluster as its neighbours appear).
    std::vector<VoxelKey> work;
    work.reserve(frt_.size());
    for (const FrtVoxel& f : frt_) work.push_back(f.key);
    while (!work.empty()) {
      const VoxelKey key = work.back();
      work.pop_back();
      const core::Vec3i ci = VoxelGridSpec::unpack(key);
      for (const core::Vec3i& o : offsets_) {
        const VoxelKey nk = VoxelGridSpec::pack(ci + o);
        if (!cfg_.grow_clusters_in_place) {
          if (auto it = owner_.find(nk); it != owner_.end()) reset.push_back(it->second);
        }
        if (auto pit = pending_.find(nk); pit != pending_.end()) {
          box_.push_back(FrtVoxel{nk, spec_.center(nk), pit->second.normal.cast<double>(), pit->second.tier});
          pending_.erase(pit);
          work.push_back(nk);
        }
      }
    }
    std::sort(reset.begin(), reset.end());
    reset.erase(std::unique(reset.begin(), reset.end()), reset.end());
  }
  for (const std::uint32_t id : reset) {
    const Cluster& c = clusters_.at(id);
    const FrontierTier tier = c.fc.type == core::FrontierType::kCamera ? FrontierTier::kCamera : FrontierTier::kLidar;
    for (std::size_t i = 0; i < c.keys.size(); ++i) {
      const ObsVoxel* v = obs_.find(c.keys[i]);
      if (v != nullptr && v->recorded != tier) continue;  // already re-tiered in this scan
      box_.push_back(FrtVoxel{c.keys[i], clusterVoxel(c.fc, i), clusterNormal(c.fc, i), tier});
    }
    eraseCluster(id, false);
    ++st.reset_clusters;
  }
  st.box_voxels = box_.size();
}

void FrontierDetector::GrowClustersInPlace(FrontierStats& st) {
  const double cos_dev = std::cos(cfg_.cluster_max_normal_dev_deg * M_PI / 180.0);
  const double ext2 = cfg_.cluster_max_extent_m * cfg_.cluster_max_extent_m;
  std::vector<std::uint32_t> grown;
  std::vector<FrtVoxel> rest;
  rest.reserve(frt_.size());
  for (const FrtVoxel& f : frt_) {
    const core::Vec3i ci = VoxelGridSpec::unpack(f.key);
    std::uint32_t target = 0;
    for (const core::Vec3i& o : offsets_) {
      const VoxelKey nk = VoxelGridSpec::pack(ci + o);
      auto it = owner_.find(nk);
      if (it == owner_.end()) continue;
      const Cluster& c = clusters_.at(it->second);
      if (c.fc.type != toType(f.tier)) continue;
      const ObsVoxel* nv = obs_.find(nk);
      const core::Vec3 nn = nv != nullptr ? nv->normal() : c.fc.normal_w;
      const double d = cfg_.cluster_lambda1 * (f.center - spec_.center(nk)).norm() - cfg_.cluster_lambda2 * f.normal.dot(nn);
      if (d > cfg_.cluster_threshold || f.normal.dot(c.fc.normal_w) < cos_dev ||
          (f.center - c.fc.centroid_w).squaredNorm() > ext2) {
        continue;
      }
      target = it->second;
      break;
    }
    if (target == 0) {
      rest.push_back(f);
      continue;
    }
    Cluster& c = clusters_.at(target);
    c.keys.push_back(f.key);
    for (int k = 0; k < 3; ++k) {
      c.fc.voxels_w.push_back(static_cast<float>(f.center[k]));
      c.fc.normals_w.push_back(static_cast<float>(f.normal[k]));
    }
    owner_[f.key] = target;
    grown.push_back(target);
    ++st.grown_in_place;
  }
  std::sort(grown.begin(), grown.end());
  grown.erase(std::unique(grown.begin(), grown.end()), grown.end());
  for (const std::uint32_t id : grown) {
    rebuildClusterSummary(clusters_.at(id));
    changed_ids_.push_back(id);
    ++st.clusters_modified;
  }
  frt_.swap(rest);
}

// ------------------------------------------------------------------------------------------
// Line 11: ReCheckObservation. P_box voxels near the robot (and in M_obs, i.e. in the window)
// are re-evaluated: against the current pose with a raycast (they are not in this scan, so
// nothing proves visibility) and against history poses added since their last check.

bool FrontierDetector::surfaceInGrid(const core::Vec3& c, const core::OccupancyQuery& grid) const {
  if (grid.isOccupied(c)) return true;
  const double q = 0.25 * spec_.size_m;
  for (int i = 0; i < 8; ++i) {
    const core::Vec3 o((i & 1) ? q : -q, (i & 2) ? q : -q, (i & 4) ? q : -q);
    if (grid.isOccupied(c + o)) return true;
  }
  return false;
}

// The LiDAR part needs the map to hold the surface: a voxel in the LiDAR's view that no
// return of this scan hit is a surface the map lost or a pattern gap, not one seen well. The
// camera part does not (as the history raycasts do not): the voxel's own returns are the
// surface, and a low one the LiDAR met a few times from far (beyond 11 m from 2.1 m under its
// -7 deg beam) is often no occupied map cell (2 hits per cell to occupy). With the guard on
// the camera too, 155 048 of the garage's 218 557 in-view camera re-checks in 400 s stopped
// there (s13-diag-garage); the ground truth saw 4160 of the 5084 low camera-frontier voxels
// left at 1500 s (s12-lv-garage-s1) from a pose of the flight within 5 m (docs/results.md).
FrontierDetector::RaycastOutcome FrontierDetector::evaluateCurrentWithRaycast(const SensorPoses& cur,
                                                                             const core::Vec3& c, ObsVoxel& v,
                                                                             const core::OccupancyQuery& grid) const {
  const core::Vec3 n = v.normal();
  double d_l = 0, d_c = 0;
  bool ok_l = v.lidar != Quality::kGood && lidar_model_.inFovAndRange(cur.lidar, c, &d_l) &&
              lidar_model_.facing(cur.lidar.position, c, n);
  const bool ok_c = v.camera != Quality::kGood && camera_model_.inFovAndRange(cur.camera, c, &d_c) &&
                    camera_model_.facing(cur.camera.position, c, n);
  if (!ok_l && !ok_c) return RaycastOutcome::kOutOfView;
  if (ok_l && !surfaceInGrid(c, grid)) {
    if (!ok_c) return RaycastOutcome::kNotInGrid;
    ok_l = false;
  }
  auto visible = [&](const core::Vec3& s) {
    const core::Vec3 to_s = s - c;
    const double len = to_s.norm();
    const core::Vec3 end = len > cfg_.occlusion_backoff_m ? core::Vec3(c + to_s * (cfg_.occlusion_backoff_m / len)) : s;
    return grid.lineFree(s, end, false);
  };
  bool improved = false;
  const bool lidar_visible = ok_l && visible(cur.lidar.position);
  if (lidar_visible) {
    v.lidar = Quality::kGood;
    improved = true;
  }
  const bool same_origin = (cur.lidar.position - cur.camera.position).squaredNorm() < 1e-12;
  if (ok_c && ((same_origin && ok_l) ? lidar_visible : visible(cur.camera.position))) {
    v.camera = Quality::kGood;
    improved = true;
  }
  return improved ? RaycastOutcome::kImproved : RaycastOutcome::kOccluded;
}

bool FrontierDetector::nearbyCheckDue(const SensorPoses& cur) {
  if (!cfg_.recheck_nearby_clusters || clusters_.empty()) return false;
  if (last_nearby_check_) {
    const double d = (last_nearby_check_->position - cur.body.position).norm();
    const double a = last_nearby_check_->orientation.angularDistance(cur.body.orientation);
    if (d < cfg_.history_min_dist_m && a < cfg_.history_min_angle_deg * M_PI / 180.0) return false;
  }
  last_nearby_check_ = cur.body;
  return true;
}

// f(cluster, voxel index, voxel centre) for every voxel of a camera-frontier cluster within
// r_camera of the camera at s, clusters in L_clu's order.
template <typename F>
void FrontierDetector::forEachNearbyCameraVoxel(const core::Vec3& s, F&& f) const {
  const double r2 = cfg_.camera.good_range_m * cfg_.camera.good_range_m;
  for (const auto& [id, c] : clusters_) {
    if (c.fc.type != core::FrontierType::kCamera) continue;
    const core::Vec3 nearest = s.cwiseMax(c.fc.box_w.min).cwiseMin(c.fc.box_w.max);
    if ((nearest - s).squaredNorm() > r2) continue;
    for (std::size_t i = 0; i < c.keys.size(); ++i) {
      const core::Vec3 ctr = clusterVoxel(c.fc, i);
      if ((ctr - s).squaredNorm() <= r2) f(c, i, ctr);
    }
  }
}

// M_obs forgets what leaves the window, L_clu does not: a camera-frontier voxel seen from far,
// left behind and come back to is in a cluster but not in M_obs, and a low one the LiDAR does
// not hit again from close by (under its -7 deg beam) was never re-checked. Such voxels within
// r_camera re-enter M_obs with their cluster's normal and tier and are checked against the
// history (every pose: their earlier check went with them) and then, in RecheckNearbyClusters,
// against the current pose.
void FrontierDetector::ReadmitNearbyClusterVoxels(const SensorPoses& cur, const core::OccupancyQuery& grid,
                                                  FrontierStats& st) {
  readmitted_changed_.clear();
  if (!nearby_due_ || cfg_.mode != FrontierMode::kLocalHistory) return;
  forEachNearbyCameraVoxel(cur.camera.position, [&](const Cluster& c, std::size_t i, const core::Vec3& ctr) {
    if (!grid.inWindow(ctr) || obs_.find(c.keys[i]) != nullptr) return;
    ObsVoxel& v = *obs_.emplace(c.keys[i]).first;
    v.setNormal(clusterNormal(c.fc, i));
    v.lidar = ctr.z() >= lidar_floor_z_m_ ? Quality::kGood : Quality::kFrontier;
    v.camera = Quality::kFrontier;
    v.recorded = FrontierTier::kCamera;
    v.hist_checked = 0;
    ++st.nearby_readmitted;
    evaluateHistory(c.keys[i], v, grid, st);
    if (tierOf(v, ctr) != v.recorded) {
      readmitted_changed_.push_back(c.keys[i]);
      ++st.readmitted_by_history;
    }
  });
}

// Extension (FrontierConfig::recheck_nearby_clusters): in-place re-check of clusters within
// good range of the robot, against the current pose with a raycast. Changed voxels go through
// ObtainUpdateFrontier like scan voxels (cluster shrinks; a tier change re-clusters the voxel).
void FrontierDetector::RecheckNearbyClusters(const SensorPoses& cur, const core::OccupancyQuery& grid,
                                             FrontierStats& st) {
  nearby_changed_.clear();
  for (const VoxelKey k : readmitted_changed_) {
    if (ObsVoxel* v = obs_.find(k)) nearby_changed_.push_back(ScanVoxel{k, v, spec_.center(k), 0.0, 0});
  }
  if (!nearby_due_) return;
  forEachNearbyCameraVoxel(cur.camera.position, [&](const Cluster& c, std::size_t i, const core::Vec3& ctr) {
    ObsVoxel* v = obs_.find(c.keys[i]);
    // Outside the window (ReadmitNearbyClusterVoxels re-entered the rest), or no longer a camera
    // frontier (a re-entered voxel the history's camera saw: in nearby_changed_ already).
    if (v == nullptr || v->camera == Quality::kGood) return;
    ++st.nearby_rechecked;
    switch (evaluateCurrentWithRaycast(cur, ctr, *v, grid)) {
      case RaycastOutcome::kImproved:
        nearby_changed_.push_back(ScanVoxel{c.keys[i], v, ctr, 0.0, 0});
        ++st.nearby_resolved;
        break;
      case RaycastOutcome::kOutOfView: ++st.nearby_out_of_view; break;
      case RaycastOutcome::kNotInGrid: ++st.nearby_not_in_grid; break;
      case RaycastOutcome::kOccluded: ++st.nearby_occluded; break;
    }
  });
}

void FrontierDetector::ReCheckObservation(const SensorPoses& cur, const core::OccupancyQuery& grid,
                                          FrontierStats& st) {
  const double r2 = cfg_.recheck_radius_m * cfg_.recheck_radius_m;
  for (FrtVoxel& b : box_) {
    ObsVoxel* v = obs_.find(b.key);
    if (v == nullptr || (b.center - cur.body.position).squaredNorm() > r2 || !grid.inWindow(b.center)) {
      frt_.push_back(b);  // far away / outside the window: stays as it is
      continue;
    }
    ++st.rechecked_voxels;
    evaluateCurrentWithRaycast(cur, b.center, *v, grid);
    if (!v->wellObserved()) evaluateHistory(b.key, *v, grid, st);
    if (!v->wellObserved()) MarkPtFrontier(*v);
    const FrontierTier tier = tierOf(*v, b.center);
    v->recorded = tier;
    if (tier == FrontierTier::kNone) {
      ++st.recheck_resolved;
      continue;
    }
    b.tier = tier;
    frt_.push_back(b);
  }
}

// ------------------------------------------------------------------------------------------
// Line 12: ClusterFrt. Region growing over P_frt + P_old with the normal-aware metric
// d = lambda1 |p_i - p_j| - lambda2 n_i.n_j <= threshold, same tier only, bounded by the
// seed-normal deviation and the cluster extent.

void FrontierDetector::ClusterFrt(FrontierStats& st) {
  st.clustered_voxels = frt_.size();
  if (frt_.empty()) return;
  std::sort(frt_.begin(), frt_.end(), [](const FrtVoxel& a, const FrtVoxel& b) { return a.key < b.key; });
  frt_.erase(std::unique(frt_.begin(), frt_.end(), [](const FrtVoxel& a, const FrtVoxel& b) { return a.key == b.key; }),
             frt_.end());
  // Flat open-addressing index key -> item (keys use 63 bits, so ~0 marks an empty slot).
  constexpr VoxelKey kEmpty = ~VoxelKey{0};
  std::size_t cap = 64;
  while (cap < 2 * frt_.size()) cap <<= 1;
  std::vector<std::pair<VoxelKey, std::uint32_t>> table(cap, {kEmpty, 0});
  const std::size_t tmask = cap - 1;
  for (std::uint32_t i = 0; i < frt_.size(); ++i) {
    std::size_t h = mix64(frt_[i].key) & tmask;
    while (table[h].first != kEmpty) h = (h + 1) & tmask;
    table[h] = {frt_[i].key, i};
  }
  auto lookup = [&](VoxelKey key) -> std::int64_t {
    for (std::size_t h = mix64(key) & tmask;; h = (h + 1) & tmask) {
      if (table[h].first == key) return table[h].second;
      if (table[h].first == kEmpty) return -1;
    }
  };

  const std::vector<core::Vec3i>& offsets = offsets_;
  const double cos_dev = std::cos(cfg_.cluster_max_normal_dev_deg * M_PI / 180.0);
  const double ext2 = cfg_.cluster_max_extent_m * cfg_.cluster_max_extent_m;
  // Seeds in order of local planarity (mean normal agreement with the neighbours, like
  // curvature-ordered region growing): a seed inside a face, not on an edge, so that the
  // seed-normal bound separates the faces of a corner.
  // Each voxel's neighbours (indices into frt_, in the order of offsets), looked up once for
  // both passes.
  std::vector<std::uint32_t> nb_begin(frt_.size() + 1, 0), nb;
  nb.reserve(frt_.size() * 8);
  std::vector<double> agreement(frt_.size(), 0.0);
  for (std::uint32_t i = 0; i < frt_.size(); ++i) {
    const core::Vec3i ci = VoxelGridSpec::unpack(frt_[i].key);
    double sum = 0;
    int cnt = 0;
    for (const core::Vec3i& o : offsets) {
      const std::int64_t j = lookup(VoxelGridSpec::pack(ci + o));
      if (j < 0) continue;
      nb.push_back(static_cast<std::uint32_t>(j));
      sum += frt_[i].normal.dot(frt_[static_cast<std::size_t>(j)].normal);
      ++cnt;
    }
    nb_begin[i + 1] = static_cast<std::uint32_t>(nb.size());
    agreement[i] = cnt > 0 ? sum / cnt + 1e-3 * std::min(cnt, 26) : -1.0;
  }
  std::vector<std::uint32_t> order(frt_.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return agreement[a] > agreement[b]; });

  std::vector<std::uint8_t> visited(frt_.size(), 0);
  std::vector<const FrtVoxel*> members;
  std::deque<std::uint32_t> queue;
  for (const std::uint32_t s : order) {
    if (visited[s]) continue;
    visited[s] = 1;
    const FrtVoxel& seed = frt_[s];
    members.clear();
    queue.clear();
    queue.push_back(s);
    while (!queue.empty()) {
      const std::uint32_t ci = queue.front();
      const FrtVoxel& cur = frt_[ci];
      queue.pop_front();
      members.push_back(&cur);
      for (std::uint32_t n = nb_begin[ci]; n < nb_begin[ci + 1]; ++n) {
        const std::uint32_t ju = nb[n];
        if (visited[ju]) continue;
        const FrtVoxel& nbv = frt_[ju];
        if (nbv.tier != seed.tier) continue;
        const double d = cfg_.cluster_lambda1 * (cur.center - nbv.center).norm() - cfg_.cluster_lambda2 * cur.normal.dot(nbv.normal);
        if (d > cfg_.cluster_threshold) continue;
        if (nbv.normal.dot(seed.normal) < cos_dev) continue;
        if ((nbv.center - seed.center).squaredNorm() > ext2) continue;
        visited[ju] = 1;
        queue.push_back(ju);
      }
    }
    if (static_cast<int>(members.size()) >= cfg_.min_cluster_voxels) {
      createCluster(members, seed.tier);
      ++st.clusters_added;
    } else {
      for (const FrtVoxel* m : members) pending_[m->key] = Pending{m->normal.cast<float>(), m->tier};
    }
  }
}

std::uint32_t FrontierDetector::createCluster(const std::vector<const FrtVoxel*>& members, FrontierTier tier) {
  Cluster c;
  c.fc.id = next_cluster_id_++;
  c.fc.type = toType(tier);
  c.keys.reserve(members.size());
  c.fc.voxels_w.reserve(3 * members.size());
  c.fc.normals_w.reserve(3 * members.size());
  for (const FrtVoxel* m : members) {
    c.keys.push_back(m->key);
    for (int k = 0; k < 3; ++k) {
      c.fc.voxels_w.push_back(static_cast<float>(m->center[k]));
      c.fc.normals_w.push_back(static_cast<float>(m->normal[k]));
    }
    owner_[m->key] = c.fc.id;
    pending_.erase(m->key);
  }
  rebuildClusterSummary(c);
  const std::uint32_t id = c.fc.id;
  clusters_.emplace(id, std::move(c));
  changed_ids_.push_back(id);
  return id;
}

void FrontierDetector::rebuildClusterSummary(Cluster& c) const {
  core::FrontierCluster& fc = c.fc;
  fc.box_w = core::Aabb{};
  core::Vec3 sum = core::Vec3::Zero(), nsum = core::Vec3::Zero();
  const std::size_t n = fc.size();
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec3 p = clusterVoxel(fc, i);
    fc.box_w.extend(p);
    sum += p;
    nsum += clusterNormal(fc, i);
  }
  fc.centroid_w = n > 0 ? core::Vec3(sum / static_cast<double>(n)) : core::Vec3::Zero();
  fc.normal_w = nsum.norm() > 1e-6 ? core::Vec3(nsum.normalized())
                                   : (n > 0 ? core::Vec3(clusterNormal(fc, 0).normalized()) : core::Vec3::UnitX());
}

// ------------------------------------------------------------------------------------------
// Queries

core::FrontierClusterDelta FrontierDetector::fullState(core::TimeNs stamp_ns) const {
  core::FrontierClusterDelta d;
  d.stamp_ns = stamp_ns;
  d.seq = seq_;
  d.version = version_;
  d.full_state = true;
  d.changed.reserve(clusters_.size());
  for (const auto& [id, c] : clusters_) d.changed.push_back(c.fc);
  d.total_clusters = static_cast<std::uint32_t>(clusters_.size());
  return d;
}

void FrontierDetector::restoreState(const core::FrontierClusterDelta& state) {
  if (processed_scan_) throw std::logic_error("FrontierDetector::restoreState: scans were already processed");
  if (!state.full_state) throw std::invalid_argument("FrontierDetector::restoreState: not a full state (full_state = false)");
  std::map<std::uint32_t, Cluster> clusters;
  std::unordered_map<VoxelKey, std::uint32_t> owner;
  std::uint32_t max_id = 0;
  for (const core::FrontierCluster& fc : state.changed) {
    if (fc.id == 0 || clusters.count(fc.id) != 0)
      throw std::invalid_argument("FrontierDetector::restoreState: cluster id " + std::to_string(fc.id) + " is 0 or repeated");
    if (fc.voxels_w.size() % 3 != 0 || fc.normals_w.size() != fc.voxels_w.size())
      throw std::invalid_argument("FrontierDetector::restoreState: cluster " + std::to_string(fc.id) +
                                  " has voxel/normal arrays of mismatched length");
    Cluster c;
    c.fc = fc;
    for (std::size_t i = 0; i < fc.size(); ++i) {
      const core::Vec3 p = clusterVoxel(fc, i);
      if (!p.allFinite()) throw std::invalid_argument("FrontierDetector::restoreState: cluster " + std::to_string(fc.id) + " holds a non-finite voxel");
      const VoxelKey k = VoxelGridSpec::pack(spec_.index(p));
      c.keys.push_back(k);
      owner[k] = fc.id;
    }
    max_id = std::max(max_id, fc.id);
    clusters.emplace(fc.id, std::move(c));
  }
  clusters_ = std::move(clusters);
  owner_ = std::move(owner);
  pending_.clear();
  next_cluster_id_ = std::max(next_cluster_id_, max_id + 1);
  version_ = std::max(version_, state.version);
  seq_ = std::max(seq_, state.seq);
}

std::size_t FrontierDetector::restoreHistory(const std::vector<core::Pose>& poses) {
  if (processed_scan_) throw std::logic_error("FrontierDetector::restoreHistory: scans were already processed");
  std::size_t n = 0;
  for (const core::Pose& p : poses) n += hist_.append(p) ? 1 : 0;
  return n;
}

const core::FrontierCluster* FrontierDetector::cluster(std::uint32_t id) const {
  auto it = clusters_.find(id);
  return it == clusters_.end() ? nullptr : &it->second.fc;
}

std::vector<std::uint32_t> FrontierDetector::clusterIds() const {
  std::vector<std::uint32_t> ids;
  ids.reserve(clusters_.size());
  for (const auto& [id, c] : clusters_) ids.push_back(id);
  return ids;
}

FrontierTier FrontierDetector::frontierTierAt(const core::Vec3& p_w) const {
  const VoxelKey key = VoxelGridSpec::pack(spec_.index(p_w));
  if (auto it = owner_.find(key); it != owner_.end()) {
    return clusters_.at(it->second).fc.type == core::FrontierType::kCamera ? FrontierTier::kCamera : FrontierTier::kLidar;
  }
  if (auto it = pending_.find(key); it != pending_.end()) return it->second.tier;
  return FrontierTier::kNone;
}

FrontierMemory FrontierDetector::memory() const {
  FrontierMemory m;
  m.obs_map_bytes = obs_.memoryBytes();
  m.hist_tree_bytes = hist_.treeMemoryBytes();
  m.hist_orientation_bytes = hist_.orientationMemoryBytes();
  std::size_t q = 0;
  for (const auto& [id, c] : clusters_) {
    q += sizeof(Cluster) + 48 /* map node */ + c.keys.capacity() * sizeof(VoxelKey) +
         (c.fc.voxels_w.capacity() + c.fc.normals_w.capacity()) * sizeof(float);
  }
  constexpr std::size_t kOwnerNode = 32, kPendingNode = 48;  // node allocations incl. malloc header
  q += owner_.bucket_count() * sizeof(void*) + owner_.size() * kOwnerNode;
  q += pending_.bucket_count() * sizeof(void*) + pending_.size() * kPendingNode;
  m.cluster_queue_bytes = q;
  return m;
}

}  // namespace slider::frontier
