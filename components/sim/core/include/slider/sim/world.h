#pragma once
// Worlds: procedural, seeded scenes (forest / garage / campus) and user point-cloud maps
// (PCD / PLY), voxelised into a VoxelWorld with a flight volume and a free start pose.
#include <cstdint>
#include <optional>
#include <string>

#include "slider/core/geometry.h"
#include "slider/sim/voxel_world.h"

namespace slider::sim {

struct WorldConfig {
  // "forest" (90x70x4 m), "garage" (192x156x4 m), "campus" (140x120x27 m) or "file" (map_path).
  std::string kind = "forest";
  std::uint64_t seed = 1;            // any value; same seed -> identical world
  double resolution_m = 0.1;         // m, (0, 1]
  double density = 1.0;              // obstacle-count scale for the procedural worlds, [0.1, 3]
  // kind == "file": a .pcd (ASCII / binary) or .ply (ascii / binary_little_endian) point cloud.
  std::string map_path;
  std::optional<Aabb> map_bounds;    // m; unset: AABB of the points padded by map_padding_m
  double map_padding_m = 1.0;        // m, [0, 50]
  bool map_add_ground = false;       // occupy the lowest voxel layer of a loaded map
  // Start pose (body position, yaw). Unset: the world's default free start.
  std::optional<core::Pose> start_pose_w;
  void validate() const;             // throws std::invalid_argument naming the field
};

// Counters from voxelising a loaded point cloud.
struct MapLoadStats {
  std::size_t points_read = 0;
  std::size_t points_non_finite = 0;   // dropped (NaN / inf)
  std::size_t points_out_of_bounds = 0;  // dropped (outside the given bounds)
  std::size_t voxels_occupied = 0;
};

struct World {
  std::string name;
  VoxelWorld grid;
  double flight_z_min_m = 0.1;       // flight volume height band (m, world z)
  double flight_z_max_m = 4.0;
  core::Pose start_pose_w;           // free start (body pose)
  MapLoadStats load_stats;           // kind == "file" only
  [[nodiscard]] Aabb bounds() const { return grid.bounds(); }
  [[nodiscard]] std::size_t memoryBytes() const { return grid.memoryBytes(); }
  bool operator==(const World& o) const {
    return name == o.name && grid == o.grid && flight_z_min_m == o.flight_z_min_m &&
           flight_z_max_m == o.flight_z_max_m && start_pose_w == o.start_pose_w;
  }
};

// Builds the world described by cfg (validates it first). Throws std::runtime_error when a map
// file cannot be read, std::invalid_argument when the start pose is not free.
World makeWorld(const WorldConfig& cfg);

World makeForest(std::uint64_t seed, double density = 1.0, double resolution_m = 0.1);
World makeGarage(std::uint64_t seed, double density = 1.0, double resolution_m = 0.1);
World makeCampus(std::uint64_t seed, double density = 1.0, double resolution_m = 0.1);

// Point-cloud loading (x y z as float32 or float64 fields). Throws std::runtime_error with
// the file name and the problem for a missing, empty, truncated or corrupt file, an unknown
// header, missing x/y/z fields or an unsupported encoding (e.g. binary_compressed).
struct PointCloud {
  std::vector<float> xyz;            // flat x y z
  std::size_t non_finite = 0;        // points dropped because a coordinate was NaN / inf
  [[nodiscard]] std::size_t size() const { return xyz.size() / 3; }
};
PointCloud loadPcd(const std::string& path);
PointCloud loadPly(const std::string& path);
PointCloud loadPointCloud(const std::string& path);  // by extension (.pcd / .ply)

// Voxelises a cloud into a world (bounds given or from the data). `start` must be free.
World worldFromPointCloud(const PointCloud& cloud, const std::string& name, const std::optional<Aabb>& bounds,
                          double padding_m, double resolution_m, bool add_ground);

// True when a sphere of `radius` at p is free and inside the bounds.
bool isFreeForRobot(const World& w, const core::Vec3& p, double radius_m);

}  // namespace slider::sim
