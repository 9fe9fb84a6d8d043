// The report's pictures: ground-truth head boxes drawn where the truth puts them (at the view's
// scale), and the legend strip under the view.
#include "heed/view/overlay.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace heed::view {
namespace overlay_test {

const cv::Vec3b kWhite(255, 255, 255);

TEST(OverlayTest, TruthHeadsAreDrawnAtTheViewsScale) {
  cv::Mat view(480, 640, CV_8UC3, cv::Scalar::all(0));
  DrawTruthHeads({{1, cv::Rect2d(100, 50, 30, 40), true}}, 2, &view);
  // The box's corners at (200, 100) and (260, 180) in the twice-scaled view.
  EXPECT_EQ(view.at<cv::Vec3b>(100, 200), kWhite);
  EXPECT_EQ(view.at<cv::Vec3b>(100, 230), kWhite);              // top edge
  EXPECT_EQ(view.at<cv::Vec3b>(140, 200), kWhite);              // left edge
  EXPECT_EQ(view.at<cv::Vec3b>(140, 230), cv::Vec3b(0, 0, 0));  // inside stays clear
  EXPECT_EQ(view.at<cv::Vec3b>(99, 200), cv::Vec3b(0, 0, 0));   // nothing above the box
}

TEST(OverlayTest, EmptyTruthBoxesDrawNothing) {
  cv::Mat view(240, 320, CV_8UC3, cv::Scalar::all(0));
  DrawTruthHeads({{2, cv::Rect2d(), false}, {3, cv::Rect2d(10, 10, 0, 20), false}}, 2, &view);
  EXPECT_EQ(cv::countNonZero(view.reshape(1)), 0);
}

TEST(OverlayTest, LegendIsAStripUnderAnUnchangedView) {
  cv::Mat view(240, 320, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat out = WithLegend(view, true);
  ASSERT_EQ(out.cols, view.cols);
  ASSERT_GT(out.rows, view.rows);
  EXPECT_EQ(cv::norm(out(cv::Rect(0, 0, view.cols, view.rows)), view, cv::NORM_INF), 0.0);
  const cv::Mat strip = out(cv::Rect(0, view.rows, out.cols, out.rows - view.rows));
  cv::Mat grey;
  cv::extractChannel(strip, grey, 1);
  EXPECT_GT(cv::countNonZero(grey), 50);  // keys and words drawn
  // The truth key makes the legend longer on a wide view.
  const cv::Mat wide(100, 1200, CV_8UC3, cv::Scalar::all(0));
  cv::Mat with_truth, without;
  cv::extractChannel(WithLegend(wide, true)(cv::Rect(0, 100, 1200, 18)), with_truth, 0);
  cv::extractChannel(WithLegend(wide, false)(cv::Rect(0, 100, 1200, 18)), without, 0);
  EXPECT_GT(cv::countNonZero(with_truth), cv::countNonZero(without));
}

// A head at the image's right edge: its label is moved left so all of it shows (it starts at
// the head's box otherwise, and runs off the image).
TEST(OverlayTest, LabelsOfHeadsAtTheEdgeStayInsideTheImage) {
  const cv::Mat left(240, 320, CV_8UC3, cv::Scalar::all(0));
  TrackerOutput out;
  HeadReport h;
  h.id = 7;
  h.face_rect_px = cv::Rect(305, 100, 14, 20);
  h.p_LoH_L_mm = Eigen::Vector3d(0, 0, 6500);
  out.heads.push_back(h);
  cv::Mat view = DrawTrackerOverlay(left, out, 1);
  // The label's row band above the box: red ink well left of the box.
  const cv::Mat band = view(cv::Rect(0, 82, 300, 16));
  cv::Mat red;
  cv::inRange(band, cv::Scalar(0, 0, 100), cv::Scalar(120, 120, 255), red);
  EXPECT_GT(cv::countNonZero(red), 30);
  DrawTruthHeads({{2, cv::Rect2d(300, 200, 18, 30), false}}, 1, &view);
  cv::Mat white;
  cv::inRange(view(cv::Rect(0, 220, 320, 20)), cv::Scalar::all(200), cv::Scalar::all(255), white);
  EXPECT_GT(cv::countNonZero(white), 10);  // "P2" drawn, inside the bottom edge
}

}  // namespace overlay_test
}  // namespace heed::view
