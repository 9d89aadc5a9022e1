// Convex QPs with a diagonal Hessian and linear inequalities, and a branch-and-bound over
// disjunctions of linear constraints on top of them: the mixed-integer convex QP of the
// paper's Algorithm 1, solved to a proven global optimum.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <chrono>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace swarmform {

// a . x >= b. Sparse: the layout search has tens of thousands, each over a few variables of
// one or two letters.
struct LinearConstraint {
  Eigen::SparseVector<double> a;
  double b = 0;
  LinearConstraint() = default;
  LinearConstraint(Eigen::SparseVector<double> coefficients, double rhs)
      : a(std::move(coefficients)), b(rhs) {}
  LinearConstraint(const Eigen::VectorXd& coefficients, double rhs)
      : a(coefficients.sparseView()), b(rhs) {}
};

// minimize  sum_i weight[i] * (x[i] - target[i])^2 + constant   subject to constraints.
struct DiagonalQp {
  Eigen::VectorXd weight;  // all > 0
  Eigen::VectorXd target;
  double constant = 0;
  std::vector<LinearConstraint> constraints;

  double objective(const Eigen::VectorXd& x) const;
};

struct QpSolution {
  Eigen::VectorXd x;
  double objective = 0;
};

// Exact solution (dual active-set method of Goldfarb and Idnani); nullopt if infeasible.
// `extra` constraints are added to qp.constraints (the branch-and-bound's choices).
// With a deadline, nullopt also when it passes first (the layout heuristics' QPs can be large).
std::optional<QpSolution> solve_qp(
    const DiagonalQp& qp, const std::vector<const LinearConstraint*>& extra = {},
    std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt);

// At least one of `options` must hold.
struct Disjunction {
  std::vector<LinearConstraint> options;
};

struct MiqpResult {
  bool feasible = false;
  bool proven_optimal = false;  // false only if a limit was reached
  bool node_limit_reached = false;
  bool time_limit_reached = false;
  bool memory_limit_reached = false;  // the open nodes reached max_open_bytes
  bool limited() const { return node_limit_reached || time_limit_reached || memory_limit_reached; }
  QpSolution solution;
  long nodes = 0;
  // No solution costs less: the optimum when proven, else the least bound of the open nodes
  // (with a cutoff that nothing beat: the cutoff, if the tree was exhausted).
  double lower_bound = -std::numeric_limits<double>::infinity();
};

struct MiqpLimits {
  long max_nodes = 200000;
  // Stop when this passes (the best solution found so far is returned, unproven).
  std::optional<std::chrono::steady_clock::time_point> deadline;
  // A solution of this cost is known elsewhere: only better ones are searched for. If none is
  // found, `feasible` is false and `lower_bound` bounds every solution (it is at most cutoff
  // when the tree was exhausted, as then none is better).
  double cutoff = std::numeric_limits<double>::infinity();
  // The open nodes of the best-first search may hold at most this much memory (about 1 KB
  // each for 20 letters; with the allocator's and the heap's slack the process holds up to
  // twice as much): past it the search stops as at a limit, unproven, with its bound.
  std::size_t max_open_bytes = std::size_t{512} << 20;
};

// A promise that speeds up the search and changes nothing else: whenever one of `guard` holds,
// every disjunction with index in [first, last) holds too (a letter far from an obstacle keeps
// all its points clear of it). The search then skips the block instead of checking each one.
// Blocks may nest (a letter, and runs of its points).
struct DisjunctionBlock {
  std::size_t first = 0, last = 0;
  std::vector<LinearConstraint> guard;
};
// Global optimum of the QP under every disjunction, by best-first branch and bound: each node
// solves the QP with the options chosen so far; the most violated disjunction is branched on.
MiqpResult solve_miqp(const DiagonalQp& qp, const std::vector<Disjunction>& disjunctions,
                      const MiqpLimits& limits, const std::vector<DisjunctionBlock>& blocks = {});
inline MiqpResult solve_miqp(const DiagonalQp& qp, const std::vector<Disjunction>& disjunctions,
                             long max_nodes) {
  return solve_miqp(qp, disjunctions, MiqpLimits{max_nodes, std::nullopt});
}

// Tolerance on constraint violation, in the constraint's own units after normalising a to
// unit length (distances in workspace units).
inline constexpr double kFeasibilityTolerance = 1e-9;

}  // namespace swarmform
