#include "slider/planner/atsp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace slider::planner {

void AtspConfig::validate() const {
  if (exact_max_nodes < 1 || exact_max_nodes > 16)
    throw std::invalid_argument("AtspConfig.exact_max_nodes must be in [1, 16]");
  if (ils_iterations < 0 || ils_iterations > 100000)
    throw std::invalid_argument("AtspConfig.ils_iterations must be in [0, 100000]");
  if (ils_work_budget < 1 || ils_work_budget > 1000000000L)
    throw std::invalid_argument("AtspConfig.ils_work_budget must be in [1, 1e9]");
  if (warm_ils_work_budget < 1 || warm_ils_work_budget > 1000000000L)
    throw std::invalid_argument("AtspConfig.warm_ils_work_budget must be in [1, 1e9]");
  if (or_opt_max_len < 1 || or_opt_max_len > 10)
    throw std::invalid_argument("AtspConfig.or_opt_max_len must be in [1, 10]");
}

namespace {

// Checks the matrix and replaces +inf by a large finite penalty so that sums stay ordered.
Eigen::MatrixXd sanitize(const Eigen::MatrixXd& cost) {
  if (cost.rows() != cost.cols())
    throw std::invalid_argument("solveOpenAtsp: cost matrix must be square");
  double max_finite = 0.0;
  for (Eigen::Index i = 0; i < cost.rows(); ++i)
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      const double c = cost(i, j);
      if (std::isnan(c)) throw std::invalid_argument("solveOpenAtsp: NaN cost at (" + std::to_string(i) + "," + std::to_string(j) + ")");
      if (c < 0.0) throw std::invalid_argument("solveOpenAtsp: negative cost at (" + std::to_string(i) + "," + std::to_string(j) + ")");
      if (std::isfinite(c)) max_finite = std::max(max_finite, c);
    }
  const double big = 1e6 * (1.0 + max_finite);
  Eigen::MatrixXd c = cost;
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (!std::isfinite(c.data()[i])) c.data()[i] = big;
  return c;
}

AtspResult heldKarp(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows());
  AtspResult r;
  r.exact = true;
  if (n == 0) return r;
  if (n == 1) { r.order = {0}; return r; }
  const int m = n - 1;  // nodes 1..n-1 are bit 0..m-1
  const std::size_t full = (std::size_t{1} << m);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dp(full * static_cast<std::size_t>(m), inf);
  std::vector<std::int8_t> parent(full * static_cast<std::size_t>(m), -1);
  auto at = [m](std::size_t mask, int j) { return mask * static_cast<std::size_t>(m) + static_cast<std::size_t>(j); };
  for (int j = 0; j < m; ++j) dp[at(std::size_t{1} << j, j)] = c(0, j + 1);
  for (std::size_t mask = 1; mask < full; ++mask) {
    for (int j = 0; j < m; ++j) {
      if (!(mask & (std::size_t{1} << j))) continue;
      const double base = dp[at(mask, j)];
      if (!std::isfinite(base)) continue;
      for (int k = 0; k < m; ++k) {
        if (mask & (std::size_t{1} << k)) continue;
        const std::size_t nm = mask | (std::size_t{1} << k);
        const double v = base + c(j + 1, k + 1);
        if (v < dp[at(nm, k)]) { dp[at(nm, k)] = v; parent[at(nm, k)] = static_cast<std::int8_t>(j); }
      }
    }
  }
  int best_j = 0;
  for (int j = 1; j < m; ++j)
    if (dp[at(full - 1, j)] < dp[at(full - 1, best_j)]) best_j = j;
  r.cost = dp[at(full - 1, best_j)];
  std::vector<int> rev;
  std::size_t mask = full - 1;
  int j = best_j;
  while (j >= 0) {
    rev.push_back(j + 1);
    const int pj = parent[at(mask, j)];
    mask &= ~(std::size_t{1} << j);
    j = pj;
  }
  r.order.push_back(0);
  r.order.insert(r.order.end(), rev.rbegin(), rev.rend());
  return r;
}

class LocalSearch {
 public:
  // ct_: the costs transposed, so that a row of c (costs out of one node) is a contiguous
  // column as well.
  LocalSearch(const Eigen::MatrixXd& c, int or_max) : c_(c), ct_(c.transpose()), or_max_(or_max) {}

  // Runs 2-opt (reversal cost counted both ways) and Or-opt (both orientations) to a local
  // optimum. Returns the number of improving moves applied.
  int run(std::vector<int>& p) {
    int moves = 0;
    bool improved = true;
    while (improved) {
      improved = false;
      prefix(p);
      if (twoOpt(p)) { improved = true; ++moves; }
      if (orOpt(p)) { improved = true; ++moves; }
      if (swapNodes(p)) { improved = true; ++moves; }
    }
    return moves;
  }

 private:
  double cc(int a, int b) const { return c_(a, b); }

  // Cumulative costs forward (F_) and backward (B_) along p, and each edge's cost (E_[k]: p[k]
  // to p[k + 1]).
  void prefix(const std::vector<int>& p) {
    const std::size_t n = p.size();
    F_.assign(n, 0.0);
    B_.assign(n, 0.0);
    E_.assign(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      E_[k - 1] = cc(p[k - 1], p[k]);
      F_[k] = F_[k - 1] + E_[k - 1];
      B_[k] = B_[k - 1] + cc(p[k], p[k - 1]);
    }
  }

  bool twoOpt(std::vector<int>& p) {
    const int n = static_cast<int>(p.size());
    constexpr double kEps = 1e-9;
    bool any = false;
    for (int i = 1; i < n - 1; ++i) {
      // Costs out of p[i - 1] (not moved by a reversal of [i, j]) and out of p[i] (moved).
      const double* from_prev = ct_.col(p[i - 1]).data();
      const double* from_i = ct_.col(p[i]).data();
      for (int j = i + 1; j < n; ++j) {
        const bool has_next = j < n - 1;
        const double before = E_[i - 1] + (F_[j] - F_[i]) + (has_next ? E_[j] : 0.0);
        const double after = from_prev[p[j]] + (B_[j] - B_[i]) + (has_next ? from_i[p[j + 1]] : 0.0);
        if (after < before - kEps) {
          std::reverse(p.begin() + i, p.begin() + j + 1);
          prefix(p);
          from_i = ct_.col(p[i]).data();
          any = true;
        }
      }
    }
    return any;
  }

  // Exchange two nodes (valid for asymmetric costs, no reversal).
  bool swapNodes(std::vector<int>& p) {
    const int n = static_cast<int>(p.size());
    constexpr double kEps = 1e-9;
    bool any = false;
    auto edge = [&](int a, int b) { return (a >= 0 && b < n) ? cc(p[a], p[b]) : 0.0; };
    for (int i = 1; i < n - 1; ++i)
      for (int j = i + 1; j < n; ++j) {
        double before, after;
        const int ni = p[i], nj = p[j];
        const double nxt_j = j + 1 < n ? 1.0 : 0.0;
        if (j == i + 1) {
          before = edge(i - 1, i) + cc(ni, nj) + (nxt_j > 0 ? cc(nj, p[j + 1]) : 0.0);
          after = cc(p[i - 1], nj) + cc(nj, ni) + (nxt_j > 0 ? cc(ni, p[j + 1]) : 0.0);
        } else {
          before = cc(p[i - 1], ni) + cc(ni, p[i + 1]) + cc(p[j - 1], nj) + (nxt_j > 0 ? cc(nj, p[j + 1]) : 0.0);
          after = cc(p[i - 1], nj) + cc(nj, p[i + 1]) + cc(p[j - 1], ni) + (nxt_j > 0 ? cc(ni, p[j + 1]) : 0.0);
        }
        if (after < before - kEps) {
          std::swap(p[i], p[j]);
          any = true;
        }
      }
    if (any) prefix(p);
    return any;
  }

  bool orOpt(std::vector<int>& p) {
    const int n = static_cast<int>(p.size());
    constexpr double kEps = 1e-9;
    bool any = false;
    for (int len = 1; len <= or_max_; ++len) {
      for (int i = 1; i + len - 1 < n; ++i) {
        const int e = i + len - 1;  // last index of the segment
        const int s0 = p[i], sl = p[e];
        const bool has_next = e < n - 1;
        const double fwd_int = F_[e] - F_[i];
        const double rev_int = B_[e] - B_[i];
        const double removal_gain = cc(p[i - 1], s0) + (has_next ? cc(sl, p[e + 1]) - cc(p[i - 1], p[e + 1]) : 0.0);
        // Costs into s0 / sl (columns of c) and out of sl / s0 (columns of ct_), by node.
        const double* into_s0 = c_.col(s0).data();
        const double* into_sl = c_.col(sl).data();
        const double* from_sl = ct_.col(sl).data();
        const double* from_s0 = ct_.col(s0).data();
        // The first insertion point k (after p[k]) that gains, in order, outside the segment and
        // its predecessor [i - 1, e]; the last position (no successor) apart, so the loops have
        // no branch on it.
        int found = -1;
        bool found_rev = false;
        auto consider = [&](int k, double add_fwd, double add_rev) {
          const bool rev = len > 1 && add_rev < add_fwd;
          if ((rev ? add_rev : add_fwd) < removal_gain - kEps) {
            found = k;
            found_rev = rev;
            return true;
          }
          return false;
        };
        auto scan = [&](int k0, int k1) {  // k in [k0, k1): each with a successor
          for (int k = k0; k < k1; ++k) {
            const int q = p[k], q1 = p[k + 1];
            const double base = E_[k];
            if (consider(k, into_s0[q] + from_sl[q1] - base, into_sl[q] + from_s0[q1] - base + (rev_int - fwd_int)))
              return true;
          }
          return false;
        };
        if (!scan(0, i - 1) && !scan(e + 1, n - 1) && e < n - 1) {
          const int q = p[n - 1];  // "+ 0.0 - 0.0": the missing successor's terms, as before
          consider(n - 1, into_s0[q] + 0.0 - 0.0, into_sl[q] + 0.0 - 0.0 + (rev_int - fwd_int));
        }
        if (found < 0) continue;
        std::vector<int> seg(p.begin() + i, p.begin() + e + 1);
        if (found_rev) std::reverse(seg.begin(), seg.end());
        std::vector<int> rest;
        rest.reserve(static_cast<std::size_t>(n));
        for (int t = 0; t < n; ++t) {
          if (t >= i && t <= e) continue;
          rest.push_back(p[t]);
          if (t == found) rest.insert(rest.end(), seg.begin(), seg.end());
        }
        p.swap(rest);
        prefix(p);
        any = true;
      }
    }
    return any;
  }

  const Eigen::MatrixXd& c_;
  const Eigen::MatrixXd ct_;
  int or_max_;
  std::vector<double> F_, B_, E_;
};

std::vector<int> nearestNeighbour(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows());
  std::vector<int> p{0};
  if (n <= 1) return p;
  std::vector<char> used(static_cast<std::size_t>(n), 0);
  used[0] = 1;
  for (int s = 1; s < n; ++s) {
    const int cur = p.back();
    int best = -1;
    for (int j = 0; j < n; ++j)
      if (!used[static_cast<std::size_t>(j)] && (best < 0 || c(cur, j) < c(cur, best))) best = j;
    used[static_cast<std::size_t>(best)] = 1;
    p.push_back(best);
  }
  return p;
}

// Cheapest insertion of the nodes in the given order into the open path p (start fixed).
std::vector<int> insertion(const Eigen::MatrixXd& c, const std::vector<int>& nodes, std::vector<int> p = {0}) {
  for (int v : nodes) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_pos = p.size();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const bool has_next = k + 1 < p.size();
      const double d = c(p[k], v) + (has_next ? c(v, p[k + 1]) - c(p[k], p[k + 1]) : 0.0);
      if (d < best) { best = d; best_pos = k + 1; }
    }
    p.insert(p.begin() + static_cast<std::ptrdiff_t>(best_pos), v);
  }
  return p;
}

}  // namespace

double openPathCost(const Eigen::MatrixXd& cost, const std::vector<int>& order) {
  double s = 0.0;
  for (std::size_t k = 1; k < order.size(); ++k) s += cost(order[k - 1], order[k]);
  return s;
}

AtspResult solveOpenAtspExact(const Eigen::MatrixXd& cost) {
  if (cost.rows() > 20) throw std::invalid_argument("solveOpenAtspExact: at most 20 nodes");
  const Eigen::MatrixXd c = sanitize(cost);
  return heldKarp(c);
}

AtspResult solveOpenAtsp(const Eigen::MatrixXd& cost, const AtspConfig& cfg, const std::vector<int>& warm) {
  cfg.validate();
  const Eigen::MatrixXd c = sanitize(cost);
  const int n = static_cast<int>(c.rows());
  std::vector<char> in_warm(static_cast<std::size_t>(std::max(n, 0)), 0);
  for (const int v : warm) {
    if (v < 1 || v >= n) throw std::invalid_argument("solveOpenAtsp: warm-start node " + std::to_string(v) + " is not in 1.." + std::to_string(n - 1));
    if (in_warm[static_cast<std::size_t>(v)]) throw std::invalid_argument("solveOpenAtsp: warm-start node " + std::to_string(v) + " given twice");
    in_warm[static_cast<std::size_t>(v)] = 1;
  }
  if (n <= cfg.exact_max_nodes) return heldKarp(c);

  AtspResult r;
  LocalSearch ls(c, cfg.or_opt_max_len);
  std::vector<int> nodes;  // nodes to insert, nearest the start first
  for (int v = 1; v < n; ++v)
    if (!in_warm[static_cast<std::size_t>(v)]) nodes.push_back(v);
  std::sort(nodes.begin(), nodes.end(), [&](int x, int y) { return c(0, x) < c(0, y); });
  std::vector<int> best;
  if (!warm.empty()) {
    std::vector<int> p{0};
    p.insert(p.end(), warm.begin(), warm.end());
    best = insertion(c, nodes, std::move(p));
    r.local_search_moves += ls.run(best);
  } else {
    // Two constructions, each improved to a local optimum; keep the better.
    std::vector<int> a = nearestNeighbour(c);
    r.local_search_moves += ls.run(a);
    std::vector<int> b = insertion(c, nodes);
    r.local_search_moves += ls.run(b);
    best = openPathCost(c, a) <= openPathCost(c, b) ? a : b;
  }
  double best_cost = openPathCost(c, best);

  // Iterated local search: segment-swap kick (the asymmetric double bridge), local search,
  // accept when not worse.
  const long budget_iters = (warm.empty() ? cfg.ils_work_budget : cfg.warm_ils_work_budget) / std::max(1, n);
  const int iters = static_cast<int>(std::min<long>(cfg.ils_iterations, std::max<long>(1, budget_iters)));
  std::mt19937_64 rng(cfg.seed);
  std::vector<int> cur = best;
  double cur_cost = best_cost;
  if (n >= 5) {
    for (int it = 0; it < iters; ++it) {
      std::uniform_int_distribution<int> pick(1, n - 1);
      int cut[3] = {pick(rng), pick(rng), pick(rng)};
      std::sort(cut, cut + 3);
      if (cut[0] == cut[1] || cut[1] == cut[2]) continue;
      std::vector<int> q;
      q.reserve(static_cast<std::size_t>(n));
      if (it % 2 == 0) {  // segment swap (asymmetric double bridge)
        q.insert(q.end(), cur.begin(), cur.begin() + cut[0]);
        q.insert(q.end(), cur.begin() + cut[1], cur.begin() + cut[2]);
        q.insert(q.end(), cur.begin() + cut[0], cur.begin() + cut[1]);
        q.insert(q.end(), cur.begin() + cut[2], cur.end());
      } else {  // reverse a random segment and move the tail to the front part
        q = cur;
        std::reverse(q.begin() + cut[0], q.begin() + cut[2] + 1);
        std::rotate(q.begin() + cut[0], q.begin() + cut[1], q.end());
      }
      r.local_search_moves += ls.run(q);
      const double qc = openPathCost(c, q);
      ++r.ils_iterations_run;
      if (qc <= cur_cost + 1e-12) {
        cur.swap(q);
        cur_cost = qc;
        if (cur_cost < best_cost - 1e-12) { best = cur; best_cost = cur_cost; }
      }
    }
  }
  r.order = best;
  r.cost = best_cost;
  return r;
}

}  // namespace slider::planner
