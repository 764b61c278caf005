#pragma once
// Sparse topological graph G = {V, E}.
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

enum class TopoNodeKind : std::uint8_t { kViewpoint = 0, kOdometry = 1, kSplit = 2 };

struct TopoNode {
  std::uint32_t id = 0;
  Vec3 position_w = Vec3::Zero();
  TopoNodeKind kind = TopoNodeKind::kViewpoint;
  bool operator==(const TopoNode&) const = default;
};

struct TopoEdge {
  std::uint32_t from = 0, to = 0;      // node ids; edges are undirected
  double cost_m = 0.0;                 // length of the optimistic path found (m)
  bool operator==(const TopoEdge&) const = default;
};

struct TopoGraph {
  TimeNs stamp_ns = 0;
  std::uint32_t seq = 0;
  std::uint64_t version = 0;
  std::vector<TopoNode> nodes;
  std::vector<TopoEdge> edges;
  bool operator==(const TopoGraph&) const = default;
};

}  // namespace slider::core
