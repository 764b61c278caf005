#include "slider/planner/min_jerk.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

namespace slider::planner {

namespace {
// d^k/dt^k of t^j at t.
double powDerivative(int j, int k, double t) {
  if (k > j) return 0.0;
  double c = 1.0;
  for (int m = 0; m < k; ++m) c *= static_cast<double>(j - m);
  double p = 1.0;
  for (int m = 0; m < j - k; ++m) p *= t;
  return c * p;
}
}  // namespace

namespace {
int checkedPieces(int pieces) {
  if (pieces < 1) throw std::invalid_argument("MinJerkSystem: need at least one piece");
  return pieces;
}
}  // namespace

MinJerkSystem::MinJerkSystem(int pieces) : M_(checkedPieces(pieces)), lu_(6 * M_, kLower, kUpper) {}

bool MinJerkSystem::factorize(const std::vector<double>& T) {
  if (static_cast<int>(T.size()) != M_) throw std::invalid_argument("MinJerkSystem::factorize: one duration per piece");
  lu_.setZero();
  // Row r's entries: start rows on the diagonal; an inner waypoint's position row (r = 6i+3)
  // on piece i's columns r-3..r+2; its continuity row of derivative k (r = 6i+4+k) on piece
  // i's columns 6i+k..6i+5 (r-4..r+1-k) and piece i+1's column 6(i+1)+k (r+2); the end rows
  // on the last piece's columns r-3..r+2-k. Hence the bandwidths 4 and 2.
  int row = 0;
  for (int k = 0; k < 3; ++k, ++row) lu_.at(row, k) = powDerivative(k, k, 0.0);
  for (int i = 0; i + 1 < M_; ++i) {
    const double Ti = T[static_cast<std::size_t>(i)];
    for (int j = 0; j < 6; ++j) lu_.at(row, 6 * i + j) = powDerivative(j, 0, Ti);
    ++row;
    for (int k = 0; k <= 4; ++k, ++row) {
      for (int j = k; j < 6; ++j) lu_.at(row, 6 * i + j) = powDerivative(j, k, Ti);
      lu_.at(row, 6 * (i + 1) + k) = -powDerivative(k, k, 0.0);
    }
  }
  const double Te = T.back();
  for (int k = 0; k < 3; ++k, ++row)
    for (int j = k; j < 6; ++j) lu_.at(row, 6 * (M_ - 1) + j) = powDerivative(j, k, Te);
  return lu_.factorize();
}

Eigen::MatrixXd MinJerkSystem::rhs(const std::vector<Vec3>& w, const Vec3& v0, const Vec3& a0, const Vec3& v1,
                                   const Vec3& a1) const {
  const int N = 6 * M_;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(N, 3);
  b.row(0) = w[0].transpose();
  b.row(1) = v0.transpose();
  b.row(2) = a0.transpose();
  for (int m = 1; m < M_; ++m) b.row(positionRow(m)) = w[static_cast<std::size_t>(m)].transpose();
  b.row(N - 3) = w.back().transpose();
  b.row(N - 2) = v1.transpose();
  b.row(N - 1) = a1.transpose();
  return b;
}

namespace {

std::vector<core::PolyPiece> toPieces(const Eigen::MatrixXd& x, const std::vector<double>& T) {
  std::vector<core::PolyPiece> pieces(T.size());
  for (std::size_t i = 0; i < T.size(); ++i) {
    pieces[i].duration_s = T[i];
    for (int j = 0; j < 6; ++j) pieces[i].coeffs.col(j) = x.row(static_cast<int>(6 * i) + j).transpose();
  }
  return pieces;
}

}  // namespace

std::vector<core::PolyPiece> solveMinJerk(const std::vector<Vec3>& w, const std::vector<double>& T,
                                          const Vec3& v0, const Vec3& a0, const Vec3& v1, const Vec3& a1) {
  const int M = static_cast<int>(T.size());
  if (M < 1 || static_cast<int>(w.size()) != M + 1)
    throw std::invalid_argument("solveMinJerk: need M >= 1 durations and M + 1 waypoints");
  for (double t : T)
    if (!(t > 0.0) || !std::isfinite(t)) throw std::invalid_argument("solveMinJerk: durations must be finite and > 0");
  MinJerkSystem sys(M);
  if (!sys.factorize(T)) throw std::runtime_error("solveMinJerk: singular system");
  return toPieces(sys.solve(sys.rhs(w, v0, a0, v1, a1)), T);
}

namespace {

// Cost and gradient of the corridor problem at the durations T and waypoints w.
class CorridorCost {
 public:
  CorridorCost(const std::vector<core::Aabb>& boxes, const Vec3& v0, const Vec3& a0, const CorridorOptConfig& cfg)
      : v0_(v0), a0_(a0), cfg_(cfg), sys_(static_cast<int>(boxes.size())) {
    for (const auto& b : boxes) shrunk_.push_back(b.shrunk(cfg.box_margin_m));
  }

  // Returns the cost (inf when degenerate); fills dJ/dw (rows 1..M-1 used) and dJ/dT.
  double operator()(const std::vector<Vec3>& w, const std::vector<double>& T, std::vector<Vec3>& gw,
                    std::vector<double>& gT) {
    const int M = sys_.pieces();
    if (!sys_.factorize(T)) return std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd c = sys_.solve(sys_.rhs(w, v0_, a0_, Vec3::Zero(), Vec3::Zero()));
    if (!c.allFinite()) return std::numeric_limits<double>::infinity();
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6 * M, 3);  // dJ/dc
    gT.assign(static_cast<std::size_t>(M), 0.0);
    double J = 0.0;
    static constexpr double kAlpha[6] = {0, 0, 0, 6, 24, 60};  // j (j-1) (j-2)
    // kFall[k][j] = j! / (j-k)!: the factor of t^(j-k) in the k-th derivative of t^j.
    static constexpr double kFall[4][6] = {{1, 1, 1, 1, 1, 1}, {0, 1, 2, 3, 4, 5}, {0, 0, 2, 6, 12, 20}, {0, 0, 0, 6, 24, 60}};
    const double vm2 = std::pow(cfg_.limit_ratio * cfg_.v_max, 2), am2 = std::pow(cfg_.limit_ratio * cfg_.a_max, 2);
    const double W = cfg_.penalty_weight;
    const int K = cfg_.samples_per_piece;
    for (int i = 0; i < M; ++i) {
      const double Ti = T[static_cast<std::size_t>(i)];
      const auto ci = c.middleRows(6 * i, 6);  // 6 x 3
      double Tpow[6] = {1.0, Ti, 0, 0, 0, 0};
      for (int e = 2; e < 6; ++e) Tpow[e] = Tpow[e - 1] * Ti;
      // Jerk integral: sum_{j,l} (c_j . c_l) alpha_j alpha_l T^(j+l-5) / (j+l-5).
      for (int j = 3; j < 6; ++j)
        for (int l = 3; l < 6; ++l) {
          const int e = j + l - 5;
          const double q = kAlpha[j] * kAlpha[l] * Tpow[e] / e;
          J += q * ci.row(j).dot(ci.row(l));
          G.row(6 * i + j) += 2.0 * q * ci.row(l);
        }
      // dJ/dT of the integral = |jerk(T)|^2.
      Vec3 jerk_end = Vec3::Zero();
      for (int j = 3; j < 6; ++j) jerk_end += ci.row(j).transpose() * powDerivative(j, 3, Ti);
      gT[static_cast<std::size_t>(i)] += jerk_end.squaredNorm() + cfg_.time_weight;
      J += cfg_.time_weight * Ti;
      // Penalties at the samples.
      const core::Aabb& box = shrunk_[static_cast<std::size_t>(i)];
      for (int s = (i == 0 ? 1 : 0); s <= K; ++s) {
        const double f = static_cast<double>(s) / K, t = Ti * f;
        double tp[6] = {1.0, t, 0, 0, 0, 0};
        for (int j = 2; j < 6; ++j) tp[j] = tp[j - 1] * t;
        // d[k] = sum_j kFall[k][j] c_j t^(j-k): position, velocity, acceleration, jerk.
        Vec3 d[4];
        for (int k = 0; k < 4; ++k) {
          d[k].setZero();
          for (int j = k; j < 6; ++j) d[k] += ci.row(j).transpose() * (kFall[k][j] * tp[j - k]);
        }
        Vec3 gp = Vec3::Zero(), gv = Vec3::Zero(), ga = Vec3::Zero();
        bool any = false;
        for (int ax = 0; ax < 3; ++ax) {
          const double lo = box.min[ax] - d[0][ax], hi = d[0][ax] - box.max[ax];
          if (lo > 0) { J += W * lo * lo * lo; gp[ax] -= 3 * W * lo * lo; any = true; }
          if (hi > 0) { J += W * hi * hi * hi; gp[ax] += 3 * W * hi * hi; any = true; }
        }
        const double ev = d[1].squaredNorm() - vm2;
        if (ev > 0) { J += W * ev * ev * ev; gv += 3 * W * ev * ev * 2.0 * d[1]; any = true; }
        const double ea = d[2].squaredNorm() - am2;
        if (ea > 0) { J += W * ea * ea * ea; ga += 3 * W * ea * ea * 2.0 * d[2]; any = true; }
        if (!any) continue;
        for (int j = 0; j < 6; ++j) {
          Vec3 gj = gp * tp[j];
          if (j >= 1) gj += gv * (kFall[1][j] * tp[j - 1]);
          if (j >= 2) gj += ga * (kFall[2][j] * tp[j - 2]);
          G.row(6 * i + j) += gj.transpose();
        }
        gT[static_cast<std::size_t>(i)] += f * (gp.dot(d[1]) + gv.dot(d[2]) + ga.dot(d[3]));
      }
    }
    // Through the system: dJ/db = A^-T dJ/dc; dJ/dT_i -= lambda_r . (dA_r/dT_i c) = lambda_r .
    // (derivative k+1 of piece i at T_i) for each row r of piece i's end of derivative order k.
    const Eigen::MatrixXd L = sys_.solveTransposed(G);
    if (!L.allFinite()) return std::numeric_limits<double>::infinity();
    gw.assign(w.size(), Vec3::Zero());
    for (int m = 1; m < M; ++m) gw[static_cast<std::size_t>(m)] = L.row(MinJerkSystem::positionRow(m)).transpose();
    auto endDeriv = [&](int i, int k) {
      Vec3 r = Vec3::Zero();
      for (int j = k; j < 6; ++j) r += c.row(6 * i + j).transpose() * powDerivative(j, k, T[static_cast<std::size_t>(i)]);
      return r;
    };
    for (int i = 0; i < M; ++i) {
      double g = 0.0;
      if (i + 1 < M) {
        const int r0 = MinJerkSystem::positionRow(i + 1);
        g += L.row(r0).dot(endDeriv(i, 1).transpose());
        for (int k = 0; k <= 4; ++k) g += L.row(r0 + 1 + k).dot(endDeriv(i, k + 1).transpose());
      } else {
        for (int k = 0; k < 3; ++k) g += L.row(6 * M - 3 + k).dot(endDeriv(i, k + 1).transpose());
      }
      gT[static_cast<std::size_t>(i)] -= g;
    }
    return std::isfinite(J) ? J : std::numeric_limits<double>::infinity();
  }

 private:
  std::vector<core::Aabb> shrunk_;  // the boxes shrunk by the margin
  Vec3 v0_, a0_;
  const CorridorOptConfig& cfg_;
  MinJerkSystem sys_;
};

}  // namespace

double corridorCost(const std::vector<core::Aabb>& boxes, const std::vector<Vec3>& w, const std::vector<double>& T,
                    const Vec3& v0, const Vec3& a0, const CorridorOptConfig& cfg, std::vector<Vec3>& gw,
                    std::vector<double>& gT) {
  if (T.empty() || w.size() != T.size() + 1 || boxes.size() != T.size())
    throw std::invalid_argument("corridorCost: need M boxes, M durations and M + 1 waypoints");
  CorridorCost cost(boxes, v0, a0, cfg);
  return cost(w, T, gw, gT);
}

bool optimizeInCorridor(const std::vector<core::Aabb>& boxes, std::vector<Vec3>& w, std::vector<double>& T,
                        const Vec3& v0, const Vec3& a0, const std::vector<bool>& fixed, const CorridorOptConfig& cfg,
                        CorridorOptStats* stats) {
  const int M = static_cast<int>(T.size());
  if (M < 1 || w.size() != T.size() + 1 || boxes.size() != T.size() || fixed.size() != w.size())
    throw std::invalid_argument("optimizeInCorridor: need M boxes, M durations, M + 1 waypoints and fixed flags");
  // Variables: per free inner waypoint m three angles xi, q = centre + half * sin(xi) in the
  // overlap of its two boxes (shrunk by the margin), so waypoints never leave them; then log T.
  struct FreePoint { int m; Vec3 centre, half; };
  std::vector<FreePoint> free_pts;
  for (int m = 1; m < M; ++m) {
    if (fixed[static_cast<std::size_t>(m)]) continue;
    const core::Aabb& b0 = boxes[static_cast<std::size_t>(m - 1)];
    const core::Aabb& b1 = boxes[static_cast<std::size_t>(m)];
    Vec3 lo = b0.min.cwiseMax(b1.min) + Vec3::Constant(cfg.box_margin_m);
    Vec3 hi = b0.max.cwiseMin(b1.max) - Vec3::Constant(cfg.box_margin_m);
    const Vec3& q = w[static_cast<std::size_t>(m)];
    for (int k = 0; k < 3; ++k)
      if (lo[k] > hi[k] || q[k] < lo[k] || q[k] > hi[k]) lo[k] = hi[k] = q[k];  // this axis stays
    // (a waypoint on the overlap's face starts where sin' = 0: it can still move on the other axes)
    free_pts.push_back({m, 0.5 * (lo + hi), 0.5 * (hi - lo)});
  }
  const int nq = 3 * static_cast<int>(free_pts.size()), n = nq + M;
  Eigen::VectorXd x(n);
  for (std::size_t f = 0; f < free_pts.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto& fp = free_pts[f];
      const double h = fp.half[k];
      x[3 * static_cast<int>(f) + k] = h > 0 ? std::asin(std::clamp((w[static_cast<std::size_t>(fp.m)][k] - fp.centre[k]) / h, -1.0, 1.0)) : 0.0;
    }
  for (int i = 0; i < M; ++i) x[nq + i] = std::log(std::max(T[static_cast<std::size_t>(i)], cfg.min_duration_s));
  const double log_min = std::log(cfg.min_duration_s), log_max = std::log(1e3);

  CorridorCost cost(boxes, v0, a0, cfg);
  std::vector<Vec3> wx = w, gw;
  std::vector<double> Tx(T.size()), gT;
  int evaluations = 0;
  auto unpack = [&](const Eigen::VectorXd& xv) {
    for (std::size_t f = 0; f < free_pts.size(); ++f) {
      const auto& fp = free_pts[f];
      for (int k = 0; k < 3; ++k) wx[static_cast<std::size_t>(fp.m)][k] = fp.centre[k] + fp.half[k] * std::sin(xv[3 * static_cast<int>(f) + k]);
    }
    for (int i = 0; i < M; ++i) Tx[static_cast<std::size_t>(i)] = std::exp(std::clamp(xv[nq + i], log_min, log_max));
  };
  auto eval = [&](const Eigen::VectorXd& xv, Eigen::VectorXd& g) {
    ++evaluations;
    for (int i = 0; i < M; ++i)
      if (xv[nq + i] < log_min || xv[nq + i] > log_max) return std::numeric_limits<double>::infinity();
    unpack(xv);
    const double J = cost(wx, Tx, gw, gT);
    g.resize(n);
    for (std::size_t f = 0; f < free_pts.size(); ++f) {
      const auto& fp = free_pts[f];
      for (int k = 0; k < 3; ++k) {
        const int v = 3 * static_cast<int>(f) + k;
        g[v] = gw[static_cast<std::size_t>(fp.m)][k] * fp.half[k] * std::cos(xv[v]);
      }
    }
    for (int i = 0; i < M; ++i) g[nq + i] = gT[static_cast<std::size_t>(i)] * Tx[static_cast<std::size_t>(i)];
    return J;
  };

  Eigen::VectorXd g(n), g_new(n);
  double f = eval(x, g);
  if (stats) stats->cost_initial = f;
  if (!std::isfinite(f) || !g.allFinite()) return false;
  // L-BFGS (memory 8) with a backtracking Armijo line search; a failed search restarts once
  // from the gradient.
  std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> mem;
  int it = 0;
  for (; it < cfg.max_iterations; ++it) {
    Eigen::VectorXd d = -g;
    if (!mem.empty()) {
      std::vector<double> alpha(mem.size());
      for (std::size_t k = mem.size(); k-- > 0;) {
        const auto& [s, y] = mem[k];
        alpha[k] = s.dot(d) / y.dot(s);
        d -= alpha[k] * y;
      }
      const auto& [s_last, y_last] = mem.back();
      d *= s_last.dot(y_last) / y_last.squaredNorm();
      for (std::size_t k = 0; k < mem.size(); ++k) {
        const auto& [s, y] = mem[k];
        d += s * (alpha[k] - y.dot(d) / y.dot(s));
      }
    }
    bool accepted = false;
    Eigen::VectorXd x_new;
    double f_new = f;
    for (int attempt = 0; attempt < 2 && !accepted; ++attempt) {
      if (attempt == 1 || !(g.dot(d) < 0.0)) {
        if (mem.empty() && attempt == 1) break;  // the gradient step failed already
        mem.clear();
        d = -g;
      }
      const double slope = g.dot(d);
      // A gradient step moves no variable by more than 0.1 (rad, or 10 % of a duration).
      double step = mem.empty() ? std::min(1.0, 0.1 / std::max(d.cwiseAbs().maxCoeff(), 1e-12)) : 1.0;
      for (int ls = 0; ls < 30; ++ls) {
        x_new = x + step * d;
        f_new = eval(x_new, g_new);
        if (std::isfinite(f_new) && g_new.allFinite() && f_new <= f + 1e-4 * step * slope) { accepted = true; break; }
        step *= 0.5;
      }
    }
    if (!accepted) break;
    const Eigen::VectorXd s = x_new - x, y = g_new - g;
    const bool converged = std::abs(f - f_new) <= 1e-9 * std::max(1.0, std::abs(f));
    x = x_new;
    f = f_new;
    g = g_new;
    if (s.dot(y) > 1e-12) {
      mem.emplace_back(s, y);
      if (mem.size() > 8) mem.pop_front();
    }
    if (converged) { ++it; break; }
  }
  if (stats) {
    stats->iterations = it;
    stats->evaluations = evaluations;
    stats->cost_final = f;
  }
  unpack(x);
  w = wx;
  T = Tx;
  return true;
}

}  // namespace slider::planner
