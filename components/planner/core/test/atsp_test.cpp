#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "slider/planner/atsp.h"

using slider::planner::AtspConfig;
using slider::planner::openPathCost;
using slider::planner::solveOpenAtsp;
using slider::planner::solveOpenAtspExact;

namespace {

// Random asymmetric instance: Euclidean distance of random points plus a random one-way
// surcharge (so cost(i,j) != cost(j,i)).
Eigen::MatrixXd randomInstance(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 100.0), s(0.0, 30.0);
  std::vector<Eigen::Vector2d> p(static_cast<std::size_t>(n));
  for (auto& q : p) q = {u(rng), u(rng)};
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) c(i, j) = i == j ? 0.0 : (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(j)]).norm() + s(rng);
  return c;
}

bool isPermutationFromZero(const std::vector<int>& order, int n) {
  if (static_cast<int>(order.size()) != n || order.front() != 0) return false;
  std::vector<int> s = order;
  std::sort(s.begin(), s.end());
  for (int i = 0; i < n; ++i)
    if (s[static_cast<std::size_t>(i)] != i) return false;
  return true;
}

double bruteForce(const Eigen::MatrixXd& c) {
  std::vector<int> rest(static_cast<std::size_t>(c.rows() - 1));
  std::iota(rest.begin(), rest.end(), 1);
  double best = 1e300;
  do {
    std::vector<int> o{0};
    o.insert(o.end(), rest.begin(), rest.end());
    best = std::min(best, openPathCost(c, o));
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

}  // namespace

TEST(Atsp, HeldKarpMatchesBruteForce) {
  std::mt19937 rng(1);
  for (int n = 1; n <= 8; ++n)
    for (int rep = 0; rep < 5; ++rep) {
      const auto c = randomInstance(n, rng);
      const auto r = solveOpenAtspExact(c);
      ASSERT_TRUE(isPermutationFromZero(r.order, n));
      EXPECT_TRUE(r.exact);
      EXPECT_NEAR(r.cost, openPathCost(c, r.order), 1e-9);
      EXPECT_NEAR(r.cost, bruteForce(c), 1e-9) << "n=" << n;
    }
}

TEST(Atsp, HeuristicWithinTwoPercentOfExactUpToTwelve) {
  std::mt19937 rng(7);
  AtspConfig cfg;
  cfg.exact_max_nodes = 1;  // force the heuristic
  int worse = 0, total = 0;
  double worst = 0.0;
  for (int n = 5; n <= 12; ++n)
    for (int rep = 0; rep < 25; ++rep) {
      const auto c = randomInstance(n, rng);
      const auto ex = solveOpenAtspExact(c);
      const auto h = solveOpenAtsp(c, cfg);
      ASSERT_TRUE(isPermutationFromZero(h.order, n));
      EXPECT_FALSE(h.exact);
      EXPECT_NEAR(h.cost, openPathCost(c, h.order), 1e-9);
      EXPECT_GE(h.cost, ex.cost - 1e-9);
      const double gap = h.cost / ex.cost - 1.0;
      worst = std::max(worst, gap);
      EXPECT_LE(gap, 0.02) << "n=" << n << " rep=" << rep;
      worse += gap > 1e-9;
      ++total;
    }
  RecordProperty("worst_gap", std::to_string(worst));
  RecordProperty("non_optimal", std::to_string(worse) + "/" + std::to_string(total));
}

TEST(Atsp, DefaultUsesExactForSmallInstances) {
  std::mt19937 rng(3);
  const auto c = randomInstance(10, rng);
  const auto r = solveOpenAtsp(c);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.cost, solveOpenAtspExact(c).cost, 1e-9);
}

TEST(Atsp, ReversalIsNotCostNeutral) {
  // A chain that is cheap only one way: 0->1->2->3->4 costs 1 each, the reverse costs 100.
  const int n = 5;
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(n, n, 50.0);
  for (int i = 0; i + 1 < n; ++i) { c(i, i + 1) = 1.0; c(i + 1, i) = 100.0; }
  AtspConfig cfg;
  cfg.exact_max_nodes = 1;
  const auto r = solveOpenAtsp(c, cfg);
  EXPECT_EQ(r.order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(r.cost, 4.0);
}

TEST(Atsp, LargeInstancesGiveValidToursBetterThanNearestNeighbour) {
  std::mt19937 rng(11);
  for (int n : {20, 50, 100, 200}) {
    const auto c = randomInstance(n, rng);
    const auto r = solveOpenAtsp(c);
    ASSERT_TRUE(isPermutationFromZero(r.order, n));
    // Nearest neighbour for reference.
    std::vector<int> nn{0};
    std::vector<char> used(static_cast<std::size_t>(n), 0);
    used.front() = 1;
    for (int s = 1; s < n; ++s) {
      int best = -1;
      for (int j = 0; j < n; ++j)
        if (!used[static_cast<std::size_t>(j)] && (best < 0 || c(nn.back(), j) < c(nn.back(), best))) best = j;
      used[static_cast<std::size_t>(best)] = 1;
      nn.push_back(best);
    }
    EXPECT_LT(r.cost, openPathCost(c, nn)) << "n=" << n;
  }
}

TEST(Atsp, InfiniteEntriesAvoidedWhenPossible) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(4, 4, 1.0);
  c(0, 1) = std::numeric_limits<double>::infinity();
  const auto r = solveOpenAtsp(c);
  EXPECT_NE(r.order[1], 1);
  EXPECT_DOUBLE_EQ(r.cost, 3.0);
}

TEST(Atsp, BadInputRejected) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Ones(3, 3);
  c(1, 2) = std::nan("");
  EXPECT_THROW(solveOpenAtsp(c), std::invalid_argument);
  c(1, 2) = -1.0;
  EXPECT_THROW(solveOpenAtsp(c), std::invalid_argument);
  EXPECT_THROW(solveOpenAtsp(Eigen::MatrixXd::Ones(2, 3)), std::invalid_argument);
  AtspConfig bad;
  bad.exact_max_nodes = 40;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_TRUE(solveOpenAtsp(Eigen::MatrixXd(0, 0)).order.empty());
  EXPECT_EQ(solveOpenAtsp(Eigen::MatrixXd::Zero(1, 1)).order, std::vector<int>{0});
}

TEST(Atsp, WarmStartRejectsBadNodes) {
  std::mt19937 rng(3);
  const auto c = randomInstance(20, rng);
  EXPECT_THROW(solveOpenAtsp(c, {}, {0, 1}), std::invalid_argument);   // the start is not a warm node
  EXPECT_THROW(solveOpenAtsp(c, {}, {3, 20}), std::invalid_argument);  // out of range
  EXPECT_THROW(solveOpenAtsp(c, {}, {3, 5, 3}), std::invalid_argument);
  EXPECT_THROW(solveOpenAtsp(c.topLeftCorner(5, 5), {}, {7}), std::invalid_argument);  // checked on exact instances too
}

// A replan sequence: 200 points, each step the start moves and 4 points go, 4 new ones come.
// Warm-started from the previous step's tour (its surviving points in order) with the warm
// budget (a third of the cold one), the tours are valid, their sum is cheaper than the cold
// solver's and they take fewer local-search moves (the search goes on where the last one
// stopped). Seeded, so the figures are fixed: cost 92098 vs 92247, 790 vs 2924 moves (with the
// cold budget: 91957, 2375 moves). Ignoring `warm` makes the two solves equal and the test fail.
TEST(Atsp, WarmStartFromThePreviousTourBeatsAColdStartOverReplans) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  struct Pt { Eigen::Vector2d p; int id; };
  std::vector<Pt> pts;
  int next_id = 0;
  for (int k = 0; k < 200; ++k) pts.push_back({{u(rng), u(rng)}, next_id++});
  Eigen::Vector2d start(50, 50);
  std::vector<int> prev_ids;  // previous warm tour, by point id
  double cold_sum = 0.0, warm_sum = 0.0;
  long cold_moves = 0, warm_moves = 0;
  for (int step = 0; step < 30; ++step) {
    const int n = static_cast<int>(pts.size()) + 1;
    Eigen::MatrixXd c(n, n);
    auto at = [&](int i) { return i == 0 ? start : pts[static_cast<std::size_t>(i - 1)].p; };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) c(i, j) = (i == j || j == 0) ? 0.0 : (at(i) - at(j)).norm() + (i == 0 ? 0.0 : 0.1 * j);
    std::vector<int> warm;
    for (int id : prev_ids)
      for (int i = 1; i < n; ++i)
        if (pts[static_cast<std::size_t>(i - 1)].id == id) warm.push_back(i);
    const auto cold = solveOpenAtsp(c);
    const auto hot = solveOpenAtsp(c, {}, warm);
    cold_moves += cold.local_search_moves;
    warm_moves += hot.local_search_moves;
    ASSERT_TRUE(isPermutationFromZero(hot.order, n)) << "step " << step;
    EXPECT_NEAR(hot.cost, openPathCost(c, hot.order), 1e-9);
    cold_sum += cold.cost;
    warm_sum += hot.cost;
    prev_ids.clear();
    for (std::size_t k = 1; k < hot.order.size(); ++k) prev_ids.push_back(pts[static_cast<std::size_t>(hot.order[k] - 1)].id);
    // Move on: the start toward the tour's first point, 4 points seen, 4 new.
    start += 0.5 * (at(hot.order[1]) - start);
    for (int k = 0; k < 4; ++k) pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(rng() % pts.size()));
    for (int k = 0; k < 4; ++k) pts.push_back({{u(rng), u(rng)}, next_id++});
  }
  EXPECT_LT(warm_sum, cold_sum);
  EXPECT_LT(warm_moves, cold_moves);
}
