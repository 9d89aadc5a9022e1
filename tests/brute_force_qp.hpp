// An independent reference for small QPs: the optimum of a convex QP with linear inequality
// constraints is the minimiser over the affine hull of some set of at most n linearly
// independent active constraints, so enumerating every such set, keeping the feasible
// minimisers and taking the best gives the optimum (and proves infeasibility when none is
// feasible). Exponential, for tests only.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <vector>

#include "swarmform/qp.hpp"

namespace swarmform::testing {

inline std::optional<double> brute_force_qp(const DiagonalQp& qp,
                                            const std::vector<LinearConstraint>& cs,
                                            Eigen::VectorXd* argmin = nullptr) {
  const auto n = qp.weight.size();
  const auto m = static_cast<int>(cs.size());
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> subset;
  // min sum w (x - t)^2 s.t. A x = b: x = t + W^-1 A^T lambda, (A W^-1 A^T) lambda = b - A t.
  auto visit = [&](const std::vector<int>& act) {
    Eigen::VectorXd x = qp.target;
    if (!act.empty()) {
      Eigen::MatrixXd a(static_cast<Eigen::Index>(act.size()), n);
      Eigen::VectorXd b(static_cast<Eigen::Index>(act.size()));
      for (std::size_t i = 0; i < act.size(); ++i) {
        a.row(static_cast<Eigen::Index>(i)) =
            cs[static_cast<std::size_t>(act[i])].a.dense(n).transpose();
        b(static_cast<Eigen::Index>(i)) = cs[static_cast<std::size_t>(act[i])].b;
      }
      const Eigen::MatrixXd aw = a * qp.weight.cwiseInverse().asDiagonal();
      const Eigen::MatrixXd gram = aw * a.transpose();
      Eigen::FullPivLU<Eigen::MatrixXd> lu(gram);
      if (lu.rank() < gram.rows()) return;  // dependent rows: a smaller set covers it
      x += aw.transpose() * lu.solve(b - a * qp.target);
    }
    for (const auto& c : cs)
      if (c.a.dot(x) < c.b - 1e-9 * std::max(1.0, std::abs(c.b))) return;
    const double f = qp.objective(x);
    if (f < best) {
      best = f;
      if (argmin) *argmin = x;
    }
  };
  // All subsets of size <= n, by recursion.
  auto recurse = [&](auto&& self, int from) -> void {
    visit(subset);
    if (static_cast<Eigen::Index>(subset.size()) == n) return;
    for (int k = from; k < m; ++k) {
      subset.push_back(k);
      self(self, k + 1);
      subset.pop_back();
    }
  };
  recurse(recurse, 0);
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

}  // namespace swarmform::testing
