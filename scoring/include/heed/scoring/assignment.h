#pragma once
// Linear assignment (minimum-cost bipartite matching) on rectangular cost matrices, the solver
// behind every matching step of the tracking metrics (TrackEval calls scipy's
// linear_sum_assignment for the same purpose).

#include <vector>

#include <Eigen/Core>

namespace heed::scoring {

/// A minimum-cost assignment of rows to columns. Exactly min(rows, cols) pairs are made.
struct Assignment {
  std::vector<int> col_for_row;  ///< per row: the assigned column, or -1
  std::vector<int> row_for_col;  ///< per column: the assigned row, or -1
  double cost = 0.0;             ///< sum of the assigned entries
};

/// Solves min sum cost(i, col_for_row[i]) over all assignments that pair min(rows, cols) rows
/// and columns one to one. Shortest augmenting paths with dual potentials (Jonker-Volgenant /
/// Crouse 2016, the method scipy uses), O(n^2 m) for n = min(rows, cols), m = max(rows, cols).
/// Throws std::invalid_argument if an entry is not finite.
Assignment SolveAssignment(const Eigen::MatrixXd& cost);

}  // namespace heed::scoring
