#pragma once
// Shortest paths on the sparse topological graph, seen through a small interface so that the
// planner core does not depend on the topology core. The node layer may hand in the topology
// core's own shortest-path routine through FunctionPathProvider, or use TopoGraphPaths (a
// Dijkstra over core::TopoGraph written here).
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "slider/core/geometry.h"
#include "slider/core/occupancy_query.h"
#include "slider/core/topology.h"

namespace slider::planner {

using core::Vec3;

struct GraphPath {
  bool found = false;
  double length_m = std::numeric_limits<double>::infinity();
  std::vector<Vec3> waypoints_w;   // from the query start to the query end, both included
};

class GraphPathProvider {
 public:
  virtual ~GraphPathProvider() = default;
  [[nodiscard]] virtual GraphPath shortestPath(const Vec3& from_w, const Vec3& to_w) const = 0;
  // L(i, j) = path length from points[i] to points[j] (m); +inf where no path exists.
  // The default calls shortestPath for each pair; implementations may do better.
  [[nodiscard]] virtual Eigen::MatrixXd pathLengths(const std::vector<Vec3>& points_w) const;
  // Path lengths from one point to many (m); +inf where no path. Default: shortestPath each.
  [[nodiscard]] virtual std::vector<double> lengthsFrom(const Vec3& from_w, const std::vector<Vec3>& to_w) const;
};

// Wraps a callback (e.g. the topology core's shortest path).
class FunctionPathProvider final : public GraphPathProvider {
 public:
  using Fn = std::function<GraphPath(const Vec3&, const Vec3&)>;
  explicit FunctionPathProvider(Fn fn) : fn_(std::move(fn)) {}
  [[nodiscard]] GraphPath shortestPath(const Vec3& from_w, const Vec3& to_w) const override { return fn_(from_w, to_w); }

 private:
  Fn fn_;
};

struct TopoGraphPathsConfig {
  // Query points connect to graph nodes within this radius (m), range (0, 1000]. When none is
  // in range the nearest node is used.
  double attach_radius_m = 8.0;
  // At most this many attachments per query point (nearest first), range [1, 64].
  int max_attachments = 6;
  // Attachments and the direct link are kept only with inflated line of sight when a map is
  // given and both ends lie in its window.
  bool check_line_of_sight = true;
  void validate() const;
};

// Dijkstra over an undirected core::TopoGraph (edge cost = cost_m).
class TopoGraphPaths final : public GraphPathProvider {
 public:
  // Throws std::invalid_argument when an edge names an unknown node or has a NaN / negative cost.
  TopoGraphPaths(const core::TopoGraph& graph, const core::OccupancyQuery* map = nullptr,
                 const TopoGraphPathsConfig& cfg = {});
  [[nodiscard]] GraphPath shortestPath(const Vec3& from_w, const Vec3& to_w) const override;
  [[nodiscard]] Eigen::MatrixXd pathLengths(const std::vector<Vec3>& points_w) const override;
  [[nodiscard]] std::vector<double> lengthsFrom(const Vec3& from_w, const std::vector<Vec3>& to_w) const override;
  [[nodiscard]] std::size_t nodeCount() const { return pos_.size(); }

 private:
  struct Attach { int node; double cost; };
  std::vector<Attach> attach(const Vec3& p) const;
  bool visible(const Vec3& a, const Vec3& b) const;
  // Dijkstra from the attachments of p: distance to every node, predecessor array.
  void dijkstra(const std::vector<Attach>& src, std::vector<double>& dist, std::vector<int>& pred) const;

  const core::OccupancyQuery* map_;
  TopoGraphPathsConfig cfg_;
  std::vector<Vec3> pos_;
  std::vector<std::vector<std::pair<int, double>>> adj_;
};

}  // namespace slider::planner
