#include "heed/scoring/assignment.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace heed::scoring {

Assignment SolveAssignment(const Eigen::MatrixXd& cost) {
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      if (!std::isfinite(cost(i, j))) {
        throw std::invalid_argument("SolveAssignment: cost(" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") is not finite");
      }
    }
  }
  Assignment result;
  result.col_for_row.assign(cost.rows(), -1);
  result.row_for_col.assign(cost.cols(), -1);
  if (cost.rows() == 0 || cost.cols() == 0) return result;

  // Work on a matrix with no more rows than columns, so every row gets a column.
  const bool transposed = cost.rows() > cost.cols();
  const Eigen::MatrixXd c = transposed ? Eigen::MatrixXd(cost.transpose()) : cost;
  const int nr = static_cast<int>(c.rows());
  const int nc = static_cast<int>(c.cols());
  constexpr double kInf = std::numeric_limits<double>::infinity();

  std::vector<double> u(nr, 0.0);  // row potentials
  std::vector<double> v(nc, 0.0);  // column potentials
  std::vector<double> path_cost(nc);
  std::vector<int> path(nc, -1);  // predecessor row of each column on the shortest path tree
  std::vector<int> col4row(nr, -1);
  std::vector<int> row4col(nc, -1);
  std::vector<char> row_seen(nr);
  std::vector<char> col_seen(nc);
  std::vector<int> remaining(nc);

  for (int start_row = 0; start_row < nr; ++start_row) {
    // Dijkstra on reduced costs from start_row until an unassigned column is reached.
    std::fill(path_cost.begin(), path_cost.end(), kInf);
    std::fill(row_seen.begin(), row_seen.end(), 0);
    std::fill(col_seen.begin(), col_seen.end(), 0);
    int num_remaining = nc;
    for (int k = 0; k < nc; ++k) remaining[k] = nc - 1 - k;
    double min_val = 0.0;
    int row = start_row;
    int sink = -1;
    while (sink < 0) {
      row_seen[row] = 1;
      int best = -1;
      double lowest = kInf;
      for (int k = 0; k < num_remaining; ++k) {
        const int j = remaining[k];
        const double reduced = min_val + c(row, j) - u[row] - v[j];
        if (reduced < path_cost[j]) {
          path[j] = row;
          path_cost[j] = reduced;
        }
        // Ties go to a free column: the path ends sooner.
        if (path_cost[j] < lowest || (path_cost[j] == lowest && row4col[j] < 0)) {
          lowest = path_cost[j];
          best = k;
        }
      }
      min_val = lowest;
      const int j = remaining[best];
      col_seen[j] = 1;
      remaining[best] = remaining[--num_remaining];
      if (row4col[j] < 0) {
        sink = j;
      } else {
        row = row4col[j];
      }
    }
    // Update the potentials so reduced costs stay non-negative.
    u[start_row] += min_val;
    for (int i = 0; i < nr; ++i) {
      if (row_seen[i] && i != start_row) u[i] += min_val - path_cost[col4row[i]];
    }
    for (int j = 0; j < nc; ++j) {
      if (col_seen[j]) v[j] -= min_val - path_cost[j];
    }
    // Augment along the path back to start_row.
    int j = sink;
    while (true) {
      const int i = path[j];
      row4col[j] = i;
      std::swap(col4row[i], j);
      if (i == start_row) break;
    }
  }

  for (int i = 0; i < nr; ++i) {
    const int j = col4row[i];
    const int r = transposed ? j : i;
    const int col = transposed ? i : j;
    result.col_for_row[r] = col;
    result.row_for_col[col] = r;
    result.cost += cost(r, col);
  }
  return result;
}

}  // namespace heed::scoring
