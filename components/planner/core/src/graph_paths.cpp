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
  std::vector<std::pair<int, int>> ends;  // (a, b) per edge, checked
  std::vector<double> costs;
  std::vector<int> degree(pos_.size(), 0);
  for (const auto& e : graph.edges) {
    auto a = index.find(e.from), b = index.find(e.to);
    if (a == index.end() || b == index.end())
      throw std::invalid_argument("TopoGraphPaths: edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " names an unknown node");
    if (!(e.cost_m >= 0.0) || !std::isfinite(e.cost_m))
      throw std::invalid_argument("TopoGraphPaths: edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " has a bad cost");
    ends.emplace_back(a->second, b->second);
    costs.push_back(e.cost_m);
    ++degree[static_cast<std::size_t>(a->second)];
    ++degree[static_cast<std::size_t>(b->second)];
  }
  first_.assign(pos_.size() + 1, 0);
  for (std::size_t u = 0; u < pos_.size(); ++u) first_[u + 1] = first_[u] + degree[u];
  nbr_.resize(static_cast<std::size_t>(first_.back()));
  std::vector<int> fill(first_.begin(), first_.end() - 1);
  for (std::size_t k = 0; k < ends.size(); ++k) {
    const auto [a, b] = ends[k];
    nbr_[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = {b, costs[k]};
    nbr_[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = {a, costs[k]};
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

void TopoGraphPaths::dijkstra(const std::vector<Attach>& src, std::vector<double>& dist, std::vector<int>* pred,
                             const std::vector<Attach>* targets) const {
  const double inf = std::numeric_limits<double>::infinity();
  dist.assign(pos_.size(), inf);
  if (pred != nullptr) pred->assign(pos_.size(), -1);
  std::vector<char> wanted;
  std::size_t unsettled = 0;  // target nodes not yet settled
  if (targets != nullptr) {
    wanted.assign(pos_.size(), 0);
    for (const auto& t : *targets) {
      char& w = wanted[static_cast<std::size_t>(t.node)];
      unsettled += w == 0;
      w = 1;
    }
    if (unsettled == 0) return;
  }
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (const auto& a : src) {
    auto& d = dist[static_cast<std::size_t>(a.node)];
    if (a.cost < d) { d = a.cost; q.push({a.cost, a.node}); }
  }
  while (!q.empty()) {
    auto [d, u] = q.top();
    q.pop();
    const auto uu = static_cast<std::size_t>(u);
    if (d > dist[uu]) continue;
    if (targets != nullptr && wanted[uu] != 0 && --unsettled == 0) return;
    for (int k = first_[uu]; k < first_[uu + 1]; ++k) {
      const auto [v, w] = nbr_[static_cast<std::size_t>(k)];
      const double nd = d + w;
      const auto vv = static_cast<std::size_t>(v);
      if (nd < dist[vv]) {
        dist[vv] = nd;
        if (pred != nullptr) (*pred)[vv] = u;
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
  const std::vector<Attach> to_att = attach(to_w);
  dijkstra(attach(from_w), dist, &pred, &to_att);
  double best = out.length_m;
  int best_node = -1;
  for (const auto& a : to_att) {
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
  std::vector<Attach> all_att;  // every point's attachments: the Dijkstras stop once these are settled
  for (const auto& a : att) all_att.insert(all_att.end(), a.begin(), a.end());
  std::vector<double> dist;
  for (std::size_t i = 0; i < n; ++i) {
    L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = 0.0;
    if (!pos_.empty()) dijkstra(att[i], dist, nullptr, &all_att);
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
  std::vector<std::vector<Attach>> att(to_w.size());
  std::vector<Attach> all_att;
  for (std::size_t k = 0; k < to_w.size(); ++k) {
    if (!core::allFinite(to_w[k])) throw std::invalid_argument("TopoGraphPaths::lengthsFrom: non-finite target");
    if (pos_.empty()) continue;
    att[k] = attach(to_w[k]);
    all_att.insert(all_att.end(), att[k].begin(), att[k].end());
  }
  std::vector<double> dist;
  if (!pos_.empty()) dijkstra(attach(from_w), dist, nullptr, &all_att);
  std::vector<double> out;
  out.reserve(to_w.size());
  for (std::size_t k = 0; k < to_w.size(); ++k) {
    double best = inf;
    const double direct = (to_w[k] - from_w).norm();
    if (direct <= cfg_.attach_radius_m && visible(from_w, to_w[k])) best = direct;
    for (const auto& a : att[k]) best = std::min(best, dist[static_cast<std::size_t>(a.node)] + a.cost);
    out.push_back(best);
  }
  return out;
}

}  // namespace slider::planner
