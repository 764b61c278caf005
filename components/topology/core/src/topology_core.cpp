#include "slider/topology/topology_core.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>

namespace slider::topology {
namespace {

using core::Vec3;

void require(bool ok, const char* field, const char* why) {
  if (!ok) throw std::invalid_argument(std::string("TopologyConfig.") + field + ": " + why);
}
bool inRange(double v, double lo, double hi, bool lo_open) {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
}
double polylineLength(const std::vector<Vec3>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}
bool polylineFree(const std::vector<Vec3>& path, const core::OccupancyQuery& map) {
  for (std::size_t i = 1; i < path.size(); ++i)
    if (!map.lineFree(path[i - 1], path[i], true) || map.isInflated(path[i])) return false;
  return true;
}

}  // namespace

void TopologyConfig::validate() const {
  require(refine_rays >= 4 && refine_rays <= 4096, "refine_rays", "must be in [4, 4096]");
  require(inRange(refine_range_m, 0.0, 20.0, true), "refine_range_m", "must be in (0, 20]");
  require(inRange(refine_step_m, 0.0, 1.0, true), "refine_step_m", "must be in (0, 1]");
  require(inRange(merge_radius_m, 0.0, 20.0, false), "merge_radius_m", "must be in [0, 20]");
  require(inRange(odom_spacing_m, 0.0, 100.0, true), "odom_spacing_m", "must be in (0, 100]");
  require(inRange(connect_radius_m, 0.0, 100.0, true), "connect_radius_m", "must be in (0, 100]");
  require(max_neighbors >= 1 && max_neighbors <= 256, "max_neighbors", "must be in [1, 256]");
  require(inRange(k_rate, 1.0, 10.0, false), "k_rate", "must be in [1, 10]");
  require(inRange(max_edge_length_m, 0.0, 100.0, true), "max_edge_length_m", "must be in (0, 100]");
  require(inRange(astar_step_m, 0.0, 2.0, true), "astar_step_m", "must be in (0, 2]");
  require(inRange(astar_box_margin_m, 0.0, 50.0, false), "astar_box_margin_m", "must be in [0, 50]");
  require(astar_max_expansions >= 1 && astar_max_expansions <= 10000000, "astar_max_expansions", "must be in [1, 1e7]");
  require(std::isfinite(min_height_m) && std::isfinite(max_height_m) && min_height_m < max_height_m, "min_height_m",
          "must be finite and below max_height_m");
  require(inRange(query_radius_m, 0.0, 100.0, true), "query_radius_m", "must be in (0, 100]");
  require(query_max_links >= 1 && query_max_links <= 256, "query_max_links", "must be in [1, 256]");
}

TopologyCore::TopologyCore(TopologyConfig cfg) : cfg_(cfg) {
  cfg_.validate();
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const auto n = static_cast<double>(cfg_.refine_rays);
  for (std::size_t i = 0; i < cfg_.refine_rays; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(i);
    fib_dirs_.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  cell_m_ = 5.0;
}

// ---------------------------------------------------------------------------------------------
// spatial hash

TopologyCore::CellKey TopologyCore::cellOf(const Vec3& p) const {
  auto c = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell_m_)) + (1 << 20); };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

std::vector<std::uint32_t> TopologyCore::nodesWithin(const Vec3& p, double r) const {
  std::vector<std::uint32_t> out;
  const int n = static_cast<int>(std::ceil(r / cell_m_));
  for (int dx = -n; dx <= n; ++dx)
    for (int dy = -n; dy <= n; ++dy)
      for (int dz = -n; dz <= n; ++dz) {
        const auto it = grid_.find(cellOf(p + cell_m_ * Vec3(dx, dy, dz)));
        if (it == grid_.end()) continue;
        for (std::uint32_t id : it->second)
          if ((nodes_.at(id).p - p).norm() <= r) out.push_back(id);
      }
  return out;
}

// ---------------------------------------------------------------------------------------------
// graph edits

std::uint32_t TopologyCore::addNode(const Vec3& p, core::TopoNodeKind kind, TopologyStats& st) {
  const std::uint32_t id = next_node_++;
  nodes_[id] = Node{p, kind, {}};
  grid_[cellOf(p)].push_back(id);
  ++st.nodes_added;
  if (kind == core::TopoNodeKind::kOdometry) ++st.odometry_nodes_added;
  if (kind == core::TopoNodeKind::kSplit) ++st.split_nodes_added;
  return id;
}

void TopologyCore::removeNode(std::uint32_t id) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return;
  const std::vector<std::uint32_t> edges = it->second.edges;
  for (std::uint32_t e : edges) removeEdge(e);
  auto& cell = grid_[cellOf(it->second.p)];
  cell.erase(std::remove(cell.begin(), cell.end(), id), cell.end());
  if (cell.empty()) grid_.erase(cellOf(it->second.p));
  if (last_odom_ == id) last_odom_.reset();
  nodes_.erase(it);
}

std::uint32_t TopologyCore::addEdge(std::uint32_t a, std::uint32_t b, std::vector<Vec3> path, TopologyStats& st) {
  Edge e;
  e.a = a;
  e.b = b;
  e.cost = polylineLength(path);
  for (const Vec3& p : path) e.box.extend(p);
  e.path = std::move(path);
  const std::uint32_t id = next_edge_++;
  edges_[id] = std::move(e);
  nodes_.at(a).edges.push_back(id);
  nodes_.at(b).edges.push_back(id);
  ++st.edges_added;
  return id;
}

void TopologyCore::removeEdge(std::uint32_t id) {
  auto it = edges_.find(id);
  if (it == edges_.end()) return;
  for (std::uint32_t n : {it->second.a, it->second.b}) {
    auto& v = nodes_.at(n).edges;
    v.erase(std::remove(v.begin(), v.end(), id), v.end());
  }
  edges_.erase(it);
}

std::unordered_map<std::uint32_t, double> TopologyCore::distancesWithin(std::uint32_t a, double bound) const {
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::unordered_map<std::uint32_t, double> dist{{a, 0.0}};
  open.push({0.0, a});
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > dist[n]) continue;
    for (std::uint32_t eid : nodes_.at(n).edges) {
      const Edge& e = edges_.at(eid);
      const std::uint32_t nb = e.a == n ? e.b : e.a;
      const double nd = d + e.cost;
      if (nd > bound) continue;
      const auto it = dist.find(nb);
      if (it != dist.end() && it->second <= nd) continue;
      dist[nb] = nd;
      open.push({nd, nb});
    }
  }
  return dist;
}

bool TopologyCore::adjacent(std::uint32_t a, std::uint32_t b) const {
  for (std::uint32_t e : nodes_.at(a).edges) {
    const Edge& ed = edges_.at(e);
    if ((ed.a == a && ed.b == b) || (ed.a == b && ed.b == a)) return true;
  }
  return false;
}

void TopologyCore::addSplitEdge(std::uint32_t a, std::uint32_t b, const std::vector<Vec3>& path, TopologyStats& st) {
  const double len = polylineLength(path);
  if (len <= cfg_.max_edge_length_m || path.size() < 2) {
    addEdge(a, b, path, st);
    return;
  }
  const auto pieces = static_cast<std::size_t>(std::ceil(len / cfg_.max_edge_length_m));
  const double piece = len / static_cast<double>(pieces);
  std::uint32_t prev = a;
  std::vector<Vec3> sub{path.front()};
  double along = 0.0, next_cut = piece;
  std::size_t made = 1;
  for (std::size_t i = 1; i < path.size(); ++i) {
    Vec3 from = path[i - 1];
    double seg = (path[i] - from).norm();
    while (made < pieces && along + seg >= next_cut - 1e-9) {
      const double t = (next_cut - along) / std::max(seg, 1e-12);
      const Vec3 cut = from + t * (path[i] - from);
      sub.push_back(cut);
      const std::uint32_t s = addNode(cut, core::TopoNodeKind::kSplit, st);
      addEdge(prev, s, sub, st);
      prev = s;
      sub = {cut};
      along = next_cut;
      seg = (path[i] - cut).norm();
      from = cut;
      next_cut += piece;
      ++made;
    }
    along += seg;
    sub.push_back(path[i]);
  }
  addEdge(prev, b, sub, st);
}

// ---------------------------------------------------------------------------------------------
// paths in the map

std::optional<std::vector<Vec3>> TopologyCore::findPath(const Vec3& a, const Vec3& b, double bound,
                                                        const core::OccupancyQuery& map, TopologyStats& st) const {
  if (map.isInflated(a) || map.isInflated(b)) return std::nullopt;
  ++st.straight_tests;
  if (map.lineFree(a, b, true)) {
    if ((b - a).norm() <= bound) return std::vector<Vec3>{a, b};
    return std::nullopt;
  }
  // Bounded A* on a lattice anchored at a (unknown = free, collision = inflated map).
  ++st.astar_searches;
  const double s = cfg_.astar_step_m;
  core::Aabb box;
  box.extend(a);
  box.extend(b);
  box.min -= Vec3::Constant(cfg_.astar_box_margin_m);
  box.max += Vec3::Constant(cfg_.astar_box_margin_m);
  box.min.z() = std::max(box.min.z(), cfg_.min_height_m);
  box.max.z() = std::min(box.max.z(), cfg_.max_height_m);
  auto key = [](int i, int j, int k) {
    return (static_cast<std::uint64_t>(static_cast<std::uint16_t>(i)) << 32) |
           (static_cast<std::uint64_t>(static_cast<std::uint16_t>(j)) << 16) | static_cast<std::uint16_t>(k);
  };
  struct Rec {
    double g;
    std::uint64_t parent;
    int i, j, k;
  };
  std::unordered_map<std::uint64_t, Rec> rec;
  using Item = std::pair<double, std::uint64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const std::uint64_t start = key(0, 0, 0);
  rec[start] = {0.0, start, 0, 0, 0};
  open.push({(b - a).norm(), start});
  std::optional<std::uint64_t> reached;
  std::size_t expansions = 0;
  while (!open.empty() && expansions < cfg_.astar_max_expansions) {
    const auto [f, k0] = open.top();
    open.pop();
    const Rec cur = rec.at(k0);
    const Vec3 p = a + s * Vec3(cur.i, cur.j, cur.k);
    if (f > cur.g + (b - p).norm() + 1e-9) continue;  // stale entry
    if (f > bound) break;                              // nothing cheaper left
    ++expansions;
    if ((b - p).norm() <= 1.5 * s && map.lineFree(p, b, true)) {
      reached = k0;
      break;
    }
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (!dx && !dy && !dz) continue;
          const int i = cur.i + dx, j = cur.j + dy, k = cur.k + dz;
          const Vec3 q = a + s * Vec3(i, j, k);
          if (!box.contains(q)) continue;
          const double g = cur.g + s * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          const std::uint64_t kq = key(i, j, k);
          auto it = rec.find(kq);
          if (it != rec.end() && it->second.g <= g) continue;
          if (g + (b - q).norm() > bound) continue;
          if (map.isInflated(q) || map.isInflated(0.5 * (p + q))) continue;
          rec[kq] = {g, k0, i, j, k};
          open.push({g + (b - q).norm(), kq});
        }
  }
  st.astar_expansions += expansions;
  if (!reached) return std::nullopt;
  std::vector<Vec3> raw{b};
  for (std::uint64_t k = *reached;;) {
    const Rec& r = rec.at(k);
    raw.push_back(a + s * Vec3(r.i, r.j, r.k));
    if (k == start) break;
    k = r.parent;
  }
  std::reverse(raw.begin(), raw.end());
  raw.front() = a;
  // Shortcut the lattice path with straight-line tests.
  std::vector<Vec3> path{raw.front()};
  std::size_t i = 0;
  while (i + 1 < raw.size()) {
    std::size_t j = raw.size() - 1;
    while (j > i + 1 && !map.lineFree(raw[i], raw[j], true)) --j;
    path.push_back(raw[j]);
    i = j;
  }
  if (!polylineFree(path, map)) return std::nullopt;
  if (polylineLength(path) > bound) return std::nullopt;
  return path;
}

std::optional<Vec3> TopologyCore::refine(const Vec3& p, const core::OccupancyQuery& map) const {
  if (map.isInflated(p)) return std::nullopt;
  Vec3 sum = Vec3::Zero();
  for (const Vec3& d : fib_dirs_) {
    Vec3 end = p;
    for (double t = cfg_.refine_step_m; t <= cfg_.refine_range_m + 1e-9; t += cfg_.refine_step_m) {
      const Vec3 q = p + t * d;
      if (map.isInflated(q)) break;
      end = q;
    }
    sum += end;
  }
  const Vec3 mean = sum / static_cast<double>(fib_dirs_.size());
  if (!inBand(mean) || map.isInflated(mean) || !map.lineFree(p, mean, true)) return std::nullopt;
  return mean;
}

// ---------------------------------------------------------------------------------------------
// update

void TopologyCore::connectNew(std::uint32_t id, const core::OccupancyQuery& map, TopologyStats& st) {
  const Vec3 p = nodes_.at(id).p;
  std::vector<std::pair<double, std::uint32_t>> cands;
  for (std::uint32_t c : nodesWithin(p, cfg_.connect_radius_m))
    if (c != id) cands.emplace_back((nodes_.at(c).p - p).norm(), c);
  std::sort(cands.begin(), cands.end());
  std::size_t tried = 0;
  // Graph distances from the new node, refreshed after every edge it gets.
  const double reach = cfg_.k_rate * cfg_.connect_radius_m;
  std::unordered_map<std::uint32_t, double> dist;
  if (cfg_.skip_if_connected) dist = distancesWithin(id, reach);
  for (const auto& [d, c] : cands) {
    if (tried >= cfg_.max_neighbors) break;
    if (!nodes_.count(c) || adjacent(id, c)) continue;
    if (cfg_.skip_if_connected) {
      const auto it = dist.find(c);
      if (it != dist.end() && it->second <= cfg_.k_rate * d) {
        ++st.edges_skipped_connected;
        continue;
      }
    }
    ++tried;
    const Vec3 q = nodes_.at(c).p;
    if (auto path = findPath(p, q, cfg_.k_rate * std::max(d, 1e-6), map, st)) {
      addSplitEdge(id, c, *path, st);
      if (cfg_.skip_if_connected) dist = distancesWithin(id, reach);
    }
  }
}

void TopologyCore::addCandidate(const Vec3& p, const core::OccupancyQuery& map, TopologyStats& st,
                                std::vector<std::uint32_t>& added) {
  ++st.candidates;
  if (!core::allFinite(p)) {
    ++st.dropped_invalid;
    return;
  }
  if (map.isInflated(p)) {
    ++st.rejected_in_collision;
    return;
  }
  Vec3 q = p;
  if (!inBand(p)) {
    ++st.rejected_in_collision;  // outside the flight band
    return;
  }
  if (const auto r = refine(p, map)) {
    if ((*r - p).norm() > 1e-9) ++st.refined;
    q = *r;
  } else {
    ++st.refine_rejected;
  }
  if (!nodesWithin(q, cfg_.merge_radius_m).empty()) {
    ++st.merged;
    return;
  }
  added.push_back(addNode(q, core::TopoNodeKind::kViewpoint, st));
}

void TopologyCore::maintain(const TopologyInput& in, const core::OccupancyQuery& map, TopologyStats& st) {
  const core::Aabb window = map.windowBounds();
  // Nodes in the window that fell into the inflated map.
  std::vector<std::uint32_t> dead;
  for (const auto& [id, n] : nodes_)
    if (map.inWindow(n.p) && (!in.map_changed_w || in.map_changed_w->contains(n.p)) && map.isInflated(n.p))
      dead.push_back(id);
  for (std::uint32_t id : dead) removeNode(id);
  st.nodes_removed += dead.size();
  // Edges in the window that meet the changed region.
  core::Aabb changed;
  if (in.map_changed_w) {
    changed = *in.map_changed_w;
    changed.min -= Vec3::Constant(0.5);
    changed.max += Vec3::Constant(0.5);
  }
  std::vector<std::uint32_t> blocked;
  for (const auto& [id, e] : edges_) {
    if (!e.box.intersects(window)) continue;
    if (in.map_changed_w && !e.box.intersects(changed)) continue;
    ++st.edges_checked;
    if (!polylineFree(e.path, map)) blocked.push_back(id);
  }
  for (std::uint32_t id : blocked) {
    Edge& e = edges_.at(id);
    const Vec3 a = nodes_.at(e.a).p, b = nodes_.at(e.b).p;
    if (auto path = findPath(a, b, cfg_.k_rate * std::max((b - a).norm(), 1e-6), map, st)) {
      e.path = *path;
      e.cost = polylineLength(e.path);
      e.box = core::Aabb{};
      for (const Vec3& p : e.path) e.box.extend(p);
      ++st.edges_repaired;
    } else {
      removeEdge(id);
      ++st.edges_pruned;
    }
  }
}

TopologyStats TopologyCore::update(const TopologyInput& in, const core::OccupancyQuery& map) {
  TopologyStats st;
  maintain(in, map, st);
  std::vector<std::uint32_t> added;

  // Odometry nodes along the flown path.
  if (!core::allFinite(in.robot_w)) {
    ++st.dropped_invalid;
  } else {
    if (core::allFinite(last_robot_)) {
      trail_len_ += (in.robot_w - last_robot_).norm();
      trail_.push_back(in.robot_w);
    } else {
      trail_ = {in.robot_w};
      trail_len_ = 0.0;
    }
    last_robot_ = in.robot_w;
    if ((!last_odom_ || trail_len_ >= cfg_.odom_spacing_m) && !map.isInflated(in.robot_w)) {
      std::uint32_t anchor = 0;
      bool is_new = false;
      const auto near = nodesWithin(in.robot_w, cfg_.merge_radius_m);
      if (!near.empty()) {
        anchor = near.front();  // reuse a node we are standing on
        ++st.merged;
      } else {
        anchor = addNode(in.robot_w, core::TopoNodeKind::kOdometry, st);
        is_new = true;
      }
      if (last_odom_ && *last_odom_ != anchor && nodes_.count(*last_odom_) && !adjacent(*last_odom_, anchor)) {
        std::vector<Vec3> trail{nodes_.at(*last_odom_).p};
        trail.insert(trail.end(), trail_.begin(), trail_.end());
        trail.back() = nodes_.at(anchor).p;
        addSplitEdge(*last_odom_, anchor, trail, st);  // the flown path is feasible
      }
      last_odom_ = anchor;
      trail_ = {in.robot_w};
      trail_len_ = 0.0;
      if (is_new) added.push_back(anchor);
    }
  }

  // Viewpoints of VCs not seen before.
  if (in.clusters) {
    // Extended VCs keep their id, so every viewpoint is looked at; only new or moved ones
    // (per FC) become candidates.
    for (const auto& vc : in.clusters->clusters) {
      for (const auto& vp : vc.viewpoints) {
        // A VC reset re-offers the same viewpoints: only new or moved ones are candidates.
        const auto it = offered_.find(vp.cluster_id);
        if (it != offered_.end() && (it->second - vp.position_w).norm() <= cfg_.merge_radius_m) continue;
        offered_[vp.cluster_id] = vp.position_w;
        addCandidate(vp.position_w, map, st, added);
      }
    }
  }
  for (std::uint32_t id : added)
    if (nodes_.count(id)) connectNew(id, map, st);

  if (st.nodes_added || st.nodes_removed || st.edges_added || st.edges_pruned || st.edges_repaired) ++version_;
  st.total_nodes = nodes_.size();
  st.total_edges = edges_.size();
  return st;
}

TopologyStats TopologyCore::addViewpoints(const std::vector<Vec3>& positions, const core::OccupancyQuery& map) {
  TopologyStats st;
  std::vector<std::uint32_t> added;
  for (const Vec3& p : positions) addCandidate(p, map, st, added);
  for (std::uint32_t id : added)
    if (nodes_.count(id)) connectNew(id, map, st);
  if (st.nodes_added) ++version_;
  st.total_nodes = nodes_.size();
  st.total_edges = edges_.size();
  return st;
}

// ---------------------------------------------------------------------------------------------
// queries

std::vector<std::pair<std::uint32_t, double>> TopologyCore::links(const Vec3& p, const core::OccupancyQuery& map) const {
  std::vector<std::pair<double, std::uint32_t>> cands;
  for (std::uint32_t id : nodesWithin(p, cfg_.query_radius_m)) cands.emplace_back((nodes_.at(id).p - p).norm(), id);
  std::sort(cands.begin(), cands.end());
  std::vector<std::pair<std::uint32_t, double>> out;
  for (const auto& [d, id] : cands) {
    if (out.size() >= cfg_.query_max_links) break;
    if (map.lineFree(p, nodes_.at(id).p, true)) out.emplace_back(id, d);
  }
  return out;
}

std::vector<Vec3> TopologyCore::edgePathFrom(const Edge& e, std::uint32_t from) const {
  std::vector<Vec3> p = e.path;
  if (from != e.a) std::reverse(p.begin(), p.end());
  return p;
}

std::optional<GraphPath> TopologyCore::search(const std::vector<std::pair<std::uint32_t, double>>& starts,
                                              const std::unordered_map<std::uint32_t, double>& goals,
                                              const Vec3& goal_w) const {
  constexpr std::uint32_t kGoal = 0;  // node ids start at 1
  struct Item {
    double f, g;
    std::uint32_t node;
    bool operator>(const Item& o) const { return f > o.f; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::unordered_map<std::uint32_t, double> g;
  std::unordered_map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> parent;  // node -> (prev node, edge), prev 0 = start
  double best_goal = std::numeric_limits<double>::infinity();
  std::uint32_t goal_parent = 0;
  for (const auto& [id, c] : starts) {
    if (!g.count(id) || c < g[id]) {
      g[id] = c;
      parent[id] = {0, 0};
      open.push({c + (nodes_.at(id).p - goal_w).norm(), c, id});
    }
  }
  while (!open.empty()) {
    const Item it = open.top();
    open.pop();
    if (it.node == kGoal) break;
    if (it.g > g[it.node] + 1e-12) continue;
    if (const auto gi = goals.find(it.node); gi != goals.end() && it.g + gi->second < best_goal) {
      best_goal = it.g + gi->second;
      goal_parent = it.node;
      open.push({best_goal, best_goal, kGoal});
    }
    for (std::uint32_t eid : nodes_.at(it.node).edges) {
      const Edge& e = edges_.at(eid);
      const std::uint32_t nb = e.a == it.node ? e.b : e.a;
      const double ng = it.g + e.cost;
      const auto gi = g.find(nb);
      if (gi != g.end() && gi->second <= ng) continue;
      g[nb] = ng;
      parent[nb] = {it.node, eid};
      open.push({ng + (nodes_.at(nb).p - goal_w).norm(), ng, nb});
    }
  }
  if (!std::isfinite(best_goal)) return std::nullopt;
  GraphPath out;
  out.cost_m = best_goal;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chain;  // (node, edge into it)
  for (std::uint32_t n = goal_parent; n != 0;) {
    chain.emplace_back(n, parent.at(n).second);
    n = parent.at(n).first;
  }
  std::reverse(chain.begin(), chain.end());
  out.waypoints_w.push_back(nodes_.at(chain.front().first).p);
  out.node_ids.push_back(chain.front().first);
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const auto seg = edgePathFrom(edges_.at(chain[i].second), chain[i - 1].first);
    out.waypoints_w.insert(out.waypoints_w.end(), seg.begin() + 1, seg.end());
    out.node_ids.push_back(chain[i].first);
  }
  return out;
}

std::optional<GraphPath> TopologyCore::shortestPath(const Vec3& from, const Vec3& to, const core::OccupancyQuery& map) const {
  if (!core::allFinite(from) || !core::allFinite(to)) return std::nullopt;
  std::optional<GraphPath> best;
  const double direct = (to - from).norm();
  if (direct <= cfg_.query_radius_m && map.lineFree(from, to, true)) best = GraphPath{{from, to}, {}, direct};
  const auto s = links(from, map);
  const auto t = links(to, map);
  if (!s.empty() && !t.empty()) {
    std::unordered_map<std::uint32_t, double> goals(t.begin(), t.end());
    if (auto p = search(s, goals, to); p && (!best || p->cost_m < best->cost_m)) {
      p->waypoints_w.insert(p->waypoints_w.begin(), from);
      p->waypoints_w.push_back(to);
      best = std::move(p);
    }
  }
  return best;
}

std::optional<GraphPath> TopologyCore::shortestPath(std::uint32_t from_node, std::uint32_t to_node) const {
  if (!nodes_.count(from_node) || !nodes_.count(to_node)) return std::nullopt;
  return search({{from_node, 0.0}}, {{to_node, 0.0}}, nodes_.at(to_node).p);
}

std::unordered_map<std::uint32_t, double> TopologyCore::costsFrom(const Vec3& from, const core::OccupancyQuery& map) const {
  std::unordered_map<std::uint32_t, double> dist;
  if (!core::allFinite(from)) return dist;
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const auto& [id, c] : links(from, map))
    if (!dist.count(id) || c < dist[id]) {
      dist[id] = c;
      open.push({c, id});
    }
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > dist[n]) continue;
    for (std::uint32_t eid : nodes_.at(n).edges) {
      const Edge& e = edges_.at(eid);
      const std::uint32_t nb = e.a == n ? e.b : e.a;
      const double nd = d + e.cost;
      const auto it = dist.find(nb);
      if (it != dist.end() && it->second <= nd) continue;
      dist[nb] = nd;
      open.push({nd, nb});
    }
  }
  return dist;
}

core::TopoGraph TopologyCore::graph(core::TimeNs stamp_ns) const {
  core::TopoGraph g;
  g.stamp_ns = stamp_ns;
  g.seq = static_cast<std::uint32_t>(version_);
  g.version = version_;
  for (const auto& [id, n] : nodes_) g.nodes.push_back({id, n.p, n.kind});
  std::sort(g.nodes.begin(), g.nodes.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  std::vector<std::uint32_t> ids;
  for (const auto& [id, e] : edges_) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  for (std::uint32_t id : ids) {
    const Edge& e = edges_.at(id);
    g.edges.push_back({e.a, e.b, e.cost});
  }
  return g;
}

std::size_t TopologyCore::connectedComponents() const {
  std::unordered_set<std::uint32_t> seen;
  std::size_t comps = 0;
  for (const auto& [id, n] : nodes_) {
    if (seen.count(id)) continue;
    ++comps;
    std::vector<std::uint32_t> stack{id};
    seen.insert(id);
    while (!stack.empty()) {
      const std::uint32_t c = stack.back();
      stack.pop_back();
      for (std::uint32_t eid : nodes_.at(c).edges) {
        const Edge& e = edges_.at(eid);
        const std::uint32_t nb = e.a == c ? e.b : e.a;
        if (seen.insert(nb).second) stack.push_back(nb);
      }
    }
  }
  return comps;
}

std::optional<Vec3> TopologyCore::nodePosition(std::uint32_t id) const {
  const auto it = nodes_.find(id);
  if (it == nodes_.end()) return std::nullopt;
  return it->second.p;
}

std::vector<std::uint32_t> TopologyCore::neighbors(std::uint32_t id) const {
  std::vector<std::uint32_t> out;
  const auto it = nodes_.find(id);
  if (it == nodes_.end()) return out;
  for (std::uint32_t eid : it->second.edges) {
    const Edge& e = edges_.at(eid);
    out.push_back(e.a == id ? e.b : e.a);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace slider::topology
