// Project / BackProject round trips, faceRect / searchRect, filter(D, a, b), calc3DPos
// (seed 2.1.3, 2.2.2) and the disparity <-> depth conversions.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "heed/tracker/channels.h"
#include "heed/tracker/head_state.h"

namespace heed {
namespace calc3d_test {

TEST(Calc3D, ProjectBackProjectRoundTrip) {
  const CameraModel cam;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-2000, 2000), z(300, 10000);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    const Eigen::Vector2d uv = cam.Project(p);
    const Eigen::Vector3d q = cam.BackProject(uv.x(), uv.y(), p.z());
    EXPECT_NEAR((p - q).norm(), 0.0, 1e-9);
  }
  // x right, y down: a point right of and below the axis projects right of and below the centre.
  const Eigen::Vector2d uv = cam.Project({100, 50, 1000});
  EXPECT_GT(uv.x(), cam.cx_px);
  EXPECT_GT(uv.y(), cam.cy_px);
  EXPECT_NEAR(cam.DepthMm(cam.DisparityPx(1234.0)), 1234.0, 1e-9);
}

TEST(Calc3D, FaceAndSearchRects) {
  const CameraModel cam;
  const Eigen::Vector3d T(0, 0, 1000);
  const auto B = FaceRect(cam, T, 140, 168);
  ASSERT_TRUE(B);
  EXPECT_NEAR(B->width, 577 * 140 / 1000.0, 1.0);
  EXPECT_NEAR(B->height, 577 * 168 / 1000.0, 1.0);
  EXPECT_NEAR(B->x + B->width / 2.0, cam.cx_px + 0.5, 1.0);
  const auto S = SearchRect(cam, T, 140, 168, 66);
  ASSERT_TRUE(S);
  EXPECT_NEAR(S->width, 577 * (140 + 132) / 1000.0, 1.0);
  EXPECT_TRUE(S->contains(B->tl()) && S->contains(B->br() - cv::Point(1, 1)));
  EXPECT_FALSE(FaceRect(cam, Eigen::Vector3d(0, 0, -5), 140, 168).has_value());
  EXPECT_TRUE(InsideImage(*B, 320, 240));
  EXPECT_FALSE(InsideImage(cv::Rect(300, 10, 30, 10), 320, 240));
  EXPECT_FALSE(InsideImage(cv::Rect(-1, 10, 30, 10), 320, 240));
}

TEST(Calc3D, MeanPointOfAPlanePatch) {
  const CameraModel cam;
  cv::Mat depth(240, 320, CV_32F, cv::Scalar(0));
  depth(cv::Rect(100, 80, 40, 30)).setTo(1500.0f);
  depth(cv::Rect(140, 80, 40, 30)).setTo(3000.0f);
  // The patch at 1500 mm: mean of the back-projected pixels = back-projection of the centre.
  auto p = Calc3DPos(depth, cam, cv::Rect(100, 80, 40, 30), nullptr, 10);
  ASSERT_TRUE(p);
  const Eigen::Vector3d want = cam.BackProject(119.5, 94.5, 1500);
  EXPECT_NEAR((*p - want).norm(), 0.0, 1e-6);
  // A band keeps the near patch only.
  p = Calc3DPosInBand(depth, cam, cv::Rect(90, 70, 120, 60), 1300, 1570, 10);
  ASSERT_TRUE(p);
  EXPECT_NEAR((*p - want).norm(), 0.0, 1e-6);
  // The same with an explicit mask.
  cv::Mat mask(240, 320, CV_8U, cv::Scalar(0));
  mask(cv::Rect(140, 80, 40, 30)).setTo(1);
  p = Calc3DPos(depth, cam, cv::Rect(0, 0, 320, 240), &mask, 10);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->z(), 3000.0, 1e-6);
  EXPECT_NEAR(p->x(), (159.5 - cam.cx_px) * 3000 / cam.fx_px, 1e-6);
  // Fewer valid pixels than required, or none: failure.
  EXPECT_FALSE(Calc3DPos(depth, cam, cv::Rect(98, 78, 3, 3), nullptr, 5).has_value());
  EXPECT_FALSE(Calc3DPos(depth, cam, cv::Rect(0, 0, 50, 50), nullptr, 1).has_value());
  EXPECT_FALSE(Calc3DPos(depth, cam, cv::Rect(400, 0, 50, 50), nullptr, 1).has_value());
  // Mixed depths: the mean.
  p = Calc3DPos(depth, cam, cv::Rect(130, 80, 20, 1), nullptr, 1);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->z(), 2250.0, 1e-6);
}

TEST(Calc3D, FilterDepthIsInclusiveAndSkipsInvalid) {
  cv::Mat depth(2, 4, CV_32F);
  depth.at<float>(0, 0) = 0.0f;
  depth.at<float>(0, 1) = 1000.0f;
  depth.at<float>(0, 2) = 1300.0f;
  depth.at<float>(0, 3) = 1300.5f;
  depth.row(1).setTo(700.0f);
  const cv::Mat f = FilterDepth(depth, cv::Rect(0, 0, 4, 2), -100, 1300);
  EXPECT_EQ(f.at<uchar>(0, 0), 0);  // invalid, although -100 <= 0
  EXPECT_EQ(f.at<uchar>(0, 1), 255);
  EXPECT_EQ(f.at<uchar>(0, 2), 255);  // inclusive
  EXPECT_EQ(f.at<uchar>(0, 3), 0);
  EXPECT_EQ(cv::countNonZero(f.row(1)), 4);
  const cv::Mat roi = FilterDepth(depth, cv::Rect(2, 0, 5, 5), 1000, 2000);  // clipped
  EXPECT_EQ(roi.size(), cv::Size(2, 2));
}

TEST(Calc3D, DisparityDepthConversions) {
  const CameraModel cam;
  cv::Mat d(1, 4, CV_16S);
  d.at<short>(0, 0) = 0;
  d.at<short>(0, 1) = -16;
  d.at<short>(0, 2) = 16 * 52;
  d.at<short>(0, 3) = 100;
  cv::Mat z;
  DepthFromDisparity(d, cam, &z);
  EXPECT_EQ(z.at<float>(0, 0), 0.0f);
  EXPECT_EQ(z.at<float>(0, 1), 0.0f);
  EXPECT_NEAR(z.at<float>(0, 2), 577.0 * 90 / 52, 1e-2);
  EXPECT_NEAR(z.at<float>(0, 3), 577.0 * 90 * 16 / 100, 1e-1);
  cv::Mat back;
  DisparityFromDepth(z, cam, &back);
  EXPECT_EQ(back.at<short>(0, 0), 0);
  EXPECT_EQ(back.at<short>(0, 2), 16 * 52);
  EXPECT_EQ(back.at<short>(0, 3), 100);
  cv::Mat bad(1, 3, CV_32F), clean;
  bad.at<float>(0, 0) = std::nanf("");
  bad.at<float>(0, 1) = -5;
  bad.at<float>(0, 2) = 900;
  SanitizeDepth(bad, &clean);
  EXPECT_EQ(clean.at<float>(0, 0), 0.0f);
  EXPECT_EQ(clean.at<float>(0, 1), 0.0f);
  EXPECT_EQ(clean.at<float>(0, 2), 900.0f);
}

}  // namespace calc3d_test
}  // namespace heed
