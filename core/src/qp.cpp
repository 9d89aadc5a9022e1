// Hand-written on purpose: the MIQP of Algorithm 1 is the heart of the project, and its QPs are
// tiny (3 variables per group), so a dedicated exact dual active-set method (Goldfarb-Idnani
// on the least-distance form) beats any general solver in speed, with no dependency.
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

// The QP in least-distance form: minimise |y|^2 subject to g_k . y >= h_k, |g_k| = 1,
// where y = sqrt(weight) * (x - target).
struct LeastDistance {
  Eigen::MatrixXd g;  // one constraint per column
  Eigen::VectorXd h;
  bool trivially_infeasible = false;
};

LeastDistance to_least_distance(const DiagonalQp& qp,
                                const std::vector<const LinearConstraint*>& extra) {
  const Eigen::ArrayXd inv_sqrt_w = qp.weight.array().sqrt().inverse();
  const std::size_t m = qp.constraints.size() + extra.size();
  LeastDistance ld;
  ld.g.resize(qp.weight.size(), static_cast<Eigen::Index>(m));
  ld.h.resize(static_cast<Eigen::Index>(m));
  Eigen::Index col = 0;
  auto add = [&](const LinearConstraint& c) {
    Eigen::VectorXd scaled = (c.a.array() * inv_sqrt_w).matrix();
    const double norm = scaled.norm();
    const double rhs = c.b - c.a.dot(qp.target);
    if (norm == 0) {
      if (rhs > kFeasibilityTolerance) ld.trivially_infeasible = true;
      return;
    }
    ld.g.col(col) = scaled / norm;
    ld.h(col) = rhs / norm;
    ++col;
  };
  for (const auto& c : qp.constraints) add(c);
  for (const auto* c : extra) add(*c);
  ld.g.conservativeResize(Eigen::NoChange, col);
  ld.h.conservativeResize(col);
  return ld;
}

// Goldfarb-Idnani with the identity Hessian: start at the unconstrained optimum y = 0 and add
// the most violated constraint at a time, dropping active ones whose multiplier would turn
// negative. Every iterate is dual feasible, so infeasibility shows up as a direction in which
// the dual grows without bound.
std::optional<Eigen::VectorXd> solve_least_distance(const LeastDistance& ld) {
  const Eigen::Index n = ld.g.rows();
  const Eigen::Index m = ld.g.cols();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Index> active;
  std::vector<double> u;  // multipliers of the active constraints
  const long max_iterations = 50 * (m + n) + 100;
  long iterations = 0;

  while (true) {
    Eigen::Index p = -1;
    double worst = -kFeasibilityTolerance;
    for (Eigen::Index k = 0; k < m; ++k) {
      const double slack = ld.g.col(k).dot(y) - ld.h(k);
      if (slack < worst && std::find(active.begin(), active.end(), k) == active.end()) {
        worst = slack;
        p = k;
      }
    }
    if (p < 0) return y;
    const Eigen::VectorXd np = ld.g.col(p);
    double up = 0;
    while (true) {
      if (++iterations > max_iterations) throw std::runtime_error("QP solver did not converge");
      const auto k = static_cast<Eigen::Index>(active.size());
      Eigen::VectorXd z = np;
      Eigen::VectorXd r(k);
      if (k > 0) {
        Eigen::MatrixXd nm(n, k);
        for (Eigen::Index j = 0; j < k; ++j) nm.col(j) = ld.g.col(active[j]);
        r = (nm.transpose() * nm).ldlt().solve(nm.transpose() * np);
        z -= nm * r;
      }
      double t1 = std::numeric_limits<double>::infinity();
      Eigen::Index drop = -1;
      for (Eigen::Index j = 0; j < k; ++j) {
        if (r(j) > 1e-12 && u[j] / r(j) < t1) {
          t1 = u[j] / r(j);
          drop = j;
        }
      }
      const double zz = z.squaredNorm();
      const bool step_in_primal = zz > 1e-20;
      if (!step_in_primal && drop < 0) return std::nullopt;
      const double t2 = step_in_primal ? -(np.dot(y) - ld.h(p)) / zz
                                       : std::numeric_limits<double>::infinity();
      const double t = std::min(t1, t2);
      if (step_in_primal) y += t * z;
      for (Eigen::Index j = 0; j < k; ++j) u[j] = std::max(0.0, u[j] - t * r(j));
      up += t;
      if (t2 <= t1) {
        active.push_back(p);
        u.push_back(up);
        break;
      }
      active.erase(active.begin() + drop);
      u.erase(u.begin() + drop);
    }
  }
}

}  // namespace

std::optional<QpSolution> solve_qp(const DiagonalQp& qp,
                                   const std::vector<const LinearConstraint*>& extra) {
  if ((qp.weight.array() <= 0).any()) throw std::invalid_argument("QP weights must be positive");
  const LeastDistance ld = to_least_distance(qp, extra);
  if (ld.trivially_infeasible) return std::nullopt;
  const auto y = solve_least_distance(ld);
  if (!y) return std::nullopt;
  QpSolution s;
  s.x = qp.target + (y->array() / qp.weight.array().sqrt()).matrix();
  s.objective = qp.objective(s.x);
  return s;
}

namespace {

// Positive when violated: the distance by which x misses the half-plane.
double violation(const LinearConstraint& c, const Eigen::VectorXd& x) {
  const double norm = c.a.norm();
  return norm == 0 ? c.b : (c.b - c.a.dot(x)) / norm;
}

// Index of the disjunction x violates most, or -1 if x satisfies them all.
long most_violated(const std::vector<Disjunction>& disjunctions, const Eigen::VectorXd& x) {
  long best = -1;
  double worst = kFeasibilityTolerance * 10;
  for (std::size_t d = 0; d < disjunctions.size(); ++d) {
    double least = std::numeric_limits<double>::infinity();
    for (const auto& option : disjunctions[d].options) {
      least = std::min(least, violation(option, x));
      if (least <= worst) break;
    }
    if (least > worst) {
      worst = least;
      best = static_cast<long>(d);
    }
  }
  return best;
}

struct Node {
  double bound;
  long id;
  std::vector<std::pair<int, int>> choices;  // (disjunction, option)
  QpSolution solution;
};

struct WorseBound {
  bool operator()(const Node& a, const Node& b) const {
    return a.bound > b.bound || (a.bound == b.bound && a.id > b.id);
  }
};

}  // namespace

MiqpResult solve_miqp(const DiagonalQp& qp, const std::vector<Disjunction>& disjunctions,
                      long max_nodes) {
  MiqpResult result;
  auto solve_node = [&](const std::vector<std::pair<int, int>>& choices) {
    std::vector<const LinearConstraint*> extra;
    extra.reserve(choices.size());
    for (const auto& [d, o] : choices) extra.push_back(&disjunctions[d].options[o]);
    return solve_qp(qp, extra);
  };
  std::priority_queue<Node, std::vector<Node>, WorseBound> open;
  long next_id = 0;
  if (auto root = solve_node({})) {
    open.push(Node{root->objective, next_id++, {}, std::move(*root)});
  }
  double incumbent = std::numeric_limits<double>::infinity();
  auto improves = [&](double bound) {
    return !std::isfinite(incumbent) || bound < incumbent - 1e-12 * std::abs(incumbent);
  };

  while (!open.empty()) {
    Node node = open.top();
    open.pop();
    ++result.nodes;
    if (!improves(node.bound)) continue;
    const long d = most_violated(disjunctions, node.solution.x);
    if (d < 0) {
      // Best first: no open node can do better than this feasible one.
      result.feasible = true;
      result.proven_optimal = true;
      result.solution = std::move(node.solution);
      return result;
    }
    if (result.nodes >= max_nodes) break;
    const auto& options = disjunctions[static_cast<std::size_t>(d)].options;
    for (std::size_t o = 0; o < options.size(); ++o) {
      auto choices = node.choices;
      choices.emplace_back(static_cast<int>(d), static_cast<int>(o));
      auto child = solve_node(choices);
      if (!child || !improves(child->objective)) continue;
      if (most_violated(disjunctions, child->x) < 0) {
        incumbent = child->objective;
        result.feasible = true;
        result.solution = *child;
      }
      open.push(Node{child->objective, next_id++, std::move(choices), std::move(*child)});
    }
  }
  // Either infeasible (the tree is exhausted without a feasible leaf), or the node limit was
  // reached: then the best feasible solution seen, if any, is returned unproven.
  result.proven_optimal = open.empty() && result.feasible;
  return result;
}

}  // namespace swarmform
