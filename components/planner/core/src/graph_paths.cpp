#include "slider/planner/graph_paths.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>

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

TopoGraphPaths::TopoGraphPaths(const core::TopoGraph& graph, const core::OccupancyQuery* map,
                               const TopoGraphPathsConfig& cfg)
    : map_(map), cfg_(cfg) {
  cfg_.validate();
  std::unordered_map<std::uint32_t, int> index;
  for (const auto& n : graph.nodes) {
    if (!core::allFinite(n.position_w))
      throw std::invalid_argument("TopoGraphPaths: node " + std::to_string(n.id) + " has a non-finite position");
    index[n.id] = static_cast<int>(pos_.size());
    pos_.push_back(n.position_w);
  }
  adj_.resize(pos_.size());
  for (const auto& e : graph.edges) {
    auto a = index.find(e.from), b = index.find(e.to);
    if (a == index.end() || b == index.end())
      throw std::invalid_argument("TopoGraphPaths: edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " names an unknown node");
    if (!(e.cost_m >= 0.0) || !std::isfinite(e.cost_m))
      throw std::invalid_argument("TopoGraphPaths: edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " has a bad cost");
    adj_[static_cast<std::size_t>(a->second)].push_back({b->second, e.cost_m});
    adj_[static_cast<std::size_t>(b->second)].push_back({a->second, e.cost_m});
  }
}

bool TopoGraphPaths::visible(const Vec3& a, const Vec3& b) const {
  if (!cfg_.check_line_of_sight || map_ == nullptr) return true;
  if (!map_->inWindow(a) || !map_->inWindow(b)) return true;  // optimistic outside the window
  return map_->lineFree(a, b, true);
}

std::vector<TopoGraphPaths::Attach> TopoGraphPaths::attach(const Vec3& p) const {
  std::vector<Attach> near;
  Attach nearest{-1, std::numeric_limits<double>::infinity()};
  const double r2 = cfg_.attach_radius_m * cfg_.attach_radius_m;
  for (std::size_t i = 0; i < pos_.size(); ++i) {
    const double d2 = (pos_[i] - p).squaredNorm();
    if (d2 <= r2) near.push_back({static_cast<int>(i), std::sqrt(d2)});
    if (d2 < nearest.cost * nearest.cost) nearest = {static_cast<int>(i), std::sqrt(d2)};
  }
  std::sort(near.begin(), near.end(), [](const Attach& x, const Attach& y) { return x.cost < y.cost; });
  std::vector<Attach> out;
  for (const auto& a : near) {
    if (static_cast<int>(out.size()) >= cfg_.max_attachments) break;
    if (visible(p, pos_[static_cast<std::size_t>(a.node)])) out.push_back(a);
  }
  if (out.empty() && nearest.node >= 0) out.push_back(nearest);  // nearest node, optimistic
  return out;
}

void TopoGraphPaths::dijkstra(const std::vector<Attach>& src, std::vector<double>& dist, std::vector<int>& pred) const {
  const double inf = std::numeric_limits<double>::infinity();
  dist.assign(pos_.size(), inf);
  pred.assign(pos_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (const auto& a : src) {
    auto& d = dist[static_cast<std::size_t>(a.node)];
    if (a.cost < d) { d = a.cost; q.push({a.cost, a.node}); }
  }
  while (!q.empty()) {
    auto [d, u] = q.top();
    q.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    for (const auto& [v, w] : adj_[static_cast<std::size_t>(u)]) {
      const double nd = d + w;
      if (nd < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = nd;
        pred[static_cast<std::size_t>(v)] = u;
        q.push({nd, v});
      }
    }
  }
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
  if (pos_.empty()) return out;
  std::vector<double> dist;
  std::vector<int> pred;
  dijkstra(attach(from_w), dist, pred);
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

Eigen::MatrixXd TopoGraphPaths::pathLengths(const std::vector<Vec3>& points_w) const {
  const auto n = points_w.size();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd L = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n), inf);
  std::vector<std::vector<Attach>> att(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!core::allFinite(points_w[i])) throw std::invalid_argument("TopoGraphPaths::pathLengths: non-finite point");
    att[i] = attach(points_w[i]);
  }
  std::vector<double> dist;
  std::vector<int> pred;
  for (std::size_t i = 0; i < n; ++i) {
    L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = 0.0;
    if (!pos_.empty()) dijkstra(att[i], dist, pred);
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double best = inf;
      const double direct = (points_w[j] - points_w[i]).norm();
      if (direct <= cfg_.attach_radius_m && visible(points_w[i], points_w[j])) best = direct;
      if (!pos_.empty())
        for (const auto& a : att[j]) best = std::min(best, dist[static_cast<std::size_t>(a.node)] + a.cost);
      L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = best;
    }
  }
  return L;
}

std::vector<double> TopoGraphPaths::lengthsFrom(const Vec3& from_w, const std::vector<Vec3>& to_w) const {
  if (!core::allFinite(from_w)) throw std::invalid_argument("TopoGraphPaths::lengthsFrom: non-finite start");
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist;
  std::vector<int> pred;
  if (!pos_.empty()) dijkstra(attach(from_w), dist, pred);
  std::vector<double> out;
  out.reserve(to_w.size());
  for (const auto& t : to_w) {
    if (!core::allFinite(t)) throw std::invalid_argument("TopoGraphPaths::lengthsFrom: non-finite target");
    double best = inf;
    const double direct = (t - from_w).norm();
    if (direct <= cfg_.attach_radius_m && visible(from_w, t)) best = direct;
    if (!pos_.empty())
      for (const auto& a : attach(t)) best = std::min(best, dist[static_cast<std::size_t>(a.node)] + a.cost);
    out.push_back(best);
  }
  return out;
}

}  // namespace slider::planner
