#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <stdexcept>

#include "slider/planner/local_planner.h"

namespace slider::planner {

namespace {
// d^k/dt^k of t^j at t.
double dpow(int j, int k, double t) {
  if (k > j) return 0.0;
  double c = 1.0;
  for (int m = 0; m < k; ++m) c *= static_cast<double>(j - m);
  double p = 1.0;
  for (int m = 0; m < j - k; ++m) p *= t;
  return c * p;
}
}  // namespace

std::vector<core::PolyPiece> solveMinJerk(const std::vector<Vec3>& w, const std::vector<double>& T,
                                          const Vec3& v0, const Vec3& a0, const Vec3& v1, const Vec3& a1) {
  const int M = static_cast<int>(T.size());
  if (M < 1 || static_cast<int>(w.size()) != M + 1)
    throw std::invalid_argument("solveMinJerk: need M >= 1 durations and M + 1 waypoints");
  for (double t : T)
    if (!(t > 0.0) || !std::isfinite(t)) throw std::invalid_argument("solveMinJerk: durations must be finite and > 0");
  const int N = 6 * M;
  std::vector<Eigen::Triplet<double>> A;
  A.reserve(static_cast<std::size_t>(N) * 12);
  auto add = [&](int r, int c, double v) { if (v != 0.0) A.emplace_back(r, c, v); };
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(N, 3);
  int row = 0;
  // Start: p, v, a of piece 0 at t = 0.
  for (int k = 0; k < 3; ++k) {
    add(row, k, dpow(k, k, 0.0));
    b.row(row) = (k == 0 ? w[0] : (k == 1 ? v0 : a0)).transpose();
    ++row;
  }
  for (int i = 0; i + 1 < M; ++i) {
    const double Ti = T[static_cast<std::size_t>(i)];
    // Position of piece i at its end = waypoint i+1.
    for (int j = 0; j < 6; ++j) add(row, 6 * i + j, dpow(j, 0, Ti));
    b.row(row) = w[static_cast<std::size_t>(i + 1)].transpose();
    ++row;
    // Continuity of derivatives 0..4 between piece i (at Ti) and piece i+1 (at 0).
    for (int k = 0; k <= 4; ++k) {
      for (int j = 0; j < 6; ++j) add(row, 6 * i + j, dpow(j, k, Ti));
      for (int j = 0; j < 6; ++j) add(row, 6 * (i + 1) + j, -dpow(j, k, 0.0));
      ++row;
    }
  }
  const double Te = T.back();
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 6; ++j) add(row, 6 * (M - 1) + j, dpow(j, k, Te));
    b.row(row) = (k == 0 ? w.back() : (k == 1 ? v1 : a1)).transpose();
    ++row;
  }
  Eigen::SparseMatrix<double> S(N, N);
  S.setFromTriplets(A.begin(), A.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(S);
  if (lu.info() != Eigen::Success) throw std::runtime_error("solveMinJerk: singular system");
  const Eigen::MatrixXd x = lu.solve(b);
  std::vector<core::PolyPiece> pieces(static_cast<std::size_t>(M));
  for (int i = 0; i < M; ++i) {
    auto& pc = pieces[static_cast<std::size_t>(i)];
    pc.duration_s = T[static_cast<std::size_t>(i)];
    for (int j = 0; j < 6; ++j) pc.coeffs.col(j) = x.row(6 * i + j).transpose();
  }
  return pieces;
}

}  // namespace slider::planner
