#include "slider/planner/banded_lu.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slider::planner {

BandedLu::BandedLu(int n, int lower, int upper) : n_(n), p_(lower), q_(upper), width_(2 * lower + upper + 1) {
  if (n < 1 || lower < 0 || upper < 0)
    throw std::invalid_argument("BandedLu: need n >= 1 and bandwidths >= 0, got n " + std::to_string(n) + ", lower " +
                                std::to_string(lower) + ", upper " + std::to_string(upper));
  a_.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(width_), 0.0);
  piv_.assign(static_cast<std::size_t>(n_), 0);
}

void BandedLu::setZero() { std::fill(a_.begin(), a_.end(), 0.0); }

double& BandedLu::at(int r, int c) {
  if (r < 0 || r >= n_ || c < 0 || c >= n_ || c - r < -p_ || c - r > q_)
    throw std::out_of_range("BandedLu::at(" + std::to_string(r) + ", " + std::to_string(c) + ") outside the band [-" +
                            std::to_string(p_) + ", " + std::to_string(q_) + "] of a " + std::to_string(n_) +
                            "-row matrix");
  return cell(r, c);
}

bool BandedLu::factorize() {
  for (int k = 0; k < n_; ++k) {
    const int last_row = std::min(n_ - 1, k + p_), last_col = std::min(n_ - 1, k + p_ + q_);
    int piv = k;
    for (int i = k + 1; i <= last_row; ++i)
      if (std::abs(cell(i, k)) > std::abs(cell(piv, k))) piv = i;
    const double d = cell(piv, k);
    if (d == 0.0 || !std::isfinite(d)) return false;
    piv_[static_cast<std::size_t>(k)] = piv;
    if (piv != k)
      for (int c = k; c <= last_col; ++c) std::swap(cell(k, c), cell(piv, c));
    for (int i = k + 1; i <= last_row; ++i) {
      double& l = cell(i, k);
      if (l == 0.0) continue;
      l /= d;
      for (int c = k + 1; c <= last_col; ++c) cell(i, c) -= l * cell(k, c);
    }
  }
  return true;
}

void BandedLu::solve(Eigen::MatrixXd& b) const {
  if (b.rows() != n_) throw std::invalid_argument("BandedLu::solve: right-hand side has the wrong row count");
  for (int k = 0; k < n_; ++k) {  // L y = P b, the swaps in the order they were made
    const int piv = piv_[static_cast<std::size_t>(k)];
    if (piv != k) b.row(k).swap(b.row(piv));
    for (int i = k + 1; i <= std::min(n_ - 1, k + p_); ++i)
      if (const double l = cell(i, k); l != 0.0) b.row(i) -= l * b.row(k);
  }
  for (int k = n_ - 1; k >= 0; --k) {  // U x = y
    for (int c = k + 1; c <= std::min(n_ - 1, k + p_ + q_); ++c)
      if (const double u = cell(k, c); u != 0.0) b.row(k) -= u * b.row(c);
    b.row(k) /= cell(k, k);
  }
}

void BandedLu::solveTransposed(Eigen::MatrixXd& g) const {
  if (g.rows() != n_) throw std::invalid_argument("BandedLu::solveTransposed: right-hand side has the wrong row count");
  for (int k = 0; k < n_; ++k) {  // U^T w = g
    for (int r = std::max(0, k - p_ - q_); r < k; ++r)
      if (const double u = cell(r, k); u != 0.0) g.row(k) -= u * g.row(r);
    g.row(k) /= cell(k, k);
  }
  for (int k = n_ - 1; k >= 0; --k) {  // x = P^T L^-T w: each step's L^T, then its swap, last first
    for (int i = k + 1; i <= std::min(n_ - 1, k + p_); ++i)
      if (const double l = cell(i, k); l != 0.0) g.row(k) -= l * g.row(i);
    const int piv = piv_[static_cast<std::size_t>(k)];
    if (piv != k) g.row(k).swap(g.row(piv));
  }
}

}  // namespace slider::planner
