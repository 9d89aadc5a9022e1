// Convex QPs with a diagonal Hessian and linear inequalities, and a branch-and-bound over
// disjunctions of linear constraints on top of them: the mixed-integer convex QP of the
// paper's Algorithm 1, solved to a proven global optimum.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace swarmform {

// The coefficients of a linear constraint: the nonzeros of a few of many variables, indices
// ascending. Up to four are stored inline, with no allocation: the layout search builds
// hundreds of thousands of rows of three or four (letters among obstacles), and as
// Eigen::SparseVectors their two allocations each were a fifth of its time.
class SparseRow {
 public:
  SparseRow() = default;
  SparseRow(const Eigen::VectorXd& dense);               // its nonzeros (implicit on purpose)
  SparseRow(const Eigen::SparseVector<double>& sparse);  // likewise
  SparseRow(const SparseRow& other);
  SparseRow& operator=(const SparseRow& other);
  SparseRow(SparseRow&&) noexcept = default;
  SparseRow& operator=(SparseRow&&) noexcept = default;
  ~SparseRow() = default;

  void add(Eigen::Index i, double v);  // coefficient i += v
  std::size_t nonZeros() const { return size_; }
  int index(std::size_t e) const { return size_ <= kInline ? index_[e] : heap_->index[e]; }
  double value(std::size_t e) const { return size_ <= kInline ? value_[e] : heap_->value[e]; }
  double dot(const Eigen::VectorXd& x) const;
  double norm() const;
  Eigen::VectorXd dense(Eigen::Index n) const;  // as a vector of n

 private:
  static constexpr std::size_t kInline = 4;
  struct Heap {
    std::vector<int> index;
    std::vector<double> value;
  };
  std::uint32_t size_ = 0;
  int index_[kInline] = {};
  double value_[kInline] = {};
  std::unique_ptr<Heap> heap_;  // when there are more than kInline
};

// a . x >= b.
struct LinearConstraint {
  SparseRow a;
  double b = 0;
  LinearConstraint() = default;
  LinearConstraint(SparseRow coefficients, double rhs) : a(std::move(coefficients)), b(rhs) {}
  LinearConstraint(const Eigen::SparseVector<double>& coefficients, double rhs)
      : a(coefficients), b(rhs) {}
  LinearConstraint(const Eigen::VectorXd& coefficients, double rhs) : a(coefficients), b(rhs) {}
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
  // When a limit stopped the search: the relaxed solutions of the open nodes of least bound
  // (up to kRelaxedKept, in bound order, none feasible), for a heuristic to round.
  std::vector<Eigen::VectorXd> relaxed;
  static constexpr std::size_t kRelaxedKept = 16;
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
