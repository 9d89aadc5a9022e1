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

// A warm start for solve_assignment from an epsilon-scaling auction: column prices within a
// small epsilon of optimal and the matching they give (no u, no cost). For costs between two
// point sets (a glyph's points and a group's robots), JV's start-up phases settle few rows and
// its shortest paths then scan most of the matrix; from these prices they are short (1,000
// points: docs/results.md). Empty if the auction gave up on degenerate costs: then
// solve_assignment(cost, warm) solves cold. The optimum is JV's either way.
Assignment auction_prices(const CostMatrix& cost);

}  // namespace swarmform
