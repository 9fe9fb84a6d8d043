// Bad frames give a clear std::invalid_argument naming what is wrong; no crash, no fallback.
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace bad_input_test {

using ::testing::HasSubstr;

class BadInput : public ::testing::Test {
 protected:
  BadInput() : tracker_(TrackerParams(), RigGeometry()) {
    testing::Scene scene;
    scene.heads.push_back({});
    good_ = testing::MakeFrame(CameraModel(), scene, 1.0, testing::DepthSource::kStereo);
  }
  std::string Error(const StereoFrame& f) {
    try {
      tracker_.Step(f);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  }
  Tracker tracker_;
  StereoFrame good_;
};

TEST_F(BadInput, Images) {
  StereoFrame f = good_;
  f.left_bgr = cv::Mat();
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.left_bgr: empty image"));
  f = good_;
  cv::cvtColor(good_.left_bgr, f.left_bgr, cv::COLOR_BGR2GRAY);
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.left_bgr: type CV_8UC1, expected CV_8UC3"));
  f = good_;
  f.left_bgr = cv::Mat(120, 160, CV_8UC3, cv::Scalar(0));
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.left_bgr: size 160x120, expected the camera "
                                  "model's 320x240"));
  f = good_;
  f.right_bgr = cv::Mat(240, 300, CV_8UC3, cv::Scalar(0));
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.right_bgr: size 300x240, expected the left "
                                  "image's 320x240"));
  f = good_;
  f.right_bgr = cv::Mat();
  EXPECT_THAT(Error(f), HasSubstr("right_bgr: empty image, and neither disparity_px16 nor "
                                  "depth_mm is given"));
  f = good_;
  f.disparity_px16 = cv::Mat(240, 320, CV_32F, cv::Scalar(0));
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.disparity_px16: type CV_32FC1, expected CV_16SC1"));
  f = good_;
  f.depth_mm = cv::Mat(240, 320, CV_16U, cv::Scalar(0));
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.depth_mm: type CV_16UC1, expected CV_32FC1"));
  f = good_;
  f.depth_mm = cv::Mat(200, 320, CV_32F, cv::Scalar(0));
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.depth_mm: size 320x200"));
  f = good_;
  f.camera.fx_px = 0;
  EXPECT_THAT(Error(f), HasSubstr("CameraModel.fx_px = 0"));
  f = good_;
  f.pantilt.pan_rad = std::nan("");
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.pantilt"));
  // After all these errors the tracker still works and has kept no state.
  const TrackerOutput out = tracker_.Step(good_);
  EXPECT_EQ(out.timestamp_s, 1.0);
}

TEST_F(BadInput, Timestamps) {
  tracker_.Step(good_);
  StereoFrame f = good_;
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.timestamp_s = 1: expected > the previous "
                                  "frame's 1 (timestamps must strictly increase)"));
  f.timestamp_s = 0.5;
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.timestamp_s = 0.5: expected > the previous"));
  f.timestamp_s = std::numeric_limits<double>::infinity();
  EXPECT_THAT(Error(f), HasSubstr("StereoFrame.timestamp_s = inf: expected a finite time"));
  f.timestamp_s = 1.1;
  EXPECT_EQ(Error(f), "no error");
}

TEST_F(BadInput, ImageSizeChangeWithinAStream) {
  tracker_.Step(good_);
  StereoFrame f;
  f.timestamp_s = 2.0;
  f.camera.width_px = 160;
  f.camera.height_px = 120;
  f.camera.cx_px = 79.5;
  f.camera.cy_px = 59.5;
  f.left_bgr = cv::Mat(120, 160, CV_8UC3, cv::Scalar(0));
  f.depth_mm = cv::Mat(120, 160, CV_32F, cv::Scalar(1000));
  EXPECT_THAT(Error(f), HasSubstr("image size changed from 320x240 to 160x120"));
}

}  // namespace bad_input_test
}  // namespace heed
