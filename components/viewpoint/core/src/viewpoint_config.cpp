#include <cmath>
#include <stdexcept>
#include <string>

#include "slider/viewpoint/viewpoint_config.h"

namespace slider::viewpoint {
namespace {
void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("ViewpointConfig.") + field + ": " + why);
}
bool finite(double v) { return std::isfinite(v); }
}  // namespace

void ViewpointConfig::validate() const {
  require(finite(camera_range_m) && camera_range_m > 0.0 && camera_range_m <= 50.0, "camera_range_m", "must be in (0, 50]");
  require(finite(fov_min_deg) && fov_min_deg >= -90.0 && fov_min_deg < 90.0, "fov_min_deg", "must be in [-90, 90)");
  require(finite(fov_max_deg) && fov_max_deg > -90.0 && fov_max_deg <= 90.0, "fov_max_deg", "must be in (-90, 90]");
  require(fov_min_deg < fov_max_deg, "fov_min_deg", "must be below fov_max_deg");
  require(!distances_m.empty(), "distances_m", "must not be empty");
  for (double d : distances_m)
    require(finite(d) && d > 0.0 && d <= camera_range_m, "distances_m", "each must be in (0, camera_range_m]");
  require(!azimuth_offsets_deg.empty(), "azimuth_offsets_deg", "must not be empty");
  for (double a : azimuth_offsets_deg)
    require(finite(a) && a >= -180.0 && a <= 180.0, "azimuth_offsets_deg", "each must be in [-180, 180]");
  require(!height_offsets_m.empty(), "height_offsets_m", "must not be empty");
  for (double h : height_offsets_m) require(finite(h) && std::abs(h) <= 10.0, "height_offsets_m", "each must be in [-10, 10]");
  require(finite(min_height_m) && finite(max_height_m) && min_height_m < max_height_m, "min_height_m",
          "must be finite and below max_height_m");
  require(max_gain_samples >= 1 && max_gain_samples <= 1000000, "max_gain_samples", "must be in [1, 1e6]");
  require(min_gain >= 1 && min_gain <= 1000000, "min_gain", "must be in [1, 1e6]");
  require(viewpoints_per_cluster >= 1 && viewpoints_per_cluster <= 64, "viewpoints_per_cluster", "must be in [1, 64]");
  require(threads >= 1 && threads <= 8, "threads", "must be in [1, 8]");
  require(mode == ClusteringMode::kIncremental || mode == ClusteringMode::kRecluster, "mode", "unknown clustering mode");
  require(finite(r_vc_m) && r_vc_m > 0.0 && r_vc_m <= 100.0, "r_vc_m", "must be in (0, 100]");
  require(finite(r_nbr_m) && r_nbr_m >= 0.0 && r_nbr_m <= 100.0, "r_nbr_m", "must be in [0, 100]");
}

}  // namespace slider::viewpoint
