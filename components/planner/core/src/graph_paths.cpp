#include "slider/planner/graph_paths.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace slider::planner {

Eigen::MatrixXd GraphPathProvider::pathLengths(const std::vector<Vec3>& points_w) const {
  const auto n = static_cast<Eigen::Index>(points_w.size());
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j) {
        const GraphPath p = shortestPath(points_w[static_cast<std::size_t>(i)], points_w[static_cast<std::size_t>(j)]);
        L(i, j) = p.found ? p.length_m : std::numeric_limits<double>::infinity();
      }
  return L;
}

std::vector<double> GraphPathProvider::lengthsFrom(const Vec3& from_w, const std::vector<Vec3>& to_w) const {
  std::vector<double> out;
  out.reserve(to_w.size());
  for (const auto& t : to_w) {
    const GraphPath p = shortestPath(from_w, t);
    out.push_back(p.found ? p.length_m : std::numeric_limits<double>::infinity());
  }
  return out;
}

void TopoGraphPathsConfig::validate() const {
  if (!(attach_radius_m > 0.0 && attach_radius_m <= 1000.0))
    throw std::invalid_argument("TopoGraphPathsConfig.attach_radius_m must be in (0, 1000]");
  if (max_attachments < 1 || max_attachments > 64)
    throw std::invalid_argument("TopoGraphPathsConfig.max_attachments must be in [1, 64]");
}

TopoGraphPaths::TopoGraphPaths(const core::OccupancyQuery* map, const TopoGraphPathsConfig& cfg) : map_(map), cfg_(cfg) {
  cfg_.validate();
}

TopoGraphPaths::TopoGraphPaths(const core::TopoGraph& graph, const core::OccupancyQuery* map,
                               const TopoGraphPathsConfig& cfg)
    : TopoGraphPaths(map, cfg) {
  setGraph(graph);
}

void TopoGraphPaths::setGraph(const core::TopoGraph& graph) {
  // Check everything before changing anything.
  std::unordered_set<std::uint32_t> ids;
  ids.reserve(graph.nodes.size());
  for (const auto& n : graph.nodes) {
    if (!core::allFinite(n.position_w))
      throw std::invalid_argument("TopoGraphPaths: node " + std::to_string(n.id) + " has a non-finite position");
    ids.insert(n.id);
  }
  for (const auto& e : graph.edges) {
    if (!ids.count(e.from) || !ids.count(e.to))
      throw std::invalid_argument("TopoGraphPaths: edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " names an unknown node");
    if (!(e.cost_m >= 0.0) || !std::isfinite(e.cost_m))
      throw std::invalid_argument("TopoGraphPaths: edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " has a bad cost");
  }
  if (pos_.size() > 2 * live_nodes_ + 64) {  // mostly removed nodes: the slots start over
    row_stats_.dropped += rows_.size();
    rows_.clear();
    slot_of_.clear();
    pos_.clear();
    adj_.clear();
    live_.clear();
  }
  std::vector<char> live(pos_.size(), 0);
  for (const auto& n : graph.nodes) {
    const auto [it, fresh] = slot_of_.try_emplace(n.id, static_cast<int>(pos_.size()));
    if (fresh) {
      pos_.push_back(n.position_w);
      live.push_back(0);
    }
    pos_[static_cast<std::size_t>(it->second)] = n.position_w;
    live[static_cast<std::size_t>(it->second)] = 1;
  }
  Adjacency next(pos_.size());
  for (const auto& e : graph.edges) {
    const int a = slot_of_.at(e.from), b = slot_of_.at(e.to);
    next[static_cast<std::size_t>(a)].push_back({b, e.cost_m});
    next[static_cast<std::size_t>(b)].push_back({a, e.cost_m});
  }
  if (!rows_.empty()) {
    const GraphChange change = diff(next, live);
    if (!change.removed.empty() || !change.added.empty())
      for (auto& row : rows_) {
        ++row_stats_.carried;
        if (carry(row, next, change)) ++row_stats_.repaired;
      }
  }
  for (std::size_t u = 0; u < live_.size(); ++u)
    if (live_[u] && !live[u])  // removed: no row reaches it (its edges went with it)
      for (auto& row : rows_) row.dist[u] = std::numeric_limits<double>::infinity();
  adj_ = std::move(next);
  live_ = std::move(live);
  live_nodes_ = static_cast<std::size_t>(std::count(live_.begin(), live_.end(), char{1}));
  buckets_.clear();
  for (std::size_t i = 0; i < pos_.size(); ++i)
    if (live_[i]) {
      const Eigen::Vector3i b = bucketOf(pos_[i]);
      buckets_[bucketKey(b.x(), b.y(), b.z())].push_back(static_cast<int>(i));
    }
}

std::int64_t TopoGraphPaths::bucketKey(int x, int y, int z) {
  constexpr std::int64_t kMask = (std::int64_t{1} << 21) - 1, kOffset = std::int64_t{1} << 20;
  return (((x + kOffset) & kMask) << 42) | (((y + kOffset) & kMask) << 21) | ((z + kOffset) & kMask);
}

Eigen::Vector3i TopoGraphPaths::bucketOf(const Vec3& p) const {
  const Vec3 c = (p / cfg_.attach_radius_m).array().floor();
  const double lim = 1 << 19;  // far beyond any map; keeps the key's fields apart
  return c.cwiseMax(-lim).cwiseMin(lim).cast<int>();
}

TopoGraphPaths::GraphChange TopoGraphPaths::diff(const Adjacency& next, const std::vector<char>& live) const {
  // Per node, the edges gone (or with another cost) and the edges new, as multisets.
  GraphChange c;
  const std::vector<std::pair<int, double>> none;
  for (std::size_t u = 0; u < next.size(); ++u) {
    const auto& old_edges = u < adj_.size() ? adj_[u] : none;
    if (old_edges == next[u] && (u >= live_.size() || live_[u] == live[u])) continue;
    auto was = old_edges;
    auto now = next[u];
    std::sort(was.begin(), was.end());
    std::sort(now.begin(), now.end());
    const int uu = static_cast<int>(u);
    std::size_t i = 0, j = 0;
    while (i < was.size() || j < now.size()) {
      if (j == now.size() || (i < was.size() && was[i] < now[j])) {
        c.removed.push_back({uu, was[i].first, was[i].second});
        ++i;
      } else if (i == was.size() || now[j] < was[i]) {
        c.added.push_back({uu, now[j].first, now[j].second});
        ++j;
      } else {
        ++i;
        ++j;
      }
    }
  }
  return c;
}

bool TopoGraphPaths::carry(Row& row, const Adjacency& next, const GraphChange& change) const {
  const double inf = std::numeric_limits<double>::infinity();
  auto& d = row.dist;
  if (next.size() > d.capacity()) d.reserve(next.size() + next.size() / 8);  // not the vector's doubling: rows are most of the memory
  d.resize(next.size(), inf);
  auto tight = [&](int u, int v, double w) {
    const auto uu = static_cast<std::size_t>(u);
    return std::isfinite(d[uu]) && d[uu] + w == d[static_cast<std::size_t>(v)];
  };
  // Edges gone or longer that the row's shortest paths used (tight: d[u] + w == d[v]): every
  // node below them in the old shortest-path DAG may be farther now. They are set to unknown
  // and reached again from the nodes that are not below them (whose shortest paths are intact).
  std::vector<char> below(next.size(), 0);
  std::vector<int> stack, affected;
  for (const auto& e : change.removed)
    if (tight(e.u, e.v, e.w) && !below[static_cast<std::size_t>(e.v)]) {
      below[static_cast<std::size_t>(e.v)] = 1;
      stack.push_back(e.v);
    }
  while (!stack.empty()) {
    const int x = stack.back();
    stack.pop_back();
    affected.push_back(x);
    for (const auto& [y, w] : adj_[static_cast<std::size_t>(x)])
      if (!below[static_cast<std::size_t>(y)] && tight(x, y, w)) {
        below[static_cast<std::size_t>(y)] = 1;
        stack.push_back(y);
      }
  }
  for (const int x : affected) d[static_cast<std::size_t>(x)] = inf;
  for (const auto& a : row.src)
    if (below[static_cast<std::size_t>(a.node)]) d[static_cast<std::size_t>(a.node)] = std::min(d[static_cast<std::size_t>(a.node)], a.cost);
  std::vector<std::pair<double, int>> heap;
  auto lower = [&](int v, double nd) {
    if (nd < d[static_cast<std::size_t>(v)]) {
      d[static_cast<std::size_t>(v)] = nd;
      heap.push_back({nd, v});
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  };
  for (const int x : affected) {
    for (const auto& [y, w] : next[static_cast<std::size_t>(x)])
      if (!below[static_cast<std::size_t>(y)]) lower(x, d[static_cast<std::size_t>(y)] + w);
    if (std::isfinite(d[static_cast<std::size_t>(x)])) {
      heap.push_back({d[static_cast<std::size_t>(x)], x});
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  }
  // New or shorter edges: distances shrink from the nodes they improve.
  for (const auto& e : change.added) lower(e.v, d[static_cast<std::size_t>(e.u)] + e.w);
  settle(next, heap, d, nullptr);
  return !affected.empty();
}

bool TopoGraphPaths::visible(const Vec3& a, const Vec3& b) const {
  if (!cfg_.check_line_of_sight || map_ == nullptr) return true;
  if (!map_->inWindow(a) || !map_->inWindow(b)) return true;  // optimistic outside the window
  return map_->lineFree(a, b, true);
}

std::vector<TopoGraphPaths::Attach> TopoGraphPaths::attach(const Vec3& p) const {
  std::vector<Attach> near;
  const double r2 = cfg_.attach_radius_m * cfg_.attach_radius_m;
  // Every node within the radius lies in the 27 cubes around p's.
  const Eigen::Vector3i b = bucketOf(p);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = buckets_.find(bucketKey(b.x() + dx, b.y() + dy, b.z() + dz));
        if (it == buckets_.end()) continue;
        for (const int i : it->second) {
          const double d2 = (pos_[static_cast<std::size_t>(i)] - p).squaredNorm();
          if (d2 <= r2) near.push_back({i, std::sqrt(d2)});
        }
      }
  std::sort(near.begin(), near.end(), [](const Attach& x, const Attach& y) { return x.cost < y.cost || (x.cost == y.cost && x.node < y.node); });
  // Without a visible node in range: the nearest node, optimistic (within the radius the first
  // of `near`, else the nearest of all).
  Attach nearest{-1, std::numeric_limits<double>::infinity()};
  if (!near.empty()) {
    nearest = near.front();
  } else {
    for (std::size_t i = 0; i < pos_.size(); ++i) {
      if (!live_[i]) continue;
      const double d = (pos_[i] - p).norm();
      if (d < nearest.cost) nearest = {static_cast<int>(i), d};
    }
  }
  std::vector<Attach> out;
  for (const auto& a : near) {
    if (static_cast<int>(out.size()) >= cfg_.max_attachments) break;
    if (visible(p, pos_[static_cast<std::size_t>(a.node)])) out.push_back(a);
  }
  if (out.empty() && nearest.node >= 0) out.push_back(nearest);
  return out;
}

void TopoGraphPaths::settle(const Adjacency& adj, std::vector<std::pair<double, int>>& heap, std::vector<double>& dist,
                            std::vector<int>* pred) {
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [d, u] = heap.back();
    heap.pop_back();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    for (const auto& [v, w] : adj[static_cast<std::size_t>(u)]) {
      const double nd = d + w;
      if (nd < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = nd;
        if (pred != nullptr) (*pred)[static_cast<std::size_t>(v)] = u;
        heap.push_back({nd, v});
        std::push_heap(heap.begin(), heap.end(), std::greater<>());
      }
    }
  }
}

void TopoGraphPaths::dijkstra(const std::vector<Attach>& src, std::vector<double>& dist, std::vector<int>* pred) const {
  dist.assign(pos_.size(), std::numeric_limits<double>::infinity());
  if (pred != nullptr) pred->assign(pos_.size(), -1);
  std::vector<std::pair<double, int>> heap;
  for (const auto& a : src) {
    auto& d = dist[static_cast<std::size_t>(a.node)];
    if (a.cost < d) {
      d = a.cost;
      heap.push_back({a.cost, a.node});
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  }
  settle(adj_, heap, dist, pred);
}

std::uint64_t TopoGraphPaths::memoryBytes() const {
  std::uint64_t b = pos_.capacity() * sizeof(Vec3) + live_.capacity() + slot_of_.size() * 32;
  for (const auto& a : adj_) b += sizeof(a) + a.capacity() * sizeof(a[0]);
  for (const auto& r : rows_) b += sizeof(r) + r.dist.capacity() * sizeof(double) + r.src.capacity() * sizeof(Attach);
  for (const auto& [key, nodes] : buckets_) b += sizeof(key) + sizeof(nodes) + 16 + nodes.capacity() * sizeof(int);
  return b;
}

GraphPath TopoGraphPaths::shortestPath(const Vec3& from_w, const Vec3& to_w) const {
  GraphPath out;
  if (!core::allFinite(from_w) || !core::allFinite(to_w))
    throw std::invalid_argument("TopoGraphPaths::shortestPath: non-finite query point");
  const double direct = (to_w - from_w).norm();
  if (direct <= cfg_.attach_radius_m && visible(from_w, to_w)) {
    out.found = true;
    out.length_m = direct;
    out.waypoints_w = {from_w, to_w};
  }
  if (live_nodes_ == 0) return out;
  std::vector<double> dist;
  std::vector<int> pred;
  dijkstra(attach(from_w), dist, &pred);
  double best = out.length_m;
  int best_node = -1;
  for (const auto& a : attach(to_w)) {
    const double c = dist[static_cast<std::size_t>(a.node)] + a.cost;
    if (c < best - 1e-9) { best = c; best_node = a.node; }
  }
  if (best_node < 0) return out;
  std::vector<Vec3> rev{to_w};
  for (int u = best_node; u >= 0; u = pred[static_cast<std::size_t>(u)]) rev.push_back(pos_[static_cast<std::size_t>(u)]);
  rev.push_back(from_w);
  out.found = true;
  out.length_m = best;
  out.waypoints_w.assign(rev.rbegin(), rev.rend());
  return out;
}

std::vector<TopoGraphPaths::Row>::iterator TopoGraphPaths::findRow(const std::vector<Attach>& src) const {
  return std::find_if(rows_.begin(), rows_.end(), [&](const Row& r) { return r.src == src; });
}

Eigen::MatrixXd TopoGraphPaths::pathLengths(const std::vector<Vec3>& points_w) const {
  const auto n = points_w.size();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd L = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n), inf);
  std::vector<std::vector<Attach>> att(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!core::allFinite(points_w[i])) throw std::invalid_argument("TopoGraphPaths::pathLengths: non-finite point");
    att[i] = attach(points_w[i]);
  }
  const bool graph = live_nodes_ > 0;
  for (auto& r : rows_) r.used = false;
  for (std::size_t i = 0; i < n; ++i) {
    L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = 0.0;
    const std::vector<double>* dist = nullptr;
    if (graph) {
      auto row = findRow(att[i]);
      if (row != rows_.end()) {
        ++row_stats_.reused;
      } else {
        ++row_stats_.computed;
        rows_.push_back(Row{att[i], {}, false});
        row = rows_.end() - 1;
        dijkstra(att[i], row->dist, nullptr);
      }
      row->used = true;
      dist = &row->dist;
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double best = inf;
      const double direct = (points_w[j] - points_w[i]).norm();
      if (direct <= cfg_.attach_radius_m && visible(points_w[i], points_w[j])) best = direct;
      if (dist != nullptr)
        for (const auto& a : att[j]) best = std::min(best, (*dist)[static_cast<std::size_t>(a.node)] + a.cost);
      L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = best;
    }
  }
  std::erase_if(rows_, [](const Row& r) { return !r.used; });
  return L;
}

std::vector<double> TopoGraphPaths::lengthsFrom(const Vec3& from_w, const std::vector<Vec3>& to_w) const {
  if (!core::allFinite(from_w)) throw std::invalid_argument("TopoGraphPaths::lengthsFrom: non-finite start");
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> own;
  const std::vector<double>* dist = &own;
  const bool graph = live_nodes_ > 0;
  if (graph) {
    // A kept row from the same attachments holds exactly this Dijkstra (pathLengths keeps the
    // robot's: the selection asks for it again to order the first cluster's viewpoints).
    const std::vector<Attach> src = attach(from_w);
    const auto row = findRow(src);
    if (row != rows_.end()) dist = &row->dist;
    else dijkstra(src, own, nullptr);
  }
  std::vector<double> out;
  out.reserve(to_w.size());
  for (const auto& t : to_w) {
    if (!core::allFinite(t)) throw std::invalid_argument("TopoGraphPaths::lengthsFrom: non-finite target");
    double best = inf;
    const double direct = (t - from_w).norm();
    if (direct <= cfg_.attach_radius_m && visible(from_w, t)) best = direct;
    if (graph)
      for (const auto& a : attach(t)) best = std::min(best, (*dist)[static_cast<std::size_t>(a.node)] + a.cost);
    out.push_back(best);
  }
  return out;
}

}  // namespace slider::planner
