// The motion mask M_m (seed 2.1.1), and that the tracker computes it only while the pan/tilt is
// still now and at the previous frame.
#include <gtest/gtest.h>

#include "heed/tracker/channels.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace motion_test {

TEST(Motion, ThresholdIsStrict) {
  cv::Mat a(4, 4, CV_8U, cv::Scalar(100)), b = a.clone(), m;
  b.at<uchar>(0, 0) = 121;  // |diff| 21 > 20
  b.at<uchar>(1, 1) = 120;  // 20: not motion
  b.at<uchar>(2, 2) = 79;   // 21 (darker)
  ComputeMotionMask(b, a, 20, &m);
  EXPECT_EQ(m.at<uchar>(0, 0), 255);
  EXPECT_EQ(m.at<uchar>(1, 1), 0);
  EXPECT_EQ(m.at<uchar>(2, 2), 255);
  EXPECT_EQ(cv::countNonZero(m), 2);
}

TEST(Motion, OnlyWhileThePanTiltIsStill) {
  Tracker tracker{TrackerParams(), RigGeometry()};
  const CameraModel cam;
  testing::Scene scene;
  scene.heads.push_back({});
  PanTiltState still, moving;
  moving.moving = true;
  double t = 0;
  tracker.Step(testing::MakeFrame(cam, scene, t += 0.033, testing::DepthSource::kDepth, still));
  EXPECT_TRUE(tracker.LastDebugImages().motion_mask.empty());  // no previous frame
  scene.heads[0].centre_mm.x() += 40;
  tracker.Step(testing::MakeFrame(cam, scene, t += 0.033, testing::DepthSource::kDepth, still));
  const cv::Mat m = tracker.LastDebugImages().motion_mask;
  ASSERT_FALSE(m.empty());
  EXPECT_GT(cv::countNonZero(m), 200);  // the head's edges moved by 15 px
  // The mask handed out stays valid after the next step.
  const int before = cv::countNonZero(m);
  tracker.Step(testing::MakeFrame(cam, scene, t += 0.033, testing::DepthSource::kDepth, moving));
  EXPECT_TRUE(tracker.LastDebugImages().motion_mask.empty());  // moving now
  EXPECT_EQ(cv::countNonZero(m), before);
  tracker.Step(testing::MakeFrame(cam, scene, t += 0.033, testing::DepthSource::kDepth, still));
  EXPECT_TRUE(tracker.LastDebugImages().motion_mask.empty());  // was moving at the last frame
  tracker.Step(testing::MakeFrame(cam, scene, t += 0.033, testing::DepthSource::kDepth, still));
  ASSERT_FALSE(tracker.LastDebugImages().motion_mask.empty());
  EXPECT_EQ(cv::countNonZero(tracker.LastDebugImages().motion_mask), 0);  // nothing moved
}

}  // namespace motion_test
}  // namespace heed
