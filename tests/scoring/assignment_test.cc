#include "heed/scoring/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::scoring {
namespace assignment_test {

using ::testing::HasSubstr;

// Minimum over all injective maps of the smaller side into the larger one.
double BruteForceMinCost(const Eigen::MatrixXd& c) {
  const bool t = c.rows() > c.cols();
  const Eigen::MatrixXd m = t ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(m.cols());
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  // Every permutation of the columns; the first rows() entries are the assignment.
  do {
    double sum = 0.0;
    for (int i = 0; i < m.rows(); ++i) sum += m(i, cols[i]);
    best = std::min(best, sum);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

void ExpectValid(const Eigen::MatrixXd& c, const Assignment& a) {
  ASSERT_EQ(a.col_for_row.size(), static_cast<size_t>(c.rows()));
  ASSERT_EQ(a.row_for_col.size(), static_cast<size_t>(c.cols()));
  int pairs = 0;
  double sum = 0.0;
  std::set<int> used;
  for (int i = 0; i < c.rows(); ++i) {
    const int j = a.col_for_row[i];
    if (j < 0) continue;
    ++pairs;
    EXPECT_TRUE(used.insert(j).second) << "column " << j << " used twice";
    EXPECT_EQ(a.row_for_col[j], i);
    sum += c(i, j);
  }
  EXPECT_EQ(pairs, std::min(c.rows(), c.cols()));
  EXPECT_NEAR(a.cost, sum, 1e-9);
}

TEST(AssignmentTest, KnownSquareExample) {
  // Rows 0->1, 1->0, 2->2 cost 1 + 2 + 2 = 5, the unique optimum.
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3, 2, 0, 5, 3, 2, 2;
  const Assignment a = SolveAssignment(c);
  ExpectValid(c, a);
  EXPECT_EQ(a.col_for_row, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(a.cost, 5.0);
}

TEST(AssignmentTest, RectangularBothWays) {
  Eigen::MatrixXd wide(2, 3);
  wide << 5, 1, 9, 1, 2, 9;  // row 0 -> 1, row 1 -> 0: cost 2
  Assignment a = SolveAssignment(wide);
  ExpectValid(wide, a);
  EXPECT_EQ(a.col_for_row, (std::vector<int>{1, 0}));
  EXPECT_EQ(a.row_for_col[2], -1);
  EXPECT_DOUBLE_EQ(a.cost, 2.0);

  const Eigen::MatrixXd tall = wide.transpose();
  a = SolveAssignment(tall);
  ExpectValid(tall, a);
  EXPECT_EQ(a.col_for_row, (std::vector<int>{1, 0, -1}));
  EXPECT_DOUBLE_EQ(a.cost, 2.0);
}

TEST(AssignmentTest, EmptyMatrices) {
  EXPECT_TRUE(SolveAssignment(Eigen::MatrixXd(0, 0)).col_for_row.empty());
  const Assignment a = SolveAssignment(Eigen::MatrixXd(0, 3));
  EXPECT_EQ(a.row_for_col, (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd(2, 0)).col_for_row, (std::vector<int>{-1, -1}));
}

TEST(AssignmentTest, NegativeCostsMaximiseWhenNegated) {
  // Maximising similarity = minimising its negative: picks the diagonal 0.9 + 0.8.
  Eigen::MatrixXd s(2, 2);
  s << 0.9, 0.85, 0.6, 0.8;
  const Assignment a = SolveAssignment(-s);
  EXPECT_EQ(a.col_for_row, (std::vector<int>{0, 1}));
  EXPECT_NEAR(a.cost, -1.7, 1e-12);
}

TEST(AssignmentTest, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(12345);  // seeded: the same matrices every run
  std::uniform_real_distribution<double> real(-10.0, 10.0);
  std::uniform_int_distribution<int> small(0, 3);  // many ties
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 600; ++trial) {
    Eigen::MatrixXd c(size(rng), size(rng));
    for (int i = 0; i < c.rows(); ++i) {
      for (int j = 0; j < c.cols(); ++j) c(i, j) = trial % 2 == 0 ? real(rng) : small(rng);
    }
    const Assignment a = SolveAssignment(c);
    ExpectValid(c, a);
    EXPECT_NEAR(a.cost, BruteForceMinCost(c), 1e-9) << "trial " << trial << "\n" << c;
  }
}

TEST(AssignmentTest, MixedMagnitudesLikeIdentityCosts) {
  // 1e10 marks forbidden pairs, as in the IDF1 cost matrix.
  Eigen::MatrixXd c(3, 3);
  c << 1e10, 3, 1e10, 2, 1e10, 7, 1e10, 1e10, 1;
  const Assignment a = SolveAssignment(c);
  EXPECT_EQ(a.col_for_row, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(a.cost, 6.0);
}

TEST(AssignmentTest, RejectsNonFiniteCosts) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 0) = std::numeric_limits<double>::quiet_NaN();
  try {
    SolveAssignment(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("cost(1, 0) is not finite"));
  }
}

}  // namespace assignment_test
}  // namespace heed::scoring
