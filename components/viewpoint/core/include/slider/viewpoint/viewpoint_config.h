#pragma once
// Configuration of the viewpoint core (paper Sec. IV-C). Defaults follow the paper
// (r_camera = 5 m, camera FoV [-50°, 50°] vertical x 360° horizontal, r_vc = r_nbr = 10 m).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace slider::viewpoint {

enum class ClusteringMode : std::uint8_t {
  kIncremental = 0,  // SLIDER's incremental viewpoint clustering (IVC)
  kRecluster = 1,    // Star-Searcher style: regenerate and re-cluster everything every update
};

struct ViewpointConfig {
  // --- camera model ---------------------------------------------------------------------
  double camera_range_m = 5.0;          // r_camera, m, (0, 50]
  double fov_min_deg = -50.0;           // lowest elevation seen, deg, [-90, 90), < fov_max_deg
  double fov_max_deg = 50.0;            // highest elevation seen, deg, (-90, 90]
  bool require_facing = true;           // a voxel counts only if its normal faces the viewpoint

  // --- template transform at the cluster centroid along its dominant normal ---------------
  std::vector<double> distances_m = {2.0, 2.8, 3.6, 4.4};  // each in (0, camera_range_m]
  std::vector<double> azimuth_offsets_deg = {0.0, -30.0, 30.0, -60.0, 60.0};  // each in [-180, 180]
  std::vector<double> height_offsets_m = {0.0, -1.0, 1.0};  // each in [-10, 10]
  double min_height_m = 0.5;            // flight height band (z is clamped into it), m, < max
  double max_height_m = 3.5;            // m, > min_height_m

  // --- ranking ----------------------------------------------------------------------------
  std::size_t max_gain_samples = 32;    // voxels tested per candidate (stride sample), [1, 1e6]
  std::uint32_t min_gain = 1;           // fewer visible voxels: candidate rejected, [1, 1e6]
  std::size_t viewpoints_per_cluster = 3;  // best few kept per FC, [1, 64]

  // --- clustering (IVC) -------------------------------------------------------------------
  ClusteringMode mode = ClusteringMode::kIncremental;
  double r_vc_m = 10.0;                 // VC radius around its centre, m, (0, 100]
  double r_nbr_m = 10.0;                // VCs centred this close to the robot are reset, m, [0, 100]
  bool mutual_visibility = true;        // a member must see every other member (raw occupancy)

  // --- compute ----------------------------------------------------------------------------
  // Threads that generate the viewpoints of an update's clusters, [1, 8] (each cluster on one
  // thread, the results taken in cluster order: the same with any count). Above 1 the map
  // must answer const queries from several threads at once (map::GridReplica does).
  int threads = 1;

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

}  // namespace slider::viewpoint
