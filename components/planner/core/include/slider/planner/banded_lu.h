#pragma once
// LU factorisation of a banded n x n matrix with partial pivoting inside the band (the
// LAPACK gbtrf/gbtrs scheme, our own code): O(n * lower * (lower + upper)) work and storage
// n * (2 lower + upper + 1), against a general sparse LU's symbolic analysis, supernodes and
// allocations, which cost more than the arithmetic for the planner's 6M x 6M min-jerk systems
// (lower 4, upper 2; M of 1..20 pieces).
//
// Row k's entries are kept for columns [k - lower, k + lower + upper]: the pivoting row swaps
// widen the upper band of U by `lower`. Set entries with at(r, c) for c - r in
// [-lower, upper]; factorize(); then solve / solveTransposed as often as needed.
#include <Eigen/Dense>
#include <vector>

namespace slider::planner {

class BandedLu {
 public:
  // Throws std::invalid_argument unless n >= 1 and the bandwidths are >= 0.
  BandedLu(int n, int lower, int upper);

  // Zeroes every entry (before the matrix is set again).
  void setZero();
  // Entry (r, c) of the matrix before factorize(); c - r must lie in [-lower, upper]
  // (std::out_of_range otherwise).
  double& at(int r, int c);
  // P A = L U in place. False when a pivot is zero or not finite (singular to the band's
  // arithmetic); the solves are then undefined.
  bool factorize();
  // Solves A x = b for each column of b (n rows), in place.
  void solve(Eigen::MatrixXd& b) const;
  // Solves A^T x = g for each column of g (n rows), in place.
  void solveTransposed(Eigen::MatrixXd& g) const;

  [[nodiscard]] int size() const { return n_; }

 private:
  [[nodiscard]] double& cell(int r, int c) { return a_[static_cast<std::size_t>(r * width_ + c - r + p_)]; }
  [[nodiscard]] double cell(int r, int c) const { return a_[static_cast<std::size_t>(r * width_ + c - r + p_)]; }

  int n_, p_, q_, width_;
  std::vector<double> a_;  // row-major band storage, width_ = 2 p + q + 1 per row
  std::vector<int> piv_;   // row k was swapped with row piv_[k] at step k
};

}  // namespace slider::planner
