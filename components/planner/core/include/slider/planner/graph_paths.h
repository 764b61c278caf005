#pragma once
// Shortest paths on the sparse topological graph, seen through a small interface so that the
// planner core does not depend on the topology core. The node layer may hand in the topology
// core's own shortest-path routine through FunctionPathProvider, or use TopoGraphPaths (a
// Dijkstra over core::TopoGraph written here).
#include <cstdint>
#include <functional>
#include <limits>
#include <unordered_map>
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

// What pathLengths did with its rows (one row = the distances from one query point's graph
// attachments to every node), counted since construction.
struct PathRowStats {
  std::uint64_t computed = 0;  // a Dijkstra over the whole graph
  std::uint64_t reused = 0;    // kept from an earlier call: the same attachments, graph changes carried
  std::uint64_t carried = 0;   // rows that setGraph carried to a changed graph ...
  std::uint64_t repaired = 0;  // ... of which an edge their shortest paths used went or got longer
  std::uint64_t dropped = 0;   // rows dropped when the slots started over (removed nodes > half)
};

// Dijkstra over an undirected core::TopoGraph (edge cost = cost_m).
//
// pathLengths keeps its rows between calls. A row depends only on the query point's
// attachments (nodes and costs, looked up afresh each call with the current map) and the graph;
// setGraph carries each kept row over to the new graph exactly (a dynamic shortest-path
// update): the nodes below an edge that went or got longer in the row's shortest-path DAG are
// reached again from the nodes above it, and new or shorter edges start a Dijkstra from the
// nodes they improve; both only touch the part of the graph that changes. The topological
// graph changes near the robot while the viewpoint-cluster representatives stay, so a replan
// computes about one row (the robot's) instead of one per representative. Rows not asked for
// in the last call are freed. Not thread-safe (the rows are a cache behind const methods).
class TopoGraphPaths final : public GraphPathProvider {
 public:
  explicit TopoGraphPaths(const core::OccupancyQuery* map = nullptr, const TopoGraphPathsConfig& cfg = {});
  // Throws std::invalid_argument when an edge names an unknown node or has a NaN / negative cost.
  TopoGraphPaths(const core::TopoGraph& graph, const core::OccupancyQuery* map = nullptr,
                 const TopoGraphPathsConfig& cfg = {});
  // Replaces the graph. Throws std::invalid_argument as the constructor does, and then keeps
  // the previous graph.
  void setGraph(const core::TopoGraph& graph);
  [[nodiscard]] GraphPath shortestPath(const Vec3& from_w, const Vec3& to_w) const override;
  [[nodiscard]] Eigen::MatrixXd pathLengths(const std::vector<Vec3>& points_w) const override;
  [[nodiscard]] std::vector<double> lengthsFrom(const Vec3& from_w, const std::vector<Vec3>& to_w) const override;
  [[nodiscard]] std::size_t nodeCount() const { return live_nodes_; }
  [[nodiscard]] const PathRowStats& rowStats() const { return row_stats_; }
  // Bytes held by the kept rows and the graph's adjacency.
  [[nodiscard]] std::uint64_t memoryBytes() const;

 private:
  struct Attach {
    int node;
    double cost;
    bool operator==(const Attach&) const = default;
  };
  struct Row {
    std::vector<Attach> src;
    std::vector<double> dist;  // by node slot
    bool used = false;
  };
  using Adjacency = std::vector<std::vector<std::pair<int, double>>>;
  std::vector<Attach> attach(const Vec3& p) const;
  // The kept row from exactly these attachments, or rows_.end().
  std::vector<Row>::iterator findRow(const std::vector<Attach>& src) const;
  bool visible(const Vec3& a, const Vec3& b) const;
  // Dijkstra from the attachments of p: distance to every node, predecessor array.
  void dijkstra(const std::vector<Attach>& src, std::vector<double>& dist, std::vector<int>* pred) const;
  // Dijkstra over adj from what is queued (a min-heap), lowering dist (and setting pred) until
  // nothing improves.
  static void settle(const Adjacency& adj, std::vector<std::pair<double, int>>& heap, std::vector<double>& dist,
                     std::vector<int>* pred);
  struct Edge {
    int u, v;
    double w;
  };
  struct GraphChange {
    std::vector<Edge> removed, added;  // directed: both directions of an undirected edge
  };
  GraphChange diff(const Adjacency& next, const std::vector<char>& live) const;
  // Carries row over from adj_ to next; true when an edge its shortest paths used went.
  bool carry(Row& row, const Adjacency& next, const GraphChange& change) const;

  const core::OccupancyQuery* map_;
  TopoGraphPathsConfig cfg_;
  // Nodes by slot: a node id keeps its slot while it lives, so kept rows stay valid; when
  // removed nodes hold more than half the slots, the slots and the rows start over.
  std::unordered_map<std::uint32_t, int> slot_of_;
  std::vector<Vec3> pos_;
  std::vector<char> live_;
  std::size_t live_nodes_ = 0;
  // The live nodes by cube of attach_radius_m (rebuilt by setGraph): attach() looks at the 27
  // cubes around a point instead of every node.
  static std::int64_t bucketKey(int x, int y, int z);
  [[nodiscard]] Eigen::Vector3i bucketOf(const Vec3& p) const;
  std::unordered_map<std::int64_t, std::vector<int>> buckets_;
  Adjacency adj_;
  mutable std::vector<Row> rows_;
  mutable PathRowStats row_stats_;
};

}  // namespace slider::planner
