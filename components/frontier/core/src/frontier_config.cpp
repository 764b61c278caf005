#include "slider/frontier/frontier_config.h"

#include <cmath>
#include <stdexcept>

namespace slider::frontier {
namespace {

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("frontier config: " + field + " " + what);
}
bool finite(double v) { return std::isfinite(v); }
void range(double v, double lo, double hi, const std::string& field, bool lo_open = false) {
  const bool ok = finite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  require(ok, field, std::string("must be in ") + (lo_open ? "(" : "[") + std::to_string(lo) + ", " +
                         std::to_string(hi) + "], got " + std::to_string(v));
}
void checkPose(const core::Pose& p, const std::string& field) {
  require(p.position.allFinite() && p.orientation.coeffs().allFinite() &&
              std::abs(p.orientation.norm() - 1.0) < 1e-3,
          field, "must be finite with a unit quaternion");
}

}  // namespace

void SensorFov::validate(const std::string& prefix) const {
  range(horizontal_deg, 0.0, 360.0, prefix + ".horizontal_deg", true);
  range(min_elevation_deg, -90.0, 90.0, prefix + ".min_elevation_deg");
  range(max_elevation_deg, -90.0, 90.0, prefix + ".max_elevation_deg");
  require(min_elevation_deg < max_elevation_deg, prefix + ".min_elevation_deg", "must be < max_elevation_deg");
  range(good_range_m, 0.0, 100.0, prefix + ".good_range_m", true);
}

void FrontierConfig::validate() const {
  range(surface_max_normal_z, 0.0, 1.0, "surface_max_normal_z");
  require(finite(surface_min_z_m) && finite(surface_max_z_m) && surface_min_z_m < surface_max_z_m, "surface_min_z_m",
          "must be finite and < surface_max_z_m");
  range(voxel_size_m, 0.05, 2.0, "voxel_size_m");
  range(max_range_m, 0.0, 100.0, "max_range_m", true);
  lidar.validate("lidar");
  camera.validate("camera");
  range(camera_max_incidence_deg, 0.0, 90.0, "camera_max_incidence_deg", true);
  checkPose(lidar_in_body, "lidar_in_body");
  checkPose(camera_in_body, "camera_in_body");
  range(history_min_dist_m, 0.0, 10.0, "history_min_dist_m", true);
  range(history_min_angle_deg, 0.0, 180.0, "history_min_angle_deg", true);
  require(max_history_raycasts >= 1 && max_history_raycasts <= 100000, "max_history_raycasts",
          "must be in [1, 100000], got " + std::to_string(max_history_raycasts));
  range(occlusion_backoff_m, 0.0, 2.0, "occlusion_backoff_m");
  range(recheck_radius_m, 0.0, 100.0, "recheck_radius_m");
  require(finite(lowest_view_height_m), "lowest_view_height_m", "must be finite");
  range(lidar_reach_m, 0.0, 100.0, "lidar_reach_m");
  range(cluster_lambda1, 0.0, 100.0, "cluster_lambda1", true);
  range(cluster_lambda2, 0.0, 100.0, "cluster_lambda2");
  range(cluster_threshold, -100.0, 100.0, "cluster_threshold");
  range(cluster_neighbor_radius_m, 0.0, 5.0, "cluster_neighbor_radius_m", true);
  require(cluster_neighbor_radius_m > voxel_size_m, "cluster_neighbor_radius_m", "must be > voxel_size_m");
  range(cluster_max_normal_dev_deg, 0.0, 180.0, "cluster_max_normal_dev_deg", true);
  range(cluster_max_extent_m, 0.0, 100.0, "cluster_max_extent_m", true);
  require(min_cluster_voxels >= 1 && min_cluster_voxels <= 100000, "min_cluster_voxels",
          "must be in [1, 100000], got " + std::to_string(min_cluster_voxels));
  require(normal_min_points >= 3 && normal_min_points <= 1000, "normal_min_points",
          "must be in [3, 1000], got " + std::to_string(normal_min_points));
  require(mode == FrontierMode::kLocalHistory || mode == FrontierMode::kGlobalMap, "mode", "is not a known mode");
}

}  // namespace slider::frontier
