#pragma once
// Open asymmetric TSP: visit every node once, starting at node 0, no return to the start.
// cost(i, j) is the cost of going from i to j (need not equal cost(j, i)); infinite / very
// large entries mark impossible transitions (they are kept finite internally).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace slider::planner {

struct AtspConfig {
  // Largest node count (including the start) solved exactly with Held-Karp. Range [1, 16].
  int exact_max_nodes = 13;
  // Iterated-local-search restarts (double-bridge kick + local search) after the first local
  // optimum. Range [0, 100000]. The number actually run is scaled down for large instances so
  // that iterations * n stays <= ils_work_budget.
  int ils_iterations = 300;
  // Upper bound on ils_iterations * n (work budget for big instances). Range [1, 1e9].
  long ils_work_budget = 3000;
  // The same bound when a warm start is given: the search goes on from the previous tour, so a
  // replan needs fewer kicks (a 200-point replan sequence: a third of the cold budget gives a
  // cheaper tour sum in a third of the time; test Atsp.WarmStart...). Range [1, 1e9].
  long warm_ils_work_budget = 1000;
  // Longest segment moved by Or-opt. Range [1, 10].
  int or_opt_max_len = 3;
  // Seed of the deterministic RNG used by the kicks.
  std::uint64_t seed = 42;
  void validate() const;
};

struct AtspResult {
  std::vector<int> order;   // node indices, order[0] == 0 (the start); empty for n == 0
  double cost = 0.0;        // sum of cost(order[k], order[k+1])
  bool exact = false;       // true when solved by Held-Karp
  int local_search_moves = 0;
  int ils_iterations_run = 0;
};

// Throws std::invalid_argument when the matrix is not square or holds NaN / negative costs.
// `warm`: an order of some of the nodes 1..n-1 (e.g. the previous replan's tour of the nodes
// still present). When given on an instance beyond Held-Karp, it is the one construction: the
// other nodes are inserted where they cost least, then the local search and the iterated local
// search run from it as from a cold construction (a replan's tour improves on the last one's
// instead of starting over). Throws std::invalid_argument for an index out of range or twice.
AtspResult solveOpenAtsp(const Eigen::MatrixXd& cost, const AtspConfig& cfg = {}, const std::vector<int>& warm = {});

// Exact Held-Karp (O(2^n n^2)); throws std::invalid_argument for n > 20.
AtspResult solveOpenAtspExact(const Eigen::MatrixXd& cost);

// Cost of an open path over the matrix.
double openPathCost(const Eigen::MatrixXd& cost, const std::vector<int>& order);

}  // namespace slider::planner
