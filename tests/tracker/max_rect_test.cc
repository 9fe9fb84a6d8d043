// maxRect(A, r, w, h) and count(A, r) (seed 2.2.2) against brute force on random masks.
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "heed/tracker/channels.h"

namespace heed {
namespace max_rect_test {

int BruteCount(const cv::Mat& m, const cv::Rect& r) {
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x)
      if (x >= 0 && y >= 0 && x < m.cols && y < m.rows && m.at<uchar>(y, x)) ++n;
  return n;
}

MaxRectResult BruteMaxRect(const cv::Mat& m, const cv::Rect& r, int w, int h, cv::Point2d pc) {
  const cv::Rect c = r & cv::Rect(0, 0, m.cols, m.rows);
  w = std::min(w, c.width);
  h = std::min(h, c.height);
  MaxRectResult best;
  best.count = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int y = c.y; y + h <= c.y + c.height; ++y) {
    for (int x = c.x; x + w <= c.x + c.width; ++x) {
      const int n = BruteCount(m, cv::Rect(x, y, w, h));
      const double dx = x + (w - 1) / 2.0 - pc.x, dy = y + (h - 1) / 2.0 - pc.y;
      const double d2 = dx * dx + dy * dy;
      if (n > best.count || (n == best.count && d2 < best_d2)) {
        best = {cv::Rect(x, y, w, h), n};
        best_d2 = d2;
      }
    }
  }
  return best;
}

TEST(MaxRect, MatchesBruteForceOnRandomMasks) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 150; ++trial) {
    const int W = std::uniform_int_distribution<int>(10, 60)(rng);
    const int H = std::uniform_int_distribution<int>(10, 50)(rng);
    const double density = std::uniform_real_distribution<double>(0.02, 0.9)(rng);
    cv::Mat m(H, W, CV_8U);
    std::bernoulli_distribution on(density);
    std::uniform_int_distribution<int> value(1, 255);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) m.at<uchar>(y, x) = on(rng) ? value(rng) : 0;
    // A search rectangle that may stick out of the image.
    std::uniform_int_distribution<int> pos(-8, W), size(1, W + 10);
    const cv::Rect r(pos(rng), std::uniform_int_distribution<int>(-8, H)(rng), size(rng),
                     std::uniform_int_distribution<int>(1, H + 10)(rng));
    const int w = std::uniform_int_distribution<int>(1, 20)(rng);
    const int h = std::uniform_int_distribution<int>(1, 20)(rng);
    const cv::Point2d pc(std::uniform_real_distribution<double>(0, W)(rng),
                         std::uniform_real_distribution<double>(0, H)(rng));
    const auto got = MaxRect(m, r, w, h, pc);
    if ((r & cv::Rect(0, 0, W, H)).empty()) {
      EXPECT_FALSE(got.has_value());
      continue;
    }
    ASSERT_TRUE(got.has_value());
    const MaxRectResult want = BruteMaxRect(m, r, w, h, pc);
    EXPECT_EQ(got->count, want.count) << "trial " << trial;
    EXPECT_EQ(got->rect, want.rect) << "trial " << trial;
    EXPECT_EQ(BruteCount(m, got->rect), got->count);
    EXPECT_EQ(CountInRect(m, r), BruteCount(m, r));
  }
}

TEST(MaxRect, FindsABlockAndBreaksTiesTowardsThePrediction) {
  cv::Mat m(40, 60, CV_8U, cv::Scalar(0));
  m(cv::Rect(30, 10, 8, 6)).setTo(255);
  auto r = MaxRect(m, cv::Rect(0, 0, 60, 40), 8, 6, cv::Point2d(0, 0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->rect, cv::Rect(30, 10, 8, 6));
  EXPECT_EQ(r->count, 48);
  // An all-ones region larger than the rectangle: the position nearest the prediction wins.
  m.setTo(255);
  r = MaxRect(m, cv::Rect(0, 0, 60, 40), 10, 10, cv::Point2d(20.5, 30.5));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->rect, cv::Rect(16, 26, 10, 10));
  // Empty mask: count 0, still the nearest position.
  m.setTo(0);
  r = MaxRect(m, cv::Rect(5, 5, 30, 30), 10, 10, cv::Point2d(19.5, 19.5));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->count, 0);
  EXPECT_EQ(r->rect, cv::Rect(15, 15, 10, 10));
  // The rectangle shrinks to a smaller search region.
  r = MaxRect(m, cv::Rect(5, 5, 4, 3), 10, 10, cv::Point2d(0, 0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->rect, cv::Rect(5, 5, 4, 3));
  EXPECT_FALSE(MaxRect(m, cv::Rect(100, 100, 5, 5), 3, 3, cv::Point2d()).has_value());
  EXPECT_FALSE(MaxRect(m, cv::Rect(0, 0, 5, 5), 0, 3, cv::Point2d()).has_value());
}

}  // namespace max_rect_test
}  // namespace heed
