#pragma once
// Minimum-jerk piecewise quintics (MINCO-like, our own code): the linear system that maps
// waypoints, durations and the end states to the pieces' coefficients, and the trajectory
// optimisation that moves the inner waypoints inside their corridor boxes and trades the
// durations against jerk under soft speed / acceleration / box penalties.
#include <Eigen/Dense>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/trajectory.h"
#include "slider/planner/banded_lu.h"

namespace slider::planner {

using core::Vec3;

// Minimum-jerk piecewise quintic through fixed waypoints w[0..M] with durations T[0..M-1],
// start state (p = w[0], v0, a0) and end state (p = w[M], v1, a1); derivatives up to snap are
// continuous at inner waypoints. Returns the pieces (yaw coefficients zero).
// Throws std::invalid_argument on bad sizes or durations, std::runtime_error when singular.
std::vector<core::PolyPiece> solveMinJerk(const std::vector<Vec3>& w, const std::vector<double>& T,
                                          const Vec3& v0, const Vec3& a0, const Vec3& v1, const Vec3& a1);

// The 6M x 6M system A(T) c = b(w, v0, a0, v1, a1) of solveMinJerk, factorised once per set of
// durations; solves with A and with its transpose (for gradients through the system).
// Rows: 0..2 start p, v, a; for inner waypoint m = 1..M-1 the row positionRow(m) (position of
// piece m-1 at its end) and five continuity rows (derivatives 0..4); the last three rows the
// end p, v, a of piece M-1. Column 6i+j is piece i's coefficient of t^j. In this order every
// entry lies within 4 columns left and 2 right of the diagonal: a banded LU factorises it.
class MinJerkSystem {
 public:
  explicit MinJerkSystem(int pieces);
  // Builds A(T) and factorises it; false when singular.
  bool factorize(const std::vector<double>& T);
  [[nodiscard]] Eigen::MatrixXd rhs(const std::vector<Vec3>& w, const Vec3& v0, const Vec3& a0, const Vec3& v1,
                                    const Vec3& a1) const;
  [[nodiscard]] Eigen::MatrixXd solve(Eigen::MatrixXd b) const {
    lu_.solve(b);
    return b;
  }
  [[nodiscard]] Eigen::MatrixXd solveTransposed(Eigen::MatrixXd g) const {
    lu_.solveTransposed(g);
    return g;
  }
  [[nodiscard]] static int positionRow(int m) { return 3 + 6 * (m - 1); }
  [[nodiscard]] int pieces() const { return M_; }

 private:
  static constexpr int kLower = 4, kUpper = 2;  // the bandwidths of A (see factorize)
  int M_;
  BandedLu lu_;
};

struct CorridorOptConfig {
  double v_max = 5.0;              // m/s: limit (the caller takes the start speed into account)
  double a_max = 5.0;              // m/s^2
  double limit_ratio = 0.93;       // the penalties keep |v|, |a| under this fraction of the limits, (0, 1]
  double box_margin_m = 0.02;      // and the samples this far inside their piece's box (m), >= 0
  double time_weight = 2000.0;     // rho: cost of one second of flight against the jerk integral, > 0
  double penalty_weight = 1e5;     // weight of the cubic penalties, > 0
  int samples_per_piece = 16;      // penalty samples per piece, >= 2
  int max_iterations = 60;         // L-BFGS iterations, >= 1
  double min_duration_s = 0.02;    // no piece shorter than this (s), > 0
};

struct CorridorOptStats {
  int iterations = 0;
  int evaluations = 0;
  double cost_initial = 0.0, cost_final = 0.0;
};

// Minimises  sum_i int |jerk|^2 dt + rho * sum_i T_i + penalties  over the inner waypoints
// w[1..M-1] that are not fixed[m] and the durations T (log-parametrised), for pieces that start
// at w[0] with (v0, a0) and end at rest at w[M]. Piece i's penalty samples must stay in
// boxes[i] (shrunk by the margin) and under the limits (times limit_ratio). w and T are the
// initial guess and receive the result. False (w, T unchanged) when the cost or the system is
// degenerate; a true result is not feasible by itself: the caller checks it exactly.
bool optimizeInCorridor(const std::vector<core::Aabb>& boxes, std::vector<Vec3>& w, std::vector<double>& T,
                        const Vec3& v0, const Vec3& a0, const std::vector<bool>& fixed, const CorridorOptConfig& cfg,
                        CorridorOptStats* stats = nullptr);

// The cost optimizeInCorridor minimises at (w, T), with its gradient: gw[m] for the inner
// waypoints m = 1..M-1 (gw[0], gw[M] zero), gT per duration. Infinite when degenerate.
double corridorCost(const std::vector<core::Aabb>& boxes, const std::vector<Vec3>& w, const std::vector<double>& T,
                    const Vec3& v0, const Vec3& a0, const CorridorOptConfig& cfg, std::vector<Vec3>& gw,
                    std::vector<double>& gT);

}  // namespace slider::planner
