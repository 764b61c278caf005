#include "slider/planner/local_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace slider::planner {

using core::Aabb;
using core::PolyPiece;
using core::Trajectory;

const char* toString(LocalFailure f) {
  switch (f) {
    case LocalFailure::kNone: return "none";
    case LocalFailure::kStartInvalid: return "start_invalid";
    case LocalFailure::kNoGuidePath: return "no_guide_path";
    case LocalFailure::kCorridorFailed: return "corridor_failed";
    case LocalFailure::kTrajectoryFailed: return "trajectory_failed";
    case LocalFailure::kCollision: return "collision";
  }
  return "unknown";
}

void LocalPlannerConfig::validate() const {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  auto pos = [&](double v, double hi) { return in(v, 0.0, hi) && v > 0.0; };
  if (!pos(v_max, 20.0)) throw std::invalid_argument("LocalPlannerConfig.v_max must be in (0, 20]");
  if (!pos(a_max, 30.0)) throw std::invalid_argument("LocalPlannerConfig.a_max must be in (0, 30]");
  if (!pos(yaw_rate_max, 10.0)) throw std::invalid_argument("LocalPlannerConfig.yaw_rate_max must be in (0, 10]");
  if (!pos(cruise_speed_ratio, 1.0)) throw std::invalid_argument("LocalPlannerConfig.cruise_speed_ratio must be in (0, 1]");
  if (!pos(alloc_accel_ratio, 1.0)) throw std::invalid_argument("LocalPlannerConfig.alloc_accel_ratio must be in (0, 1]");
  if (!pos(horizon_m, 200.0)) throw std::invalid_argument("LocalPlannerConfig.horizon_m must be in (0, 200]");
  if (!in(window_margin_m, 0.0, 20.0)) throw std::invalid_argument("LocalPlannerConfig.window_margin_m must be in [0, 20]");
  if (!pos(astar_resolution_m, 2.0)) throw std::invalid_argument("LocalPlannerConfig.astar_resolution_m must be in (0, 2]");
  if (astar_max_expansions < 100 || astar_max_expansions > 10000000)
    throw std::invalid_argument("LocalPlannerConfig.astar_max_expansions must be in [100, 1e7]");
  if (!in(astar_heuristic_weight, 1.0, 5.0)) throw std::invalid_argument("LocalPlannerConfig.astar_heuristic_weight must be in [1, 5]");
  if (!in(astar_search_margin_m, 0.5, 50.0)) throw std::invalid_argument("LocalPlannerConfig.astar_search_margin_m must be in [0.5, 50]");
  if (!in(corridor_seed_len_m, 0.2, 20.0)) throw std::invalid_argument("LocalPlannerConfig.corridor_seed_len_m must be in [0.2, 20]");
  if (!pos(corridor_max_grow_m, 20.0)) throw std::invalid_argument("LocalPlannerConfig.corridor_max_grow_m must be in (0, 20]");
  if (max_refine_iterations < 1 || max_refine_iterations > 100)
    throw std::invalid_argument("LocalPlannerConfig.max_refine_iterations must be in [1, 100]");
  if (!pos(check_dt_s, 0.1)) throw std::invalid_argument("LocalPlannerConfig.check_dt_s must be in (0, 0.1]");
  if (!in(yaw_view_dist_m, 0.0, 100.0)) throw std::invalid_argument("LocalPlannerConfig.yaw_view_dist_m must be in [0, 100]");
  if (!in(start_escape_m, 0.0, 5.0)) throw std::invalid_argument("LocalPlannerConfig.start_escape_m must be in [0, 5]");
  if (!in(corridor_slowdown, 1.0, 2.0)) throw std::invalid_argument("LocalPlannerConfig.corridor_slowdown must be in [1, 2]");
  if (!pos(min_plan_dist_m, 1.0)) throw std::invalid_argument("LocalPlannerConfig.min_plan_dist_m must be in (0, 1]");
  if (opt_max_pieces < 1 || opt_max_pieces > 200) throw std::invalid_argument("LocalPlannerConfig.opt_max_pieces must be in [1, 200]");
  if (!pos(opt_time_weight, 1e6)) throw std::invalid_argument("LocalPlannerConfig.opt_time_weight must be in (0, 1e6]");
  if (!pos(opt_limit_ratio, 1.0)) throw std::invalid_argument("LocalPlannerConfig.opt_limit_ratio must be in (0, 1]");
  if (opt_max_iterations < 1 || opt_max_iterations > 1000)
    throw std::invalid_argument("LocalPlannerConfig.opt_max_iterations must be in [1, 1000]");
  if (!in(keep_previous_min_s, 0.0, 10.0)) throw std::invalid_argument("LocalPlannerConfig.keep_previous_min_s must be in [0, 10]");
}

LocalPlanner::LocalPlanner(const LocalPlannerConfig& cfg) : cfg_(cfg) { cfg_.validate(); }

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// How deep p lies inside the inflated layer: the distance to the nearest free sample along
// 26 directions at resolution steps, up to max_m (0 when p itself is free, max_m when nothing
// free is found). Used while escaping from an inflated start: the trajectory may cross the
// inflated layer to get out, but never deeper into it than where it started.
// Depth resolution of inflatedDepth and the escape's slack, in cells (a whole cell let each
// replan sink 0.15 m, see check).
constexpr double kDepthStepCells = 0.25;

double inflatedDepth(const core::OccupancyQuery& map, const Vec3& p, double max_m) {
  if (!map.isInflated(p)) return 0.0;
  const double step = kDepthStepCells * map.resolution();
  double best = max_m;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Vec3 dir = Vec3(dx, dy, dz).normalized();
        for (double r = step; r < best; r += step) {
          if (!map.isInflated(p + dir * r)) {
            best = r;
            break;
          }
        }
      }
  return best;
}

// Splits segment a-b recursively until every piece's bounding box is free (pieces no shorter
// than twice the map resolution). Appends the pieces' end points to *ends when given.
bool seedBoxes(const Vec3& a, const Vec3& b, const core::OccupancyQuery& map, std::vector<std::pair<Vec3, Vec3>>* out,
               int depth = 0) {
  Aabb seed;
  seed.extend(a);
  seed.extend(b);
  if (map.boxFree(seed)) {
    if (out) out->push_back({a, b});
    return true;
  }
  if ((b - a).norm() <= 2 * map.resolution() || depth > 12) return false;
  const Vec3 m = 0.5 * (a + b);
  return seedBoxes(a, m, map, out, depth + 1) && seedBoxes(m, b, map, out, depth + 1);
}

// Time of a segment of length L from speed va to vb, cruise at most vc, acceleration a.
double segmentTime(double L, double va, double vb, double vc, double a) {
  const double vm = std::min(vc, std::sqrt(std::max(0.0, (2 * a * L + va * va + vb * vb) / 2)));
  const double vpk = std::max({vm, va, vb});
  const double s1 = std::max(0.0, (vpk * vpk - va * va) / (2 * a)), s2 = std::max(0.0, (vpk * vpk - vb * vb) / (2 * a));
  const double cruise = std::max(0.0, L - s1 - s2);
  return (vpk - va) / a + (vpk - vb) / a + cruise / std::max(vpk, 1e-3);
}

// Trapezoidal time allocation with speed caps at the waypoints from the turn angle
// (v <= sqrt(a * d / angle), d = half the shorter adjacent segment), rest at the end.
std::vector<double> allocate(const std::vector<Vec3>& w, double v0, double vc, double a, double min_t) {
  const std::size_t n = w.size();
  std::vector<double> cap(n, vc), L(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) L[k] = (w[k] - w[k - 1]).norm();
  cap[0] = v0;
  cap[n - 1] = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const Vec3 d0 = w[k] - w[k - 1], d1 = w[k + 1] - w[k];
    if (d0.norm() < 1e-9 || d1.norm() < 1e-9) continue;
    const double ang = std::acos(std::clamp(d0.dot(d1) / (d0.norm() * d1.norm()), -1.0, 1.0));
    const double d = 0.5 * std::min(L[k], L[k + 1]);
    if (ang > 1e-3) cap[k] = std::min(vc, std::sqrt(a * std::max(d, 0.05) / ang));
  }
  std::vector<double> v = cap;
  for (std::size_t k = 1; k < n; ++k) v[k] = std::min(v[k], std::sqrt(v[k - 1] * v[k - 1] + 2 * a * L[k]));
  for (std::size_t k = n - 1; k-- > 0;) v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2 * a * L[k + 1]));
  v[0] = std::max(v[0], 0.0);
  std::vector<double> T;
  for (std::size_t k = 1; k < n; ++k) T.push_back(std::max(min_t, segmentTime(L[k], v[k - 1], v[k], vc, a)));
  return T;
}

struct Peaks { double v = 0, a = 0; };
Peaks peaks(const std::vector<PolyPiece>& pcs, double dt) {
  Trajectory t;
  t.pieces = pcs;
  Peaks p;
  const double D = t.duration();
  for (double s = 0.0;; s += dt) {
    const double ss = std::min(s, D);
    const auto st = t.evaluateLocal(ss);
    p.v = std::max(p.v, st.velocity.norm());
    p.a = std::max(p.a, st.acceleration.norm());
    if (ss >= D) break;
  }
  return p;
}

Vec3 pieceEval(const PolyPiece& pc, double t, int deriv) {
  Vec3 r = Vec3::Zero();
  double tp = 1.0;  // t^(j - deriv)
  for (int j = deriv; j < 6; ++j, tp *= t) {
    double c = 1.0;
    for (int m = 0; m < deriv; ++m) c *= static_cast<double>(j - m);
    r += pc.coeffs.col(j) * (c * tp);
  }
  return r;
}

// Fills cubic yaw pieces. target(k) gives the wanted yaw at the end of piece k.
template <class TargetFn>
void planYaw(std::vector<PolyPiece>& pcs, double y0, double r0, double w_max, TargetFn target) {
  double y = y0, r = std::clamp(r0, -w_max, w_max);
  for (std::size_t k = 0; k < pcs.size(); ++k) {
    const double T = pcs[k].duration_s;
    double d = core::wrapAngle(target(k) - y);
    d = std::clamp(d, -0.6 * w_max * T, 0.6 * w_max * T);
    double r1 = 0.0;
    if (k + 1 < pcs.size()) {
      const double slope = d / T;
      r1 = std::clamp(slope, -0.5 * w_max, 0.5 * w_max);
    }
    Eigen::Vector4d c;
    for (int attempt = 0; attempt < 8; ++attempt) {
      c[0] = y;
      c[1] = r;
      c[2] = (3 * d - (2 * r + r1) * T) / (T * T);
      c[3] = (-2 * d + (r + r1) * T) / (T * T * T);
      // Peak |y'| on [0, T]: ends and the stationary point of the quadratic.
      double peak = std::max(std::abs(r), std::abs(r1));
      if (std::abs(c[3]) > 1e-12) {
        const double ts = -c[2] / (3 * c[3]);
        if (ts > 0 && ts < T) peak = std::max(peak, std::abs(c[1] + 2 * c[2] * ts + 3 * c[3] * ts * ts));
      }
      if (peak <= w_max * (1.0 - 1e-6)) break;
      d *= 0.5;
      r1 = 0.0;
      if (attempt == 6) d = 0.0;
    }
    pcs[k].yaw_coeffs = c;
    y = y + d;
    r = r1;
  }
}

PolyPiece holdPiece(const Vec3& p, double yaw, double T) {
  PolyPiece pc;
  pc.duration_s = T;
  pc.coeffs.col(0) = p;
  pc.yaw_coeffs[0] = yaw;
  return pc;
}

}  // namespace

TrajectoryCheck LocalPlanner::check(const Trajectory& traj, const core::OccupancyQuery& map, const Vec3* escape_from) const {
  TrajectoryCheck c;
  const double D = traj.duration();
  const auto s0 = traj.evaluateLocal(0.0);
  const double vlim = std::max(cfg_.v_max, s0.velocity.norm()) * (1 + 1e-3);
  const double alim = std::max(cfg_.a_max, s0.acceleration.norm()) * (1 + 1e-3);
  const double wlim = std::max(cfg_.yaw_rate_max, std::abs(s0.yaw_rate)) * (1 + 1e-3);
  bool escaping = escape_from != nullptr;
  const double depth_max = cfg_.start_escape_m + map.resolution();
  const double start_depth = escaping && cfg_.escape_never_deeper ? inflatedDepth(map, *escape_from, depth_max) : 0.0;
  for (double t = 0.0;; t += cfg_.check_dt_s) {
    const double tt = std::min(t, D);
    const auto s = traj.evaluateLocal(tt);
    // evaluateLocal zeroes derivatives past the end only; at tt == D they are the real ones.
    c.max_speed = std::max(c.max_speed, s.velocity.norm());
    c.max_accel = std::max(c.max_accel, s.acceleration.norm());
    c.max_yaw_rate = std::max(c.max_yaw_rate, std::abs(s.yaw_rate));
    if (escaping && (s.position - *escape_from).norm() > cfg_.start_escape_m) escaping = false;
    // Escaping: inflated samples are allowed, but none deeper than the start (a quarter cell of
    // slack for the direction sampling). A start 0.03 m inside the layer over a shelf top must
    // not let the trajectory sink onto the shelf (garage seed 1, collision at t = 26 s). The
    // depth was measured in whole cells with half a cell of slack: every 0.1 s replan could
    // sink up to 0.15 m deeper, and a robot at the ground layer's edge (0.5 m) sank to 0.33 m
    // (forest seed 1, greedy, 510.7 s, session 6).
    const bool hit = map.isInflated(s.position) &&
                     (!escaping || (cfg_.escape_never_deeper &&
                                    inflatedDepth(map, s.position, depth_max) > start_depth + kDepthStepCells * map.resolution()));
    if (hit && c.collision_free) {
      c.collision_free = false;
      c.first_collision_s = tt;
    }
    if (tt >= D) break;
  }
  c.within_limits = c.max_speed <= vlim && c.max_accel <= alim && c.max_yaw_rate <= wlim;
  return c;
}

bool LocalPlanner::isBlocked(const Trajectory& traj, const core::OccupancyQuery& map, core::TimeNs now_ns) const {
  if (traj.pieces.empty()) return false;
  const double D = traj.duration();
  for (double t = std::max(0.0, core::toSec(now_ns - traj.start_time_ns));; t += cfg_.check_dt_s) {
    const double tt = std::min(t, D);
    if (map.isInflated(traj.evaluateLocal(tt).position)) return true;
    if (tt >= D) break;
  }
  return false;
}

Vec3 LocalPlanner::localGoal(const std::vector<Vec3>& ref, const core::OccupancyQuery& map, bool* reaches_end,
                             double* walked_m) const {
  if (reaches_end) *reaches_end = true;
  if (walked_m) *walked_m = 0.0;
  if (ref.empty()) return Vec3::Zero();
  const Aabb win = map.windowBounds().shrunk(cfg_.window_margin_m);
  Vec3 goal = ref.front();
  double walked = 0.0;
  const double step = std::max(0.05, map.resolution());
  for (std::size_t k = 1; k < ref.size(); ++k) {
    const Vec3 a = ref[k - 1], b = ref[k];
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 1; i <= n; ++i) {
      const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
      const double w = walked + len * static_cast<double>(i) / n;
      if (w > cfg_.horizon_m || !win.contains(p)) {
        if (reaches_end) *reaches_end = false;
        return goal;
      }
      goal = p;
      if (walked_m) *walked_m = w;
    }
    walked += len;
  }
  return goal;
}

std::vector<Vec3> LocalPlanner::guidePath(const Vec3& start, const Vec3& goal, const std::vector<Vec3>& ref,
                                          const core::OccupancyQuery& map, LocalPlanStats& stats) const {
  // Search box.
  Aabb box;
  box.extend(start);
  box.extend(goal);
  const Aabb win = map.windowBounds();
  for (const auto& p : ref)
    if (win.contains(p)) box.extend(p);
  box.min -= Vec3::Constant(cfg_.astar_search_margin_m);
  box.max += Vec3::Constant(cfg_.astar_search_margin_m);
  box.min = box.min.cwiseMax(win.min);
  box.max = box.max.cwiseMin(win.max);
  box.extend(start);
  box.extend(goal);
  double res = std::max(cfg_.astar_resolution_m, map.resolution());
  Eigen::Vector3i dim;
  auto dims = [&] {
    for (int k = 0; k < 3; ++k) dim[k] = static_cast<int>(std::floor((box.max[k] - box.min[k]) / res)) + 1;
    return static_cast<double>(dim[0]) * dim[1] * dim[2];
  };
  const double kMaxCells = 4e6;
  double cells = dims();
  if (cells > kMaxCells) { res *= std::cbrt(cells / kMaxCells) * 1.01; cells = dims(); }
  const auto N = static_cast<std::size_t>(cells);
  auto idxOf = [&](const Vec3& p) {
    Eigen::Vector3i i;
    for (int k = 0; k < 3; ++k) i[k] = std::clamp(static_cast<int>(std::lround((p[k] - box.min[k]) / res)), 0, dim[k] - 1);
    return i;
  };
  auto lin = [&](const Eigen::Vector3i& i) { return static_cast<std::size_t>((i.z() * dim.y() + i.y()) * dim.x() + i.x()); };
  auto center = [&](std::size_t l) {
    const int x = static_cast<int>(l % static_cast<std::size_t>(dim.x()));
    const int y = static_cast<int>((l / static_cast<std::size_t>(dim.x())) % static_cast<std::size_t>(dim.y()));
    const int z = static_cast<int>(l / (static_cast<std::size_t>(dim.x()) * static_cast<std::size_t>(dim.y())));
    return Vec3(box.min.x() + x * res, box.min.y() + y * res, box.min.z() + z * res);
  };
  std::vector<float> g(N, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> parent(N, -1);
  std::vector<std::uint8_t> state(N, 0);  // bit0 tested, bit1 blocked, bit2 closed
  // A cell is free when every map cell touching its cube is free: then any straight move
  // between two free neighbours stays in the union of their cubes and can be boxed.
  const double half = 0.5 * res;
  auto blocked = [&](std::size_t l) {
    if (!(state[l] & 1)) {
      const Vec3 c = center(l);
      const bool b = map.isInflated(c) || !map.boxFree(Aabb{c - Vec3::Constant(half), c + Vec3::Constant(half)});
      state[l] |= static_cast<std::uint8_t>(1 | (b ? 2 : 0));
    }
    return (state[l] & 2) != 0;
  };
  const Eigen::Vector3i si = idxOf(start), gi = idxOf(goal);
  const std::size_t s_l = lin(si), g_l = lin(gi);
  state[s_l] = 1;  // the start is always usable (escape from the inflated layer)
  if (!map.isInflated(goal)) state[g_l] = 1;  // the goal point is free: its cell is usable
  const Vec3 goal_c = center(g_l);
  using Item = std::pair<float, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  g[s_l] = 0.0f;
  const double hw = cfg_.astar_heuristic_weight;
  open.push({static_cast<float>(hw * (center(s_l) - goal_c).norm()), s_l});
  std::size_t best_l = s_l;
  double best_h = (center(s_l) - goal_c).norm();
  bool reached = false;
  int expansions = 0;
  while (!open.empty() && expansions < cfg_.astar_max_expansions) {
    const auto [f, u] = open.top();
    open.pop();
    if (state[u] & 4) continue;
    state[u] |= 4;
    ++expansions;
    const Vec3 cu = center(u);
    const double h = (cu - goal_c).norm();
    if (h < best_h) { best_h = h; best_l = u; }
    if (u == g_l) { reached = true; best_l = u; break; }
    const int ux = static_cast<int>(u % static_cast<std::size_t>(dim.x()));
    const int uy = static_cast<int>((u / static_cast<std::size_t>(dim.x())) % static_cast<std::size_t>(dim.y()));
    const int uz = static_cast<int>(u / (static_cast<std::size_t>(dim.x()) * static_cast<std::size_t>(dim.y())));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          const Eigen::Vector3i n(ux + dx, uy + dy, uz + dz);
          if ((n.array() < 0).any() || (n.array() >= dim.array()).any()) continue;
          const std::size_t v = lin(n);
          if ((state[v] & 4) || blocked(v)) continue;
          const double ng = static_cast<double>(g[u]) + res * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          if (ng < static_cast<double>(g[v])) {
            g[v] = static_cast<float>(ng);
            parent[v] = static_cast<std::int32_t>(u);
            open.push({static_cast<float>(ng + hw * (center(v) - goal_c).norm()), v});
          }
        }
  }
  stats.astar_expansions = expansions;
  stats.guide_reached_goal = reached;
  std::vector<Vec3> path;
  for (std::int64_t l = static_cast<std::int64_t>(best_l); l >= 0; l = parent[static_cast<std::size_t>(l)])
    path.push_back(center(static_cast<std::size_t>(l)));
  std::reverse(path.begin(), path.end());
  // Exact start and goal; the moves start -> start cell centre and goal cell centre -> goal
  // stay inside those cells' cubes.
  if ((path.front() - start).norm() > 1e-9) path.insert(path.begin(), start);
  if (reached && !map.isInflated(goal) && (path.back() - goal).norm() > 1e-9) path.push_back(goal);
  // Shortcut with inflated line of sight.
  std::vector<Vec3> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && map.lineFree(path[i], path[j + 1], true) &&
           seedBoxes(path[i], path[j + 1], map, nullptr))
      ++j;
    out.push_back(path[j]);
    i = j;
  }
  stats.guide_points = static_cast<int>(out.size());
  return out;
}

std::vector<Aabb> LocalPlanner::corridor(const std::vector<Vec3>& path, const core::OccupancyQuery& map,
                                         std::vector<Vec3>& waypoints, LocalPlanStats& stats) const {
  const double res = map.resolution();
  const Aabb win = map.windowBounds();
  waypoints.clear();
  std::vector<Aabb> boxes;
  if (path.size() < 2) return boxes;
  const std::vector<Vec3>& pts = path;
  waypoints.push_back(pts.front());
  auto grow = [&](Aabb b) {
    const Aabb seed = b;
    bool can[6] = {true, true, true, true, true, true};
    bool any = true;
    while (any) {
      any = false;
      for (int f = 0; f < 6; ++f) {
        if (!can[f]) continue;
        const int ax = f / 2;
        const bool up = f % 2;
        Aabb slab = b;
        if (up) {
          const double nv = b.max[ax] + res;
          if (nv > seed.max[ax] + cfg_.corridor_max_grow_m || nv > win.max[ax]) { can[f] = false; continue; }
          slab.min[ax] = slab.max[ax] = nv;
        } else {
          const double nv = b.min[ax] - res;
          if (nv < seed.min[ax] - cfg_.corridor_max_grow_m || nv < win.min[ax]) { can[f] = false; continue; }
          slab.min[ax] = slab.max[ax] = nv;
        }
        if (!map.boxFree(slab)) { can[f] = false; continue; }
        if (up) b.max[ax] = slab.max[ax]; else b.min[ax] = slab.min[ax];
        any = true;
      }
    }
    return b;
  };
  // Seeds: the segment's bounding box when free, else halves recursively.
  for (std::size_t k = 1; k < pts.size(); ++k) {
    std::vector<std::pair<Vec3, Vec3>> seeds;
    if (seedBoxes(pts[k - 1], pts[k], map, &seeds)) {
      for (const auto& [a, b] : seeds) {
        // Long free seeds are cut into pieces (sub-boxes of a free box are free).
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / cfg_.corridor_seed_len_m)));
        for (int i = 1; i <= n; ++i) {
          const Vec3 p0 = a + (b - a) * (static_cast<double>(i - 1) / n), p1 = a + (b - a) * (static_cast<double>(i) / n);
          Aabb seed;
          seed.extend(p0);
          seed.extend(p1);
          boxes.push_back(grow(seed));
          waypoints.push_back(p1);
        }
      }
      continue;
    }
    if ((pts[k - 1] - path.front()).norm() <= cfg_.start_escape_m) {
      // Leaving the start's neighbourhood where no free box fits (start inside or next to
      // the inflated layer): this piece is not boxed; the dense map check still applies
      // (outside the escape radius when the start itself is inflated).
      boxes.push_back(win);
      waypoints.push_back(pts[k]);
      continue;
    }
    stats.corridor_boxes = static_cast<int>(boxes.size());
    boxes.clear();
    waypoints.clear();
    return boxes;
  }
  stats.corridor_boxes = static_cast<int>(boxes.size());
  return boxes;
}

LocalPlanResult LocalPlanner::plan(const PlanStart& start, const std::vector<Vec3>& reference_w, double goal_yaw_rad,
                                   const core::OccupancyQuery& map, core::TimeNs now_ns,
                                   const Trajectory* previous, const Vec3* via_w) const {
  if (!core::allFinite(start.position_w) || !core::allFinite(start.velocity_w) ||
      !core::allFinite(start.acceleration_w) || !std::isfinite(start.yaw_rad) || !std::isfinite(start.yaw_rate))
    throw std::invalid_argument("LocalPlanner::plan: start state is not finite");
  if (!std::isfinite(goal_yaw_rad)) throw std::invalid_argument("LocalPlanner::plan: goal yaw is not finite");
  if (via_w != nullptr && !core::allFinite(*via_w)) throw std::invalid_argument("LocalPlanner::plan: via point is not finite");
  for (const auto& p : reference_w)
    if (!core::allFinite(p)) throw std::invalid_argument("LocalPlanner::plan: reference path holds a non-finite point");

  auto fail = [&](LocalFailure f, const std::string& why, LocalPlanResult partial) {
    LocalPlanResult r;
    const double kept_left = keepableLeft(start, previous, map, now_ns);
    if (kept_left > 0.0) {
      r.trajectory = *previous;
      r.stats.detail = "kept the previous trajectory (" + std::to_string(kept_left).substr(0, 4) + " s left)";
    } else {
      r = brake(start, previous, map, now_ns);
    }
    r.success = false;
    r.local_goal_w = partial.local_goal_w;
    r.guide_path_w = std::move(partial.guide_path_w);
    r.corridor = std::move(partial.corridor);
    const std::string brake_detail = r.stats.detail;
    r.stats = partial.stats;
    r.stats.failure = f;
    r.stats.detail = why + "; " + brake_detail;
    return r;
  };

  LocalPlanResult res;
  std::vector<Vec3> ref = reference_w;
  if (ref.empty()) ref.push_back(start.position_w);
  if ((ref.front() - start.position_w).norm() > 1e-6) ref.insert(ref.begin(), start.position_w);
  bool reaches_end = true;
  double lg_walked = 0.0;
  Vec3 lg = localGoal(ref, map, &reaches_end, &lg_walked);
  // A* cells around a point are free (the goal's and the via's test).
  const double hc = 0.5 * std::max(cfg_.astar_resolution_m, map.resolution());
  auto cellFree = [&](const Vec3& p) {
    return !map.isInflated(p) && map.boxFree(Aabb{p - Vec3::Constant(hc), p + Vec3::Constant(hc)});
  };
  // The via: a vertex of the reference before the local goal. Not free: the reference ends
  // there (the local goal walks back from it below).
  const Vec3* via = nullptr;
  if (via_w != nullptr) {
    double s = 0.0;
    for (std::size_t k = 1; k < ref.size(); ++k) {
      s += (ref[k] - ref[k - 1]).norm();
      if ((ref[k] - *via_w).norm() >= 1e-6) continue;
      if (s + cfg_.min_plan_dist_m < lg_walked) {
        if (!cellFree(*via_w)) {
          lg = *via_w;
          reaches_end = true;
        } else if ((*via_w - start.position_w).norm() >= cfg_.min_plan_dist_m) {
          via = via_w;
        }
      }
      break;
    }
  }
  // A goal inside (or touching) the inflated layer: walk back toward the start to a point
  // whose A* cell is free.
  const Vec3 lg_wanted = lg;
  if (!cellFree(lg)) {
    const Vec3 to_start = start.position_w - lg;
    const double len = to_start.norm();
    for (double s = map.resolution(); s < len; s += map.resolution()) {
      const Vec3 p = lg + to_start * (s / len);
      if (cellFree(p)) { lg = p; break; }
    }
    reaches_end = false;
  }

  const double speed0 = start.velocity_w.norm();
  std::vector<Vec3> guide;
  if ((lg - start.position_w).norm() < cfg_.min_plan_dist_m) {
    guide = {start.position_w, lg};
    // At the local goal, or walked back from it all the way to the start: no progress is
    // possible (forest seed 2, session 10: such a goal held the robot still
    // for the whole 8 s progress timeout, 95 s of 900 s in all, as a "successful" hold).
    res.stats.guide_reached_goal = (lg_wanted - start.position_w).norm() < cfg_.min_plan_dist_m;
    res.stats.guide_points = 2;
  } else if (via != nullptr) {
    // To the via and on from it: the via is a guide point, so a waypoint of the trajectory.
    guide = guidePath(start.position_w, *via, ref, map, res.stats);
    if (res.stats.guide_reached_goal) {
      LocalPlanStats on_stats;
      const std::vector<Vec3> on = guidePath(*via, lg, ref, map, on_stats);
      res.stats.astar_expansions += on_stats.astar_expansions;
      if (on_stats.guide_reached_goal && on.size() >= 2) {
        guide.insert(guide.end(), on.begin() + 1, on.end());
        res.stats.guide_points = static_cast<int>(guide.size());
      } else {
        lg = *via;  // nothing goes on past the via inside the window: stop there
        reaches_end = true;
      }
    }
  } else {
    guide = guidePath(start.position_w, lg, ref, map, res.stats);
  }
  res.local_goal_w = lg;
  res.guide_path_w = guide;
  if (!res.stats.guide_reached_goal && !cfg_.allow_partial_guide)
    return fail(LocalFailure::kNoGuidePath, "local goal not reachable inside the window", res);
  if (guide.size() < 2 || (guide.back() - start.position_w).norm() < cfg_.min_plan_dist_m) {
    if (speed0 < 0.1 && !map.isInflated(start.position_w)) {
      // Already there (or no progress possible): hold and turn toward the goal yaw.
      std::vector<PolyPiece> pcs{holdPiece(start.position_w, start.yaw_rad, 1.0)};
      planYaw(pcs, start.yaw_rad, start.yaw_rate, cfg_.yaw_rate_max, [&](std::size_t) { return goal_yaw_rad; });
      res.trajectory.pieces = pcs;
      res.trajectory.stamp_ns = now_ns;
      res.trajectory.start_time_ns = now_ns;
      res.success = res.stats.guide_reached_goal;
      res.stats.pieces = 1;
      if (!res.success) {
        res.stats.failure = LocalFailure::kNoGuidePath;
        res.stats.detail = "no progress toward the local goal possible inside the window";
      }
      return res;
    }
    if (guide.size() < 2) return fail(LocalFailure::kNoGuidePath, "guide path empty", res);
  }

  std::vector<Vec3> w;
  std::vector<Aabb> boxes = corridor(guide, map, w, res.stats);
  res.corridor = boxes;
  if (boxes.empty()) return fail(LocalFailure::kCorridorFailed, "no free box around a guide segment", res);

  const Vec3 dir0 = (w[1] - w[0]).normalized();
  const double v_along = std::max(0.0, start.velocity_w.dot(dir0));
  std::vector<double> T = allocate(w, v_along, cfg_.cruise_speed_ratio * cfg_.v_max,
                                   cfg_.alloc_accel_ratio * cfg_.a_max, 0.05);
  const double vl = std::max(cfg_.v_max, speed0), al = std::max(cfg_.a_max, start.acceleration_w.norm());
  // Piece k outside its box (boxes[box_of[k]]), sampled every check_dt_s.
  auto outside = [&](const std::vector<PolyPiece>& p, const std::vector<int>& box_of) {
    std::vector<std::size_t> bad;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Aabb& b = boxes[static_cast<std::size_t>(box_of[k])];
      const Aabb bt{b.min - Vec3::Constant(1e-6), b.max + Vec3::Constant(1e-6)};
      for (double t = 0.0;; t += cfg_.check_dt_s) {
        const double tt = std::min(t, p[k].duration_s);
        if (!bt.contains(pieceEval(p[k], tt, 0))) { bad.push_back(k); break; }
        if (tt >= p[k].duration_s) break;
      }
    }
    return bad;
  };
  // Per piece max(peak speed / vl, sqrt(peak acceleration / al)): > 1 is over the limits.
  auto limitRatio = [&](const PolyPiece& pc) {
    double pv = 0.0, pa = 0.0;
    for (double t = 0.0;; t += cfg_.check_dt_s) {
      const double tt = std::min(t, pc.duration_s);
      pv = std::max(pv, pieceEval(pc, tt, 1).norm());
      pa = std::max(pa, pieceEval(pc, tt, 2).norm());
      if (tt >= pc.duration_s) break;
    }
    return std::max(pv / vl, std::sqrt(pa / al));
  };
  std::vector<PolyPiece> pcs;
  bool ok = false, left_corridor = false;
  int it = 0;
  // Optimisation: the inner waypoints move inside their boxes (the via stays) and the
  // durations shrink against the jerk, under soft box / limit penalties; the result is used
  // when it is exactly inside the boxes and the limits, else the refinement below runs.
  if (cfg_.optimize && boxes.size() <= static_cast<std::size_t>(cfg_.opt_max_pieces)) {
    // One piece per box (cutting the first box into 2 or 3 pieces, room to brake or turn, was
    // slower on the closed-loop bench: forest switch 3.86 -> 3.62 / 3.48 m/s).
    std::vector<Vec3> wo = w;
    std::vector<double> To = T;
    std::vector<int> box_of_o(boxes.size());
    for (std::size_t k = 0; k < boxes.size(); ++k) box_of_o[k] = static_cast<int>(k);
    std::vector<bool> fixed(w.size(), false);
    for (std::size_t k = 0; via != nullptr && k < w.size(); ++k) fixed[k] = (w[k] - *via).norm() < 1e-9;
    CorridorOptConfig oc;
    oc.v_max = vl;
    oc.a_max = al;
    oc.time_weight = cfg_.opt_time_weight;
    oc.limit_ratio = cfg_.opt_limit_ratio;
    oc.max_iterations = cfg_.opt_max_iterations;
    CorridorOptStats os;
    try {
      if (optimizeInCorridor(boxes, wo, To, start.velocity_w, start.acceleration_w, fixed, oc, &os)) {
        std::vector<PolyPiece> po = solveMinJerk(wo, To, start.velocity_w, start.acceleration_w, Vec3::Zero(), Vec3::Zero());
        bool within = outside(po, box_of_o).empty();
        for (std::size_t k = 0; within && k < po.size(); ++k) within = limitRatio(po[k]) <= 1.0;
        if (within) {
          pcs = std::move(po);
          w = std::move(wo);
          T = std::move(To);
          ok = true;
        }
      }
    } catch (const std::exception&) {
      // degenerate system: the refinement below decides
    }
    res.stats.opt_iterations = os.iterations;
    res.stats.optimized = ok;
  }
  // Refinement: pieces leaving their box are split (contain), pieces over the limits are
  // stretched. Without contain only the limits are enforced and the dense check below is the
  // safety test (the corridor is how a trajectory is found, the dense check what it must pass).
  const std::vector<Vec3> w0 = w;
  const std::vector<double> T0 = T;
  auto refine = [&](bool contain) {
    w = w0;
    T = T0;
    std::vector<int> box_of(boxes.size());
    for (std::size_t k = 0; k < boxes.size(); ++k) box_of[k] = static_cast<int>(k);
    ok = false;
    for (it = 0; it < cfg_.max_refine_iterations && !ok; ++it) {
      try {
        pcs = solveMinJerk(w, T, start.velocity_w, start.acceleration_w, Vec3::Zero(), Vec3::Zero());
      } catch (const std::exception&) {
        break;  // degenerate system: reported as kTrajectoryFailed below
      }
      const std::vector<std::size_t> bad = contain ? outside(pcs, box_of) : std::vector<std::size_t>{};
      left_corridor = !bad.empty();
      if (!bad.empty() && pcs.size() + bad.size() <= 80) {
        for (auto kit = bad.rbegin(); kit != bad.rend(); ++kit) {
          const std::size_t k = *kit;
          const Vec3 m = 0.5 * (w[k] + w[k + 1]);
          w.insert(w.begin() + static_cast<std::ptrdiff_t>(k + 1), m);
          const double half = 0.5 * T[k] * cfg_.corridor_slowdown;
          T[k] = half;
          T.insert(T.begin() + static_cast<std::ptrdiff_t>(k + 1), half);
          box_of.insert(box_of.begin() + static_cast<std::ptrdiff_t>(k + 1), box_of[k]);
        }
        continue;
      }
      if (!bad.empty()) break;
      // Limits per piece: stretch only the pieces that exceed them (and their neighbours a bit).
      std::vector<double> scale(pcs.size(), 1.0);
      bool over = false;
      for (std::size_t k = 0; k < pcs.size(); ++k) {
        const double r = limitRatio(pcs[k]);
        if (r > 1.0) {
          over = true;
          const double f = std::clamp(r * 1.05, 1.05, 1.6);
          scale[k] = std::max(scale[k], f);
          if (k > 0) scale[k - 1] = std::max(scale[k - 1], std::sqrt(f));
          if (k + 1 < pcs.size()) scale[k + 1] = std::max(scale[k + 1], std::sqrt(f));
        }
      }
      if (!over) { ok = true; break; }
      for (std::size_t k = 0; k < T.size(); ++k) T[k] *= scale[k];
    }
  };
  if (!ok) refine(true);
  if (!ok && cfg_.relax_corridor) {
    const int rounds = it;
    refine(false);
    res.stats.corridor_relaxed = true;
    it += rounds;
  }
  res.stats.refine_iterations = it + (ok ? 1 : 0);
  res.stats.left_corridor = !ok && left_corridor;
  if (!ok)
    return fail(LocalFailure::kTrajectoryFailed,
                "no trajectory inside the corridor within the limits (" + std::to_string(pcs.size()) + " pieces, " +
                    std::to_string(boxes.size()) + " boxes, " + std::to_string(it) + " rounds, last: " +
                    (left_corridor ? "left the corridor" : "over the limits") + ")", res);

  // Yaw: along the direction of travel, turning to the goal yaw near the end.
  std::vector<double> remaining(w.size(), 0.0);
  for (std::size_t k = w.size() - 1; k-- > 0;) remaining[k] = remaining[k + 1] + (w[k + 1] - w[k]).norm();
  double last_travel = start.yaw_rad;
  planYaw(pcs, start.yaw_rad, start.yaw_rate, cfg_.yaw_rate_max, [&](std::size_t k) {
    if (reaches_end && remaining[k + 1] < cfg_.yaw_view_dist_m) return goal_yaw_rad;
    const Vec3 v = pieceEval(pcs[k], pcs[k].duration_s, 1);
    const Vec3 d = v.head<2>().norm() > 0.5 ? v : (w[k + 1] - w[k]);
    if (d.head<2>().norm() > 1e-3) last_travel = std::atan2(d.y(), d.x());
    return last_travel;
  });

  res.trajectory.pieces = pcs;
  res.trajectory.stamp_ns = now_ns;
  res.trajectory.start_time_ns = now_ns;
  res.stats.pieces = static_cast<int>(pcs.size());
  const bool start_inflated = map.isInflated(start.position_w);
  const TrajectoryCheck chk = check(res.trajectory, map, start_inflated ? &start.position_w : nullptr);
  res.stats.max_speed = chk.max_speed;
  res.stats.max_accel = chk.max_accel;
  res.stats.max_yaw_rate = chk.max_yaw_rate;
  if (!chk.collision_free)
    return fail(LocalFailure::kCollision, "trajectory hits the inflated map", res);
  if (!chk.within_limits) return fail(LocalFailure::kTrajectoryFailed, "trajectory exceeds the limits", res);
  res.success = true;
  if (!res.stats.guide_reached_goal) res.stats.detail = "partial guide path (local goal not reachable in the window)";
  return res;
}

double LocalPlanner::keepableLeft(const PlanStart& start, const Trajectory* previous, const core::OccupancyQuery& map,
                                  core::TimeNs now_ns) const {
  if (cfg_.keep_previous_min_s <= 0.0 || previous == nullptr || previous->pieces.empty()) return 0.0;
  const double t = core::toSec(now_ns - previous->start_time_ns);
  const double left = previous->duration() - t;
  if (t < 0.0 || left < cfg_.keep_previous_min_s) return 0.0;
  // The start state came from the trajectory (the robot follows it), not from odometry.
  if ((previous->evaluateLocal(t).position - start.position_w).norm() > 1e-6) return 0.0;
  if (isBlocked(*previous, map, now_ns)) return 0.0;
  return left;
}

LocalPlanResult LocalPlanner::brake(const PlanStart& start, const Trajectory* previous, const core::OccupancyQuery& map,
                                    core::TimeNs now_ns) const {
  if (!core::allFinite(start.position_w) || !core::allFinite(start.velocity_w) ||
      !core::allFinite(start.acceleration_w) || !std::isfinite(start.yaw_rad) || !std::isfinite(start.yaw_rate))
    throw std::invalid_argument("LocalPlanner::brake: start state is not finite");
  LocalPlanResult res;
  res.braking = true;
  res.trajectory.stamp_ns = now_ns;
  res.trajectory.start_time_ns = now_ns;
  const double v0 = start.velocity_w.norm();
  const bool start_inflated = map.isInflated(start.position_w);
  const Vec3* esc = start_inflated ? &start.position_w : nullptr;
  auto finish = [&](std::vector<PolyPiece> pcs, const std::string& detail) {
    planYaw(pcs, start.yaw_rad, start.yaw_rate, cfg_.yaw_rate_max, [&](std::size_t) { return start.yaw_rad; });
    res.trajectory.pieces = std::move(pcs);
    res.stats.pieces = static_cast<int>(res.trajectory.pieces.size());
    res.stats.detail = detail;
    const auto c = check(res.trajectory, map, esc);
    res.stats.max_speed = c.max_speed;
    res.stats.max_accel = c.max_accel;
    res.stats.max_yaw_rate = c.max_yaw_rate;
    return c;
  };
  if (v0 > 0.05) {
    const double a_b = 0.6 * cfg_.a_max;
    const double d_stop = v0 * v0 / (2 * a_b);
    // Candidate 1: along the previous trajectory.
    std::vector<std::vector<Vec3>> candidates;
    if (previous != nullptr && !previous->pieces.empty()) {
      const double D = previous->duration();
      double t = std::max(0.0, core::toSec(now_ns - previous->start_time_ns));
      const Vec3 p_prev = previous->evaluateLocal(t).position;
      if ((p_prev - start.position_w).norm() < 0.5) {
        std::vector<Vec3> w{start.position_w};
        double s = 0.0;
        Vec3 last = p_prev;
        while (t < D && s < d_stop) {
          t = std::min(D, t + cfg_.check_dt_s);
          const Vec3 p = previous->evaluateLocal(t).position;
          s += (p - last).norm();
          last = p;
          if ((p - w.back()).norm() >= 0.5 || s >= d_stop) w.push_back(p);
        }
        if (w.size() >= 2 && s > 0.3 * d_stop) candidates.push_back(w);
      }
    }
    // Candidate 2: straight along the velocity.
    candidates.push_back({start.position_w, start.position_w + start.velocity_w / v0 * d_stop});
    for (std::size_t ci = 0; ci < candidates.size(); ++ci) {
      const auto& w = candidates[ci];
      std::vector<double> T = allocate(w, v0, v0, a_b, 0.05);
      for (int it = 0; it < 12; ++it) {
        const auto pcs = solveMinJerk(w, T, start.velocity_w, start.acceleration_w, Vec3::Zero(), Vec3::Zero());
        const Peaks pk = peaks(pcs, cfg_.check_dt_s);
        if (pk.a <= std::max(cfg_.a_max, start.acceleration_w.norm()) && pk.v <= std::max(cfg_.v_max, v0) * (1 + 1e-3)) {
          const auto c = finish(pcs, ci + 1 < candidates.size() ? "brake along the previous trajectory" : "brake along the velocity");
          if (c.collision_free) return res;
          break;
        }
        for (auto& t : T) t *= 1.15;
      }
    }
  }
  finish({holdPiece(start.position_w, start.yaw_rad, 1.0)},
         v0 > 0.05 ? "no collision-free braking trajectory: hold position" : "hold position");
  return res;
}

}  // namespace slider::planner
