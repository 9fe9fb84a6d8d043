// The disparity channel (seed 2.1.3): StereoBM with 48 disparities and a moving x offset.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "heed/tracker/channels.h"
#include "heed/tracker/stereo_matcher.h"
#include "synthetic_scene.h"

namespace heed {
namespace {

struct Pair {
  cv::Mat left, right;
  testing::RenderedFrame r;
};

Pair MakePair(double head_z_mm, double background_z_mm) {
  testing::Scene scene;
  scene.background_z_mm = background_z_mm;
  scene.heads.push_back({});
  scene.heads[0].centre_mm = Eigen::Vector3d(0, 0, head_z_mm);
  Pair p;
  p.r = testing::Render(CameraModel(), scene);
  cv::cvtColor(p.r.left_bgr, p.left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(p.r.right_bgr, p.right, cv::COLOR_BGR2GRAY);
  return p;
}

// Fraction of pixels in rect whose matched disparity is within 1 px of the truth.
double Correct(const cv::Mat& d, const cv::Mat& truth, const cv::Rect& rect) {
  int ok = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y)
    for (int x = rect.x; x < rect.x + rect.width; ++x)
      if (d.at<short>(y, x) > 0 && std::abs(d.at<short>(y, x) - truth.at<short>(y, x)) <= 16) ++ok;
  return static_cast<double>(ok) / rect.area();
}

TEST(Stereo, MatchesTheRenderedDisparities) {
  const Pair p = MakePair(1500, 3500);  // head 34.6 px, background 14.8 px
  StereoMatcher m{StereoMatcherConfig{}};
  EXPECT_EQ(m.disparities(), 48);
  cv::Mat d;
  m.Compute(p.left, p.right, 0, &d);
  ASSERT_EQ(d.type(), CV_16S);
  EXPECT_GT(Correct(d, p.r.disparity_px16, cv::Rect(145, 105, 30, 30)), 0.9);  // head
  EXPECT_GT(Correct(d, p.r.disparity_px16, cv::Rect(230, 20, 60, 60)), 0.8);   // background
  // Padding: the left columns get results too (but not u < offset).
  EXPECT_GT(Correct(d, p.r.disparity_px16, cv::Rect(16, 20, 30, 60)), 0.8);
  StereoMatcherConfig no_pad;
  no_pad.pad_left = false;
  StereoMatcher m2{no_pad};
  cv::Mat d2;
  m2.Compute(p.left, p.right, 0, &d2);
  EXPECT_EQ(cv::countNonZero(d2(cv::Rect(0, 0, 40, 240))), 0);
  // Depth from the matched disparity: within 3 % on the head.
  cv::Mat z;
  DepthFromDisparity(d, CameraModel(), &z);
  EXPECT_NEAR(cv::mean(z(cv::Rect(150, 110, 20, 20)))[0], 1500, 45);
}

TEST(Stereo, TheOffsetMovesTheHoropter) {
  const Pair p = MakePair(700, 3000);  // head 74.2 px, background 17.3 px
  StereoMatcher m{StereoMatcherConfig{}};
  cv::Mat d0, d40;
  m.Compute(p.left, p.right, 0, &d0);
  m.Compute(p.left, p.right, 40, &d40);  // [40, 88)
  const cv::Rect head(140, 100, 40, 40);
  EXPECT_LT(Correct(d0, p.r.disparity_px16, head), 0.1);   // outside [0, 48)
  EXPECT_GT(Correct(d40, p.r.disparity_px16, head), 0.9);  // inside [40, 88)
  // With the offset at 40 the background (17 px) is out of range: invalid (0), never a positive
  // StereoBM marker of (offset - 1) * 16.
  const cv::Rect bg(250, 10, 50, 50);
  EXPECT_LT(Correct(d40, p.r.disparity_px16, bg), 0.05);
  double mn, mx;
  cv::minMaxLoc(d40, &mn, &mx);
  EXPECT_GE(mn, 0);
  for (int y = 0; y < d40.rows; ++y)
    for (int x = 0; x < d40.cols; ++x) {
      const short v = d40.at<short>(y, x);
      ASSERT_TRUE(v == 0 || v >= 40 * 16) << v;
    }
}

}  // namespace
}  // namespace heed
