// Hand-written on purpose: the MIQP of Algorithm 1 is the heart of the project, and its QPs are
// tiny (3 variables per group), so a dedicated exact dual active-set method (Goldfarb-Idnani
// on the least-distance form) beats any general solver, with no dependency. The dual method
// also suits branch and bound: a child adds one constraint to its parent, so it starts from
// the parent's optimum, which stays dual feasible, and usually needs one or two steps.
#include "swarmform/qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace swarmform {

double DiagonalQp::objective(const Eigen::VectorXd& x) const {
  return (weight.array() * (x - target).array().square()).sum() + constant;
}

namespace {

// Every constraint in least-distance form: minimise |y|^2 subject to g_k . y >= h_k with
// |g_k| = 1, where y = sqrt(weight) * (x - target). Slacks are then distances.
class ConstraintPool {
 public:
  explicit ConstraintPool(const DiagonalQp& qp)
      : qp_(qp), inv_sqrt_w_(qp.weight.array().sqrt().inverse()) {
    start_.push_back(0);
  }

  // Index of the added constraint, or kAlwaysTrue / kNeverTrue for a zero row.
  static constexpr int kAlwaysTrue = -1, kNeverTrue = -2;
  int add(const LinearConstraint& c) {
    const Eigen::VectorXd scaled = (c.a.array() * inv_sqrt_w_).matrix();
    const double norm = scaled.norm();
    const double rhs = c.b - c.a.dot(qp_.target);
    if (!std::isfinite(rhs) || !std::isfinite(norm))
      throw std::invalid_argument("QP constraint is not finite");
    if (norm == 0) return rhs > kFeasibilityTolerance ? kNeverTrue : kAlwaysTrue;
    // Kept sparse: the search evaluates options of every disjunction at every node, and each
    // touches a few of many variables.
    for (Eigen::Index i = 0; i < scaled.size(); ++i)
      if (scaled(i) != 0) {
        index_.push_back(static_cast<int>(i));
        value_.push_back(scaled(i) / norm);
      }
    start_.push_back(index_.size());
    h_.push_back(rhs / norm);
    return static_cast<int>(h_.size()) - 1;
  }
  double slack(int k, const Eigen::VectorXd& y) const {
    const auto i = static_cast<std::size_t>(k);
    double sum = -h_[i];
    for (std::size_t e = start_[i]; e < start_[i + 1]; ++e) sum += value_[e] * y(index_[e]);
    return sum;
  }
  Eigen::VectorXd g(int k) const {
    const auto i = static_cast<std::size_t>(k);
    Eigen::VectorXd out = Eigen::VectorXd::Zero(dim());
    for (std::size_t e = start_[i]; e < start_[i + 1]; ++e) out(index_[e]) = value_[e];
    return out;
  }
  double h(int k) const { return h_[static_cast<std::size_t>(k)]; }
  Eigen::VectorXd to_x(const Eigen::VectorXd& y) const {
    return qp_.target + (y.array() * inv_sqrt_w_).matrix();
  }
  Eigen::Index dim() const { return qp_.weight.size(); }

 private:
  const DiagonalQp& qp_;
  Eigen::ArrayXd inv_sqrt_w_;
  // Constraint k: the sum over e in [start_[k], start_[k+1]) of value_[e] y[index_[e]] is at
  // least h_[k].
  std::vector<std::size_t> start_;
  std::vector<int> index_;
  std::vector<double> value_;
  std::vector<double> h_;
};

// A dual feasible point: y with the active constraints and their multipliers.
struct DualState {
  Eigen::VectorXd y;
  std::vector<int> active;
  std::vector<double> u;
};

// Goldfarb-Idnani with the identity Hessian: from a dual feasible state, add the most violated
// constraint of `set` at a time, dropping active ones whose multiplier would turn negative.
// Infeasibility shows up as a direction in which the dual grows without bound.
// With a deadline that passes it gives up and returns false.
bool solve_ldp(const ConstraintPool& pool, const std::vector<int>& set, DualState& s,
               std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt) {
  const Eigen::Index n = pool.dim();
  const long max_iterations = 50 * static_cast<long>(set.size() + n) + 100;
  long iterations = 0;
  // The active constraints' normals as columns, kept in step with s.active.
  Eigen::MatrixXd nm(n, static_cast<Eigen::Index>(s.active.size()));
  for (std::size_t j = 0; j < s.active.size(); ++j)
    nm.col(static_cast<Eigen::Index>(j)) = pool.g(s.active[j]);
  while (true) {
    if (deadline && std::chrono::steady_clock::now() >= *deadline) return false;
    int p = -1;
    double worst = -kFeasibilityTolerance;
    for (int k : set) {
      const double slack = pool.slack(k, s.y);
      if (slack < worst && std::find(s.active.begin(), s.active.end(), k) == s.active.end()) {
        worst = slack;
        p = k;
      }
    }
    if (p < 0) return true;
    const Eigen::VectorXd np = pool.g(p);
    double up = 0;
    while (true) {
      if (++iterations > max_iterations) throw std::runtime_error("QP solver did not converge");
      const auto k = static_cast<Eigen::Index>(s.active.size());
      Eigen::VectorXd z = np;
      Eigen::VectorXd r(k);
      if (k > 0) {
        r = (nm.transpose() * nm).ldlt().solve(nm.transpose() * np);
        z.noalias() -= nm * r;
      }
      double t1 = std::numeric_limits<double>::infinity();
      Eigen::Index drop = -1;
      for (Eigen::Index j = 0; j < k; ++j) {
        if (r(j) > 1e-12 && s.u[j] / r(j) < t1) {
          t1 = s.u[j] / r(j);
          drop = j;
        }
      }
      const double zz = z.squaredNorm();
      const bool primal_step = zz > 1e-20;
      if (!primal_step && drop < 0) return false;
      const double t2 =
          primal_step ? -pool.slack(p, s.y) / zz : std::numeric_limits<double>::infinity();
      const double t = std::min(t1, t2);
      if (primal_step) s.y += t * z;
      for (Eigen::Index j = 0; j < k; ++j) s.u[j] = std::max(0.0, s.u[j] - t * r(j));
      up += t;
      if (t2 <= t1) {
        s.active.push_back(p);
        s.u.push_back(up);
        nm.conservativeResize(n, k + 1);
        nm.col(k) = np;
        break;
      }
      s.active.erase(s.active.begin() + drop);
      s.u.erase(s.u.begin() + drop);
      if (drop + 1 < k) nm.middleCols(drop, k - drop - 1) = nm.rightCols(k - drop - 1).eval();
      nm.conservativeResize(n, k - 1);
    }
  }
}

// The base constraints of a QP in a pool; nullopt if one is a zero row that can never hold.
std::optional<std::vector<int>> add_all(ConstraintPool& pool,
                                        const std::vector<LinearConstraint>& cs) {
  std::vector<int> set;
  for (const auto& c : cs) {
    const int k = pool.add(c);
    if (k == ConstraintPool::kNeverTrue) return std::nullopt;
    if (k >= 0) set.push_back(k);
  }
  return set;
}

}  // namespace

std::optional<QpSolution> solve_qp(const DiagonalQp& qp,
                                   const std::vector<const LinearConstraint*>& extra,
                                   std::optional<std::chrono::steady_clock::time_point> deadline) {
  if ((qp.weight.array() <= 0).any()) throw std::invalid_argument("QP weights must be positive");
  ConstraintPool pool(qp);
  auto set = add_all(pool, qp.constraints);
  if (!set) return std::nullopt;
  for (const auto* c : extra) {
    const int k = pool.add(*c);
    if (k == ConstraintPool::kNeverTrue) return std::nullopt;
    if (k >= 0) set->push_back(k);
  }
  DualState s{Eigen::VectorXd::Zero(qp.weight.size()), {}, {}};
  if (!solve_ldp(pool, *set, s, deadline)) return std::nullopt;
  QpSolution out;
  out.x = pool.to_x(s.y);
  out.objective = qp.objective(out.x);
  return out;
}

namespace {

struct Node {
  double bound;
  long id;
  std::vector<int> set;  // pool indices of the constraints in force
  DualState state;
};

struct WorseBound {
  bool operator()(const Node& a, const Node& b) const {
    return a.bound > b.bound || (a.bound == b.bound && a.id > b.id);
  }
};

// Options of every disjunction in the pool. An option that always holds satisfies its
// disjunction for good; one that never holds is left out.
struct PooledDisjunction {
  std::vector<int> options;
  bool always = false;
};

// Index of the disjunction y violates most, or -1 if y satisfies them all.
long most_violated(const ConstraintPool& pool, const std::vector<PooledDisjunction>& ds,
                   const Eigen::VectorXd& y) {
  long best = -1;
  double worst = 10 * kFeasibilityTolerance;
  for (std::size_t d = 0; d < ds.size(); ++d) {
    if (ds[d].always) continue;
    double least = std::numeric_limits<double>::infinity();
    for (int k : ds[d].options) {
      least = std::min(least, -pool.slack(k, y));
      if (least <= worst) break;
    }
    if (least > worst) {
      worst = least;
      best = static_cast<long>(d);
    }
  }
  return best;
}

}  // namespace

MiqpResult solve_miqp(const DiagonalQp& qp, const std::vector<Disjunction>& disjunctions,
                      const MiqpLimits& limits) {
  if ((qp.weight.array() <= 0).any()) throw std::invalid_argument("QP weights must be positive");
  MiqpResult result;
  ConstraintPool pool(qp);
  auto base = add_all(pool, qp.constraints);
  if (!base) return result;
  std::vector<PooledDisjunction> pooled(disjunctions.size());
  for (std::size_t d = 0; d < disjunctions.size(); ++d) {
    for (const auto& option : disjunctions[d].options) {
      const int k = pool.add(option);
      if (k == ConstraintPool::kAlwaysTrue) pooled[d].always = true;
      if (k >= 0) pooled[d].options.push_back(k);
    }
    if (!pooled[d].always && pooled[d].options.empty()) return result;  // nothing can hold
  }
  auto objective = [&](const DualState& s) { return s.y.squaredNorm() + qp.constant; };

  std::priority_queue<Node, std::vector<Node>, WorseBound> open;
  long next_id = 0;
  {
    Node root{0, next_id++, *base, DualState{Eigen::VectorXd::Zero(qp.weight.size()), {}, {}}};
    if (solve_ldp(pool, root.set, root.state)) {
      root.bound = objective(root.state);
      open.push(std::move(root));
    }
  }
  double incumbent = limits.cutoff;  // a solution of this cost is known (elsewhere, at first)
  bool found = false;
  DualState best;
  auto improves = [&](double bound) {
    return !std::isfinite(incumbent) || bound < incumbent - 1e-12 * std::abs(incumbent);
  };
  // A child of `parent` with option k in force; none if infeasible or not below the incumbent.
  auto child_of = [&](const Node& parent, int k) -> std::optional<Node> {
    Node child{0, next_id++, parent.set, parent.state};
    child.set.push_back(k);
    if (!solve_ldp(pool, child.set, child.state)) return std::nullopt;
    child.bound = objective(child.state);
    if (!improves(child.bound)) return std::nullopt;
    return child;
  };
  auto finish = [&](const DualState& s, bool proven) {
    result.feasible = true;
    result.proven_optimal = proven;
    result.solution.x = pool.to_x(s.y);
    result.solution.objective = qp.objective(result.solution.x);
    if (proven) result.lower_bound = result.solution.objective;
    return result;
  };

  // A dive first: depth first from the root, into the child of least bound first, until a
  // feasible node (the first incumbent, so that best first can prune from the start and a
  // search stopped by a limit still has a solution), for at most an eighth of the nodes and
  // of the time (the best-first search needs the rest: a dive of half the budget made the
  // 12-obstacle benchmark miss a limit it met without). It does not change the optimum: the
  // best-first search below covers the whole tree.
  if (!open.empty()) {
    const long dive_nodes = std::max(1L, limits.max_nodes / 8);
    const auto now = std::chrono::steady_clock::now();
    const auto dive_end = limits.deadline ? now + (*limits.deadline - now) / 8
                                          : std::chrono::steady_clock::time_point::max();
    std::vector<Node> stack{open.top()};
    while (!stack.empty() && result.nodes < dive_nodes &&
           std::chrono::steady_clock::now() < dive_end) {
      Node cur = std::move(stack.back());
      stack.pop_back();
      if (!improves(cur.bound)) continue;
      const long d = most_violated(pool, pooled, cur.state.y);
      if (d < 0) {
        incumbent = cur.bound;
        best = cur.state;
        found = true;
        break;
      }
      std::vector<Node> children;
      for (int k : pooled[static_cast<std::size_t>(d)].options) {
        ++result.nodes;
        if (auto child = child_of(cur, k)) children.push_back(std::move(*child));
      }
      std::sort(children.begin(), children.end(),
                [](const Node& x, const Node& y) { return x.bound > y.bound; });
      for (auto& c : children) stack.push_back(std::move(c));
    }
  }

  while (!open.empty()) {
    Node node = open.top();
    open.pop();
    ++result.nodes;
    if (!improves(node.bound)) continue;
    const long d = most_violated(pool, pooled, node.state.y);
    // Best first: no open node can do better than this feasible one.
    if (d < 0) return finish(node.state, true);
    const bool out_of_nodes = result.nodes >= limits.max_nodes;
    const bool out_of_time =
        limits.deadline && std::chrono::steady_clock::now() >= *limits.deadline;
    if (out_of_nodes || out_of_time) {
      result.node_limit_reached = out_of_nodes;
      result.time_limit_reached = !out_of_nodes;
      result.lower_bound = node.bound;  // best first: the least bound still open
      break;
    }
    for (int k : pooled[static_cast<std::size_t>(d)].options) {
      auto child = child_of(node, k);
      if (!child) continue;
      if (most_violated(pool, pooled, child->state.y) < 0) {
        incumbent = child->bound;
        best = child->state;
        found = true;
      }
      open.push(std::move(*child));
    }
  }
  // The tree is exhausted (infeasible unless an incumbent was found), or a limit was reached:
  // then the best feasible solution seen, if any, is returned unproven.
  const bool exhausted = open.empty() || !improves(open.top().bound);
  if (exhausted && !result.node_limit_reached && !result.time_limit_reached)
    result.lower_bound = incumbent;  // nothing below it; infinite when nothing is feasible
  if (found) {
    const double bound = result.lower_bound;
    finish(best, exhausted && !result.node_limit_reached && !result.time_limit_reached);
    if (!result.proven_optimal) result.lower_bound = std::min(bound, result.solution.objective);
  }
  return result;
}

}  // namespace swarmform
