// Exact dense linear assignment (minimum-cost perfect matching on a square cost matrix).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmform {

using CostMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Assignment {
  std::vector<int> row_to_col;  // row i is matched to column row_to_col[i]
  std::vector<int> col_to_row;
  // Dual certificate: cost(i, j) - u[i] - v[j] >= 0 for all i, j, with equality on the matching.
  std::vector<double> u, v;
  double cost = 0;  // sum of cost(i, row_to_col[i])
};

// Solves the n x n problem exactly (Jonker-Volgenant). n = 0 gives an empty assignment.
// Costs must be finite.
Assignment solve_assignment(const CostMatrix& cost);

// Same optimum, started from an earlier solution of a nearby problem of the same size (the
// controller's re-assignment each step): the earlier column duals and the still-optimal part of
// the earlier matching are kept, and only the rest is re-augmented.
Assignment solve_assignment(const CostMatrix& cost, const Assignment& warm);

}  // namespace swarmform
