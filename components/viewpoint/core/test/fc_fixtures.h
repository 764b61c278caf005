#pragma once
// Frontier-cluster fixtures for the viewpoint tests: patches of surface voxels on the faces
// of axis-aligned walls.
#include <cstdint>
#include <set>
#include <vector>

#include "slider/core/frontier.h"
#include "slider/core/viewpoint.h"

namespace slider::testing {

// A patch of voxels on the plane x = x_face (if axis == 0) or y = y_face (axis == 1), spanning
// [u0, u1] along the other horizontal axis and [z0, z1] in height, normal `sign` along axis.
inline core::FrontierCluster wallPatch(std::uint32_t id, int axis, double face, double u0, double u1, double z0,
                                       double z1, double sign, double step = 0.2) {
  core::FrontierCluster fc;
  fc.id = id;
  fc.type = core::FrontierType::kCamera;
  core::Vec3 n = core::Vec3::Zero();
  n[axis] = sign;
  fc.normal_w = n;
  core::Vec3 sum = core::Vec3::Zero();
  for (double u = u0; u <= u1 + 1e-9; u += step)
    for (double z = z0; z <= z1 + 1e-9; z += step) {
      core::Vec3 p;
      p[axis] = face;
      p[1 - axis] = u;
      p.z() = z;
      for (int k = 0; k < 3; ++k) {
        fc.voxels_w.push_back(static_cast<float>(p[k]));
        fc.normals_w.push_back(static_cast<float>(n[k]));
      }
      const core::Vec3 pf(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      fc.box_w.extend(pf);
      sum += pf;
    }
  fc.centroid_w = sum / static_cast<double>(fc.size());
  return fc;
}

// The partition of FC ids induced by a VC set (order-free, so VC ids do not matter).
inline std::set<std::set<std::uint32_t>> partitionOf(const core::ViewpointClusterSet& set) {
  std::set<std::set<std::uint32_t>> out;
  for (const auto& vc : set.clusters) out.insert(std::set<std::uint32_t>(vc.frontier_ids.begin(), vc.frontier_ids.end()));
  return out;
}

}  // namespace slider::testing
