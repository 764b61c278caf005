#pragma once
// Sparse topological graph G = {V, E} (paper Sec. IV-D).
//   Nodes: viewpoints of new viewpoint clusters, refined by casting rays along Fibonacci-sphere
//   directions (stop at inflated obstacles or refine_range_m) and taking the mean end point (kept
//   only if collision-free and reachable in a straight line, else the original position);
//   odometry nodes dropped every odom_spacing_m along the flown path (linked to the previous
//   odometry node by the flown polyline) so the graph stays connected; split nodes on long
//   edges. A node closer than merge_radius_m to an existing node is merged into it (dropped).
//   Edges: between a new node and nearby nodes when an optimistic path (unknown = free) exists
//   whose length <= k_rate x the Euclidean distance: a straight-line test first, then a bounded
//   A* on a lattice in the inflated map restricted to a box around both ends. Edges longer than
//   max_edge_length_m are split. Edges in the window whose box meets the changed map region are
//   re-checked: repaired by a new A* path when possible, else pruned; nodes in the window that
//   fall into the inflated map are removed. Outside the window everything keeps its state.
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "slider/core/occupancy_query.h"
#include "slider/core/topology.h"
#include "slider/core/viewpoint.h"

namespace slider::topology {

struct TopologyConfig {
  // --- node refinement (Fibonacci-sphere rays) --------------------------------------------
  std::size_t refine_rays = 32;         // ray count, [4, 4096]
  double refine_range_m = 2.0;          // ray length limit, m, (0, 20]
  double refine_step_m = 0.1;           // ray marching step, m, (0, 1]
  // --- nodes ------------------------------------------------------------------------------
  double merge_radius_m = 1.5;          // nearer than this to a node: merged, m, [0, 20]
  double odom_spacing_m = 3.0;          // odometry node spacing along the flown path, m, (0, 100]
  // --- edges ------------------------------------------------------------------------------
  double connect_radius_m = 10.0;       // candidate neighbours of a new node, m, (0, 100]
  std::size_t max_neighbors = 6;        // edges tried per new node (nearest first), [1, 256]
  double k_rate = 1.5;                  // edge if path length <= k_rate x Euclidean, [1, 10]
  double max_edge_length_m = 6.0;       // longer edges are split by split nodes, m, (0, 100]
  double astar_step_m = 0.3;            // A* lattice step, m, (0, 2]
  double astar_box_margin_m = 3.0;      // A* search box = both ends' box grown by this, m, [0, 50]
  std::size_t astar_max_expansions = 20000;  // per search, [1, 1e7]
  double min_height_m = 0.3;            // flight band for A* paths and nodes, m, < max_height_m
  double max_height_m = 30.0;           // m (unknown space below ground / above the window is free otherwise)
  bool skip_if_connected = true;        // no new edge when the graph already links both ends within k_rate x d
  // --- queries ----------------------------------------------------------------------------
  double query_radius_m = 10.0;         // shortestPath links its ends to visible nodes this near, m, (0, 100]
  std::size_t query_max_links = 6;      // at most this many links per end, [1, 256]

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

struct TopologyInput {
  core::Vec3 robot_w = core::Vec3::Zero();              // current position (NaN: no odometry node)
  const core::ViewpointClusterSet* clusters = nullptr;  // optional: new / moved viewpoints (per FC) become nodes
  std::optional<core::Aabb> map_changed_w;              // where the map changed; nullopt: re-check all edges in the window
};

struct TopologyStats {
  std::size_t candidates = 0;           // viewpoints offered as nodes
  std::size_t refined = 0;              // moved by the ray refinement
  std::size_t refine_rejected = 0;      // refined point unusable: original kept
  std::size_t rejected_in_collision = 0;// candidates inside the inflated map (not added)
  std::size_t dropped_invalid = 0;      // NaN viewpoints / robot position dropped
  std::size_t merged = 0;               // near-duplicates merged into an existing node
  std::size_t edges_skipped_connected = 0;  // candidate edges not needed (graph already links them)
  std::size_t nodes_added = 0;          // viewpoint + odometry + split nodes
  std::size_t odometry_nodes_added = 0;
  std::size_t split_nodes_added = 0;
  std::size_t nodes_removed = 0;        // in the window and now in the inflated map
  std::size_t edges_added = 0;
  std::size_t edges_checked = 0;        // existing edges re-checked against the map
  std::size_t edges_repaired = 0;       // blocked but re-routed within k_rate
  std::size_t edges_pruned = 0;
  std::size_t straight_tests = 0;
  std::size_t astar_searches = 0;
  std::size_t astar_expansions = 0;
  std::size_t total_nodes = 0, total_edges = 0;
};

struct GraphPath {
  std::vector<core::Vec3> waypoints_w;  // from ... to, following the edges' stored paths
  std::vector<std::uint32_t> node_ids;  // graph nodes visited, in order
  double cost_m = 0.0;
};

class TopologyCore {
 public:
  explicit TopologyCore(TopologyConfig cfg);  // validates cfg

  TopologyStats update(const TopologyInput& in, const core::OccupancyQuery& map);
  // Adds candidate viewpoint positions directly (the same path as new VC viewpoints).
  TopologyStats addViewpoints(const std::vector<core::Vec3>& positions_w, const core::OccupancyQuery& map);

  // Shortest path between two free positions: each end is linked to up to query_max_links
  // visible (straight line, inflated map) nodes within query_radius_m; a direct visible link
  // from -> to is considered too. nullopt when no path exists.
  [[nodiscard]] std::optional<GraphPath> shortestPath(const core::Vec3& from_w, const core::Vec3& to_w,
                                                      const core::OccupancyQuery& map) const;
  [[nodiscard]] std::optional<GraphPath> shortestPath(std::uint32_t from_node, std::uint32_t to_node) const;
  // Graph distances from a position (linked as in shortestPath) to every reachable node.
  [[nodiscard]] std::unordered_map<std::uint32_t, double> costsFrom(const core::Vec3& from_w,
                                                                    const core::OccupancyQuery& map) const;

  [[nodiscard]] core::TopoGraph graph(core::TimeNs stamp_ns) const;  // nodes and edges sorted by id
  [[nodiscard]] std::size_t nodeCount() const { return nodes_.size(); }
  [[nodiscard]] std::size_t edgeCount() const { return edges_.size(); }
  [[nodiscard]] std::size_t connectedComponents() const;
  [[nodiscard]] std::uint64_t version() const { return version_; }
  [[nodiscard]] const TopologyConfig& config() const { return cfg_; }
  [[nodiscard]] std::optional<core::Vec3> nodePosition(std::uint32_t id) const;
  [[nodiscard]] std::vector<std::uint32_t> neighbors(std::uint32_t id) const;

  // Ray refinement of one position (exposed for tests): mean end point of Fibonacci rays, or
  // nullopt when that point is unusable.
  [[nodiscard]] std::optional<core::Vec3> refine(const core::Vec3& p_w, const core::OccupancyQuery& map) const;

 private:
  struct Node {
    core::Vec3 p = core::Vec3::Zero();
    core::TopoNodeKind kind = core::TopoNodeKind::kViewpoint;
    std::vector<std::uint32_t> edges;  // edge ids
  };
  struct Edge {
    std::uint32_t a = 0, b = 0;
    double cost = 0.0;
    std::vector<core::Vec3> path;  // polyline from a to b
    core::Aabb box;
  };
  using CellKey = std::int64_t;

  std::uint32_t addNode(const core::Vec3& p, core::TopoNodeKind kind, TopologyStats& st);
  void removeNode(std::uint32_t id);
  std::uint32_t addEdge(std::uint32_t a, std::uint32_t b, std::vector<core::Vec3> path, TopologyStats& st);
  void removeEdge(std::uint32_t id);
  void connectNew(std::uint32_t id, const core::OccupancyQuery& map, TopologyStats& st);
  // Adds a-b, split into pieces of at most max_edge_length_m along `path`.
  void addSplitEdge(std::uint32_t a, std::uint32_t b, const std::vector<core::Vec3>& path, TopologyStats& st);
  [[nodiscard]] bool adjacent(std::uint32_t a, std::uint32_t b) const;
  // Graph distances from a to every node within `bound` (bounded Dijkstra).
  [[nodiscard]] std::unordered_map<std::uint32_t, double> distancesWithin(std::uint32_t a, double bound) const;
  [[nodiscard]] bool inBand(const core::Vec3& p) const { return p.z() >= cfg_.min_height_m && p.z() <= cfg_.max_height_m; }
  void maintain(const TopologyInput& in, const core::OccupancyQuery& map, TopologyStats& st);
  void addCandidate(const core::Vec3& p, const core::OccupancyQuery& map, TopologyStats& st,
                    std::vector<std::uint32_t>& added);
  // Optimistic path a -> b with length <= bound: straight line, else bounded lattice A*.
  std::optional<std::vector<core::Vec3>> findPath(const core::Vec3& a, const core::Vec3& b, double bound,
                                                  const core::OccupancyQuery& map, TopologyStats& st) const;
  [[nodiscard]] std::vector<std::uint32_t> nodesWithin(const core::Vec3& p, double r) const;
  [[nodiscard]] CellKey cellOf(const core::Vec3& p) const;
  [[nodiscard]] std::vector<std::pair<std::uint32_t, double>> links(const core::Vec3& p, const core::OccupancyQuery& map) const;
  [[nodiscard]] std::optional<GraphPath> search(const std::vector<std::pair<std::uint32_t, double>>& starts,
                                                const std::unordered_map<std::uint32_t, double>& goals,
                                                const core::Vec3& goal_w) const;
  [[nodiscard]] std::vector<core::Vec3> edgePathFrom(const Edge& e, std::uint32_t from) const;

  TopologyConfig cfg_;
  std::vector<core::Vec3> fib_dirs_;
  std::unordered_map<std::uint32_t, Node> nodes_;
  std::unordered_map<std::uint32_t, Edge> edges_;
  std::unordered_map<CellKey, std::vector<std::uint32_t>> grid_;  // node hash, cells of merge/connect scale
  double cell_m_ = 2.0;
  std::unordered_map<std::uint32_t, core::Vec3> offered_;  // FC id -> last viewpoint offered as a node
  std::optional<std::uint32_t> last_odom_;
  core::Vec3 last_robot_ = core::Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<core::Vec3> trail_;  // flown polyline since the last odometry node
  double trail_len_ = 0.0;
  std::uint32_t next_node_ = 1, next_edge_ = 1;
  std::uint64_t version_ = 0;
};

}  // namespace slider::topology
