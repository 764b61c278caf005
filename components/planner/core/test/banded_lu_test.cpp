#include "slider/planner/banded_lu.h"

#include <gtest/gtest.h>

#include <random>

#include "slider/core/trajectory.h"
#include "slider/planner/min_jerk.h"

namespace slider::planner {
namespace {

// A seeded random, well-conditioned banded matrix, both as a BandedLu and densely: a
// diagonally dominant band matrix of bandwidths (p-1, q-1) with the rows of each pair
// (0,1), (2,3), ... swapped, so its diagonal holds off-diagonal entries and the factorisation
// must pivot (when p, q >= 1; a triangular band is kept dominant, unswapped).
struct Banded {
  BandedLu lu;
  Eigen::MatrixXd dense;
};

Banded randomBanded(int n, int p, int q, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const bool swap = p >= 1 && q >= 1;
  const int dp = swap ? p - 1 : p, dq = swap ? q - 1 : q;
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < n; ++r) {
    double off = 0.0;
    for (int c = std::max(0, r - dp); c <= std::min(n - 1, r + dq); ++c)
      if (c != r) off += std::abs(d(r, c) = u(rng));
    d(r, r) = (u(rng) < 0 ? -1.0 : 1.0) * (off + 0.5 + 0.5 * std::abs(u(rng)));
  }
  if (swap)
    for (int r = 0; r + 1 < n; r += 2) d.row(r).swap(d.row(r + 1));
  Banded b{BandedLu(n, p, q), d};
  for (int r = 0; r < n; ++r)
    for (int c = std::max(0, r - p); c <= std::min(n - 1, r + q); ++c) b.lu.at(r, c) = d(r, c);
  return b;
}

TEST(BandedLu, SolvesAsADenseLuDoes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int pivoted_cases = 0;
  for (int n : {1, 2, 5, 18, 60, 120})
    for (int p : {0, 1, 4})
      for (int q : {0, 2, 5}) {
        Banded b = randomBanded(n, p, q, rng);
        ASSERT_TRUE(b.lu.factorize()) << "n " << n << " p " << p << " q " << q;
        const Eigen::PartialPivLU<Eigen::MatrixXd> ref(b.dense);
        Eigen::MatrixXd rhs(n, 3);
        for (int i = 0; i < rhs.size(); ++i) rhs.data()[i] = u(rng);
        Eigen::MatrixXd x = rhs, xt = rhs;
        b.lu.solve(x);
        b.lu.solveTransposed(xt);
        const Eigen::MatrixXd x_ref = ref.solve(rhs), xt_ref = ref.transpose().solve(rhs);
        const double scale = 1.0 + x_ref.cwiseAbs().maxCoeff() + xt_ref.cwiseAbs().maxCoeff();
        EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-9 * scale) << "n " << n << " p " << p << " q " << q;
        EXPECT_LT((xt - xt_ref).cwiseAbs().maxCoeff(), 1e-9 * scale) << "n " << n << " p " << p << " q " << q;
        // The residuals themselves, so the reference is not trusted blindly.
        EXPECT_LT((b.dense * x - rhs).cwiseAbs().maxCoeff(), 1e-9 * scale);
        EXPECT_LT((b.dense.transpose() * xt - rhs).cwiseAbs().maxCoeff(), 1e-9 * scale);
        if (p >= 1 && q >= 1 && n > 1) ++pivoted_cases;
      }
  EXPECT_GT(pivoted_cases, 0);
}

TEST(BandedLu, ASingularMatrixIsReported) {
  BandedLu lu(4, 1, 1);
  for (int r = 0; r < 4; ++r) lu.at(r, r) = 1.0;
  lu.at(2, 2) = 0.0;  // column 2 is zero: no pivot in the band
  lu.at(1, 2) = 0.0;
  EXPECT_FALSE(lu.factorize());
  lu.setZero();
  for (int r = 0; r < 4; ++r) lu.at(r, r) = 2.0;
  lu.at(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(lu.factorize());
}

TEST(BandedLu, EntriesOutsideTheBandThrow) {
  BandedLu lu(6, 2, 1);
  EXPECT_NO_THROW(lu.at(3, 1));
  EXPECT_NO_THROW(lu.at(3, 4));
  EXPECT_THROW(lu.at(3, 0), std::out_of_range);
  EXPECT_THROW(lu.at(3, 5), std::out_of_range);
  EXPECT_THROW(lu.at(6, 6), std::out_of_range);
  EXPECT_THROW(BandedLu(0, 1, 1), std::invalid_argument);
  EXPECT_THROW(BandedLu(3, -1, 1), std::invalid_argument);
  Eigen::MatrixXd wrong(5, 3);
  EXPECT_THROW(lu.solve(wrong), std::invalid_argument);
}

// The min-jerk system's transposed solve is the adjoint of its solve: g . A^-1 b == A^-T g . b
// for every b, g (the optimiser's gradients go through it), over durations from the
// optimiser's floor to its ceiling.
TEST(MinJerkSystem, TransposedSolveIsTheAdjointOverExtremeDurations) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::vector<double>& T : std::vector<std::vector<double>>{
           {1.0}, {0.02, 0.02}, {0.02, 1000.0, 0.05}, {5.0, 0.3, 2.0, 0.02, 40.0, 1.0, 0.7}}) {
    const int M = static_cast<int>(T.size()), N = 6 * M;
    MinJerkSystem sys(M);
    ASSERT_TRUE(sys.factorize(T));
    Eigen::MatrixXd b(N, 3), g(N, 3);
    for (int i = 0; i < b.size(); ++i) {
      b.data()[i] = u(rng);
      g.data()[i] = u(rng);
    }
    const Eigen::MatrixXd x = sys.solve(b), lam = sys.solveTransposed(g);
    for (int ax = 0; ax < 3; ++ax) {
      const double lhs = g.col(ax).dot(x.col(ax)), rhs = lam.col(ax).dot(b.col(ax));
      EXPECT_NEAR(lhs, rhs, 1e-8 * (1.0 + std::abs(lhs))) << "M " << M << " axis " << ax;
    }
  }
}

// Pieces of 0.02 s beside pieces of 1000 s still meet their waypoints and join continuously.
TEST(MinJerk, ExtremeDurationRatiosStayContinuous) {
  const std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(0.01, 0.0, 1), Vec3(30, 5, 1), Vec3(30.02, 5, 1.01), Vec3(31, 6, 1)};
  const std::vector<double> T{0.02, 1000.0, 0.02, 3.0};
  const auto pcs = solveMinJerk(w, T, Vec3(0.5, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  core::Trajectory tr;
  tr.pieces = pcs;
  double t = 0.0;
  for (std::size_t k = 0; k < pcs.size(); ++k) {
    const auto end = tr.evaluateLocal(t + T[k] - 1e-12);
    EXPECT_LT((end.position - w[k + 1]).norm(), 1e-6) << "piece " << k;
    if (k + 1 < pcs.size()) {
      const auto next = tr.evaluateLocal(t + T[k] + 1e-12);
      EXPECT_LT((end.velocity - next.velocity).norm(), 1e-5) << "piece " << k;
    }
    t += T[k];
  }
}

}  // namespace
}  // namespace slider::planner
