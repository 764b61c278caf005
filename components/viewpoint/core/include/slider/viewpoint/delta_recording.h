#pragma once
// Recorded frontier-cluster deltas (plus the robot position per step and, for synthetic
// scenes, the obstacle primitives), so a benchmark run can be replayed later.
//
// Text format, version 1, one record per line, '#' starts a comment line:
//   SLIDER_FC_RECORDING 1
//   scene <name>
//   world <min x y z> <max x y z>                 (optional)
//   box <min x y z> <max x y z>                   (0..n obstacle boxes)
//   cylinder <cx> <cy> <radius> <z0> <z1>         (0..n vertical cylinders)
//   step <stamp_ns> <seq> <version> <full_state 0|1> <robot x y z> <n_changed> <n_removed> <total_clusters>
//   fc <id> <type 0|1> <centroid x y z> <normal x y z> <box min x y z> <box max x y z> <n_voxels> <has_normals 0|1>
//   v <x y z [nx ny nz]> ... (one line, n_voxels entries)   follows every fc line
//   removed <id> ...                                          (one line, n_removed ids)
//   end
// Readers throw std::runtime_error("<source>:<line>: <what>") on anything malformed.
#include <iosfwd>
#include <string>
#include <vector>

#include "slider/core/frontier.h"
#include "slider/core/geometry.h"

namespace slider::viewpoint {

struct RecordedBox {
  core::Vec3 min_w = core::Vec3::Zero(), max_w = core::Vec3::Zero();
};
struct RecordedCylinder {
  double cx = 0, cy = 0, radius = 0, z0 = 0, z1 = 0;
};
struct RecordedStep {
  core::Vec3 robot_w = core::Vec3::Zero();
  core::FrontierClusterDelta delta;  // stamp_ns, seq, version, full_state, changed, removed, total
};
struct DeltaRecording {
  std::string scene = "unnamed";
  core::Aabb world_w;
  std::vector<RecordedBox> boxes;
  std::vector<RecordedCylinder> cylinders;
  std::vector<RecordedStep> steps;
};

void writeRecording(const DeltaRecording& rec, std::ostream& os);
[[nodiscard]] DeltaRecording readRecording(std::istream& is, const std::string& source_name);
// File helpers (throw std::runtime_error when the file cannot be opened / written).
void saveRecording(const DeltaRecording& rec, const std::string& path);
[[nodiscard]] DeltaRecording loadRecording(const std::string& path);

}  // namespace slider::viewpoint
