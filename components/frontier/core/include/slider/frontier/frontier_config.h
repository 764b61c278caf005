#pragma once
// Configuration of the history-aware frontier detector (paper Sec. IV-B, Alg. 1).
// Plain structs with documented defaults; validate() throws std::invalid_argument naming
// the offending field. The node layer maps YAML keys onto these fields one to one.
#include <string>

#include "slider/core/geometry.h"

namespace slider::frontier {

// Field of view of one omnidirectional sensor, expressed in the sensor frame (x forward,
// y left, z up). Horizontal coverage is symmetric around +x; elevation is measured from the
// sensor's x-y plane (positive up).
struct SensorFov {
  double horizontal_deg = 360.0;   // deg, (0, 360]; 360 = full circle
  double min_elevation_deg = -7.0;  // deg, [-90, 90), < max_elevation_deg
  double max_elevation_deg = 52.0;  // deg, (-90, 90]
  double good_range_m = 12.0;       // m, (0, 100]: r_lidar / r_camera (good-observation range)
  void validate(const std::string& prefix) const;
};

enum class FrontierMode {
  kLocalHistory,  // F_local: M_obs pruned to the window, history poses infer past observations
  kGlobalMap,     // F_global: M_obs never pruned, no history inference (paper Table IV ablation)
};

struct FrontierConfig {
  FrontierMode mode = FrontierMode::kLocalHistory;
  double voxel_size_m = 0.2;        // m, [0.05, 2]: resolution of M_obs and of frontier voxels
  double max_range_m = 13.0;        // m, (0, 100]: scan points farther from the sensor are dropped
                                    //   (paper: maximum LiDAR update range 13 m)
  // LiDAR (Livox MID360): 360 deg x [-7, 52] deg, r_lidar = 12 m.
  SensorFov lidar{360.0, -7.0, 52.0, 12.0};
  // Omnidirectional camera (Seeker Omni): 360 deg x [-50, 50] deg, r_camera = 5 m.
  SensorFov camera{360.0, -50.0, 50.0, 5.0};
  // Camera facing constraint: the angle between the voxel's surface normal and the direction
  // to the camera must not exceed this (a tag seen at grazing incidence is not readable).
  // 90 disables the constraint.
  double camera_max_incidence_deg = 75.0;  // deg, (0, 90]
  // Extrinsics: sensor frames in the body frame (T_body_sensor). Scans carry the LiDAR pose;
  // history stores body poses.
  core::Pose lidar_in_body;         // default identity
  core::Pose camera_in_body;        // default identity

  // History sampling (T_hist / M_hist): a body pose is appended when it moved at least
  // history_min_dist_m or rotated at least history_min_angle_deg since the last stored pose.
  double history_min_dist_m = 0.2;       // m, (0, 10]
  double history_min_angle_deg = 10.0;   // deg, (0, 180]
  // Per voxel, at most this many historical poses get an occlusion raycast (nearest first;
  // FoV and range checks are free and come first). Bounds the worst case per scan.
  int max_history_raycasts = 24;         // [1, 100000]
  // Raycasts for occlusion stop this far short of the voxel centre so that the surface's own
  // occupied cells (grid 0.1 m inside a 0.2 m voxel) do not count as an occluder.
  double occlusion_backoff_m = 0.25;     // m, [0, 2]

  // ResetOldFrtCluster: which clusters a scan's new frontiers reset.
  //   false (default): B_upd is the union of the new voxels' clustering neighbourhoods: a
  //     cluster is reset when it holds a voxel within cluster_neighbor_radius_m of a new
  //     frontier (exactly the clusters the new voxels could merge with).
  //   true: the paper's single AABB B_upd of all new frontiers (grown by the neighbour
  //     radius). With a 360 deg LiDAR that box spans the whole sensor range, so nearly every
  //     cluster near the robot is reset on every scan (measured: ~120 resets per scan).
  bool single_update_box = false;
  // Option (not in the paper): instead of resetting and re-clustering the clusters next to new
  // frontiers, attach each new voxel to an adjacent cluster of its tier when the clustering
  // metric accepts it (cluster keeps its id, "modified"); only the rest is clustered. Much
  // less work per scan, more fragmented clusters. Ignored with single_update_box.
  bool grow_clusters_in_place = false;
  // ReCheckObservation: voxels of reset clusters within this distance of the robot are
  // re-evaluated (current pose with a raycast, plus history poses added since their last check).
  double recheck_radius_m = 12.0;        // m, [0, 100]
  // Extension to Alg. 1: whenever the robot has moved (history_min_dist_m / _angle_deg since
  // the last time), voxels of camera-frontier clusters within r_camera of the current pose
  // are re-checked in place against the current camera pose (raycast). This clears frontiers
  // that the camera sees but the LiDAR's narrower vertical FoV never re-scans (e.g. a wall's
  // foot close by), which Alg. 1 alone would keep forever. Clusters shrink (same id).
  bool recheck_nearby_clusters = true;
  // The lowest height the viewpoints put the robot's body at (keep it equal to
  // viewpoint.template.min_height_m). A surface the LiDAR cannot observe within its good range
  // from any sensor height at or above it -- lower than the sensor by more than
  // good_range_m * sin(-min_elevation_deg): from the garage's 2.1 m, a wall's foot under
  // 0.64 m -- can never become LiDAR-good from a viewpoint, so its tier is the camera's alone
  // (camera-poor: camera frontier, which the viewpoints and the nearby re-check resolve;
  // camera-good: none). The default, the viewpoints' default 0.7 m, leaves every surface above
  // -0.76 m to the LiDAR: the forest is unchanged.
  double lowest_view_height_m = 0.7;     // m, finite
  // How far from a surface the LiDAR is counted on to observe it in the rule above (the
  // "good_range_m" of the formula); 0 = lidar.good_range_m. The viewpoints put the robot
  // within the camera's template distances of their surface (<= 4.4 m), and a pass at 12 m
  // with a free grazing line to a low surface is rare among parked cars: the garage sets 4.4,
  // so from its 2.1 m a surface under 1.56 m is the camera's alone.
  double lidar_reach_m = 0.0;            // m, [0, 100]

  // ClusterFrt: region growing over frontier voxels with the normal-aware metric
  //   d = lambda1 * |p_i - p_j| - lambda2 * n_i . n_j   (accept the neighbour if d <= threshold)
  // Neighbours are searched within cluster_neighbor_radius_m.
  double cluster_lambda1 = 1.0;          // 1/m, (0, 100]
  double cluster_lambda2 = 1.0;          // [0, 100]
  double cluster_threshold = -0.35;      // [-100, 100]: with the defaults, adjacent voxels
                                         //   (0.2..0.35 m) join when their normals are within ~45..55 deg
  double cluster_neighbor_radius_m = 0.35;  // m, (0, 5]: > voxel_size_m
  // A voxel joins only if its normal is within this angle of the cluster's seed normal
  // (keeps a round trunk from becoming one cluster with a meaningless mean normal).
  double cluster_max_normal_dev_deg = 60.0;  // deg, (0, 180]
  double cluster_max_extent_m = 4.0;     // m, (0, 100]: max distance of a member from the seed
  int min_cluster_voxels = 5;            // [1, 100000]: smaller clusters are dropped
  // Normal estimation: PCA over the scan points in the voxel's neighbourhood (27 voxels);
  // below this many points the normal falls back to the direction towards the sensor.
  int normal_min_points = 5;             // [3, 1000]
  // Target-relevant surfaces only (targets hang on near-vertical obstacle surfaces inside the
  // flight band): a voxel whose centre is outside [surface_min_z_m, surface_max_z_m] or whose
  // normal has |n_z| > surface_max_normal_z (floors, ceilings, tops) is never a frontier.
  // Without it the ground right under the robot, outside the camera's [-50, 50] deg FoV,
  // stays a camera frontier for ever. 1.0 / +-inf disables the filter.
  double surface_max_normal_z = 0.8;     // [0, 1]
  double surface_min_z_m = 0.2;          // m, world z
  double surface_max_z_m = 1e6;          // m, world z, > surface_min_z_m

  void validate() const;
};

}  // namespace slider::frontier
