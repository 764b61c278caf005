#pragma once
// The frontier YAML's detector keys -> FrontierConfig: shared by the node and frontier_probe
// (--config / --set), so the probe replays a flight with the detector the node ran.
#include <string>

#include "slider/frontier/frontier_config.h"
#include "slider/node/config.h"

namespace slider::frontier {

// `c` is the component's section (config/frontier.yaml's `frontier:`). Keys absent keep cfg's
// values; the node's own keys (full_state_period_s, max_pending_scans, checkpoint) are not read.
inline void readDetectorConfig(const config::Section& c, FrontierConfig& cfg) {
  std::string mode = cfg.mode == FrontierMode::kGlobalMap ? "global" : "local";
  c.getChoice("mode", mode, {"local", "global"});
  cfg.mode = mode == "global" ? FrontierMode::kGlobalMap : FrontierMode::kLocalHistory;
  c.get("voxel_size_m", cfg.voxel_size_m, {0.05, 2.0}, "m");
  c.get("max_range_m", cfg.max_range_m, {0.1, 100.0}, "m");
  auto lidar = c.section("lidar");
  lidar.get("good_range_m", cfg.lidar.good_range_m, {0.1, 100.0}, "m");
  lidar.get("min_elevation_deg", cfg.lidar.min_elevation_deg, {-90.0, 90.0}, "deg");
  lidar.get("max_elevation_deg", cfg.lidar.max_elevation_deg, {-90.0, 90.0}, "deg");
  auto cam = c.section("camera");
  cam.get("good_range_m", cfg.camera.good_range_m, {0.1, 100.0}, "m");
  cam.get("min_elevation_deg", cfg.camera.min_elevation_deg, {-90.0, 90.0}, "deg");
  cam.get("max_elevation_deg", cfg.camera.max_elevation_deg, {-90.0, 90.0}, "deg");
  cam.get("max_incidence_deg", cfg.camera_max_incidence_deg, {0.1, 90.0}, "deg");
  auto hist = c.section("history");
  hist.get("min_dist_m", cfg.history_min_dist_m, {0.01, 10.0}, "m");
  hist.get("min_angle_deg", cfg.history_min_angle_deg, {0.1, 180.0}, "deg");
  hist.get("max_raycasts", cfg.max_history_raycasts, {1, 100000});
  hist.get("occlusion_backoff_m", cfg.occlusion_backoff_m, {0.0, 2.0}, "m");
  auto cl = c.section("cluster");
  cl.get("lambda1", cfg.cluster_lambda1, {0.001, 100.0}, "1/m");
  cl.get("lambda2", cfg.cluster_lambda2, {0.0, 100.0});
  cl.get("threshold", cfg.cluster_threshold, {-100.0, 100.0});
  cl.get("neighbor_radius_m", cfg.cluster_neighbor_radius_m, {0.01, 5.0}, "m");
  cl.get("max_normal_dev_deg", cfg.cluster_max_normal_dev_deg, {0.1, 180.0}, "deg");
  cl.get("max_extent_m", cfg.cluster_max_extent_m, {0.1, 100.0}, "m");
  cl.get("min_voxels", cfg.min_cluster_voxels, {1, 100000}, "voxels");
  cl.get("single_update_box", cfg.single_update_box);
  cl.get("grow_in_place", cfg.grow_clusters_in_place);
  auto surf = c.section("surface");
  surf.get("max_normal_z", cfg.surface_max_normal_z, {0.0, 1.0});
  surf.get("min_z_m", cfg.surface_min_z_m, {-1e6, 1e6}, "m");
  surf.get("max_z_m", cfg.surface_max_z_m, {-1e6, 1e6}, "m");
  c.get("recheck_radius_m", cfg.recheck_radius_m, {0.0, 100.0}, "m");
  c.get("recheck_nearby_clusters", cfg.recheck_nearby_clusters);
  c.get("lowest_view_height_m", cfg.lowest_view_height_m, {-1e4, 1e4}, "m");
  c.get("lidar_reach_m", cfg.lidar_reach_m, {0.0, 100.0}, "m");
}

}  // namespace slider::frontier
