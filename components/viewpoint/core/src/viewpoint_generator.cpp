#include "slider/viewpoint/viewpoint_generator.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace slider::viewpoint {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

core::Vec3 voxelAt(const std::vector<float>& flat, std::size_t i) {
  return {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
}

// Template positions around the centroid, in template order.
std::vector<core::Vec3> templatePositions(const core::FrontierCluster& fc, const ViewpointConfig& cfg) {
  std::vector<core::Vec3> out;
  const core::Vec3 n = fc.normal_w.normalized();
  const core::Vec3 nh(n.x(), n.y(), 0.0);
  std::vector<core::Vec3> dirs;
  if (nh.norm() < 0.3) {
    // Floor / ceiling: walk around the centroid and lean along the normal.
    for (int k = 0; k < 8; ++k) {
      const double a = k * M_PI / 4.0;
      dirs.push_back((core::Vec3(std::cos(a), std::sin(a), 0.0) + n).normalized());
    }
  } else {
    for (double off_deg : cfg.azimuth_offsets_deg) {
      const Eigen::AngleAxisd rot(off_deg * kDegToRad, core::Vec3::UnitZ());
      dirs.push_back(rot * n);
    }
  }
  for (double h : cfg.height_offsets_m)
    for (double d : cfg.distances_m)
      for (const core::Vec3& dir : dirs) {
        core::Vec3 p = fc.centroid_w + d * dir + core::Vec3(0.0, 0.0, h);
        p.z() = std::clamp(p.z(), cfg.min_height_m, cfg.max_height_m);
        out.push_back(p);
      }
  return out;
}

}  // namespace

std::optional<std::string> checkCluster(const core::FrontierCluster& fc) {
  if (fc.voxels_w.empty()) return "empty cluster (no voxels)";
  if (fc.voxels_w.size() % 3 != 0) return "voxels_w length is not a multiple of 3";
  if (!fc.normals_w.empty() && fc.normals_w.size() != fc.voxels_w.size()) return "normals_w length differs from voxels_w";
  if (!core::allFinite(fc.centroid_w)) return "non-finite centroid";
  if (!core::allFinite(fc.normal_w) || fc.normal_w.norm() < 1e-6) return "non-finite or zero normal";
  for (float v : fc.voxels_w)
    if (!std::isfinite(v)) return "non-finite voxel coordinate";
  for (float v : fc.normals_w)
    if (!std::isfinite(v)) return "non-finite voxel normal";
  return std::nullopt;
}

std::uint32_t observableVoxels(const core::FrontierCluster& fc, const core::Vec3& p, const ViewpointConfig& cfg,
                               const core::OccupancyQuery& map, bool upper_bound_only, std::size_t* visibility_checks,
                               std::uint32_t stop_below) {
  const std::size_t n = fc.size();
  if (n == 0) return 0;
  const std::size_t stride = std::max<std::size_t>(1, (n + cfg.max_gain_samples - 1) / cfg.max_gain_samples);
  const bool has_normals = fc.normals_w.size() == fc.voxels_w.size();
  const double r2 = cfg.camera_range_m * cfg.camera_range_m;
  const double tan_min = std::tan(cfg.fov_min_deg * kDegToRad), tan_max = std::tan(cfg.fov_max_deg * kDegToRad);
  const std::size_t sampled = (n + stride - 1) / stride;
  auto scaled = [&](std::size_t visible) {
    return static_cast<std::uint32_t>(std::lround(static_cast<double>(visible) * static_cast<double>(n) /
                                                  static_cast<double>(sampled)));
  };
  // The sampled voxels in range, in the vertical FoV and facing p (at most max_gain_samples).
  thread_local std::vector<std::size_t> in_view;  // (each generation thread its own)
  in_view.clear();
  for (std::size_t i = 0; i < n; i += stride) {
    const core::Vec3 d = voxelAt(fc.voxels_w, i) - p;
    if (d.squaredNorm() > r2) continue;
    const double horiz = std::hypot(d.x(), d.y());
    if (d.z() < tan_min * horiz || d.z() > tan_max * horiz) continue;  // outside vertical FoV
    if (cfg.require_facing && has_normals && voxelAt(fc.normals_w, i).dot(-d) <= 0.0) continue;  // seen from behind
    in_view.push_back(i);
  }
  const std::size_t viewable = in_view.size();
  if (upper_bound_only || viewable == 0) return scaled(viewable);
  std::size_t visible = 0;
  for (std::size_t k = 0; k < viewable; ++k) {
    // Even with every voxel left visible the gain would stay under stop_below: out of the running.
    if (stop_below > 0 && scaled(visible + (viewable - k)) < stop_below) return scaled(visible);
    const std::size_t i = in_view[k];
    const core::Vec3 v = voxelAt(fc.voxels_w, i);
    // The voxel is an occupied surface cell: test the ray up to the free cell in front of it
    // (one cell out along its normal), else a ray entering the surface layer through a
    // neighbouring surface cell would count as occluded.
    const core::Vec3 target = has_normals ? core::Vec3(v + map.resolution() * voxelAt(fc.normals_w, i))
                                          : core::Vec3(v - map.resolution() * (v - p).normalized());
    if (visibility_checks) ++*visibility_checks;
    if (map.lineFree(p, target, false)) ++visible;
  }
  return scaled(visible);
}

std::vector<core::Viewpoint> generateViewpoints(const core::FrontierCluster& fc, const ViewpointConfig& cfg,
                                                const core::OccupancyQuery& map, GenerationStats* stats) {
  GenerationStats local;
  GenerationStats& st = stats ? *stats : local;
  struct Cand {
    core::Vec3 p;
    std::uint32_t bound;
    std::size_t order;
  };
  std::vector<Cand> cands;
  const std::vector<core::Vec3> positions = templatePositions(fc, cfg);
  st.candidates += positions.size();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (map.isInflated(positions[i])) {
      ++st.in_collision;
      continue;
    }
    const std::uint32_t bound = observableVoxels(fc, positions[i], cfg, map, true);
    if (bound < cfg.min_gain) {
      ++st.low_gain;
      continue;
    }
    cands.push_back({positions[i], bound, i});
  }
  // Best upper bound first: once the k-th best exact gain reaches the next bound, stop.
  std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.bound > b.bound; });
  std::vector<std::pair<core::Viewpoint, std::size_t>> best;  // (viewpoint, template order)
  const std::size_t k = cfg.viewpoints_per_cluster;
  for (const Cand& c : cands) {
    if (best.size() >= k && c.bound <= best.back().first.gain) break;
    // With k viewpoints kept, a gain under the k-th's can only be dropped again: its rays stop
    // as soon as it cannot reach it (the same k best).
    const std::uint32_t must_reach = best.size() >= k ? best.back().first.gain : 0;
    const std::uint32_t gain = observableVoxels(fc, c.p, cfg, map, false, &st.visibility_checks, must_reach);
    if (gain < must_reach) {
      ++st.outranked;
      continue;
    }
    if (gain < cfg.min_gain) {
      ++st.low_gain;
      continue;
    }
    core::Viewpoint vp;
    vp.position_w = c.p;
    vp.yaw_rad = std::atan2(fc.centroid_w.y() - c.p.y(), fc.centroid_w.x() - c.p.x());
    vp.cluster_id = fc.id;
    vp.gain = gain;
    best.emplace_back(vp, c.order);
    std::stable_sort(best.begin(), best.end(), [](const auto& a, const auto& b) {
      return a.first.gain != b.first.gain ? a.first.gain > b.first.gain : a.second < b.second;
    });
    if (best.size() > k) best.pop_back();
  }
  std::vector<core::Viewpoint> out;
  out.reserve(best.size());
  for (auto& b : best) out.push_back(b.first);
  return out;
}

}  // namespace slider::viewpoint
