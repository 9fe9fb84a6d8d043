// The OpenCV VideoCapture stereo source, fed with video files written here (the same code path
// as webcams from the first frame on; device opening itself needs a camera).
#include "heed/hardware/uvc_stereo_camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/videoio.hpp>

#include "heed/hardware/devices.h"

namespace heed::hw {
namespace uvc_stereo_camera_test {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr int kFrames = 4;

class UvcStereoTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("heed_hw_uvc_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    // Calibrated at 640x480; the videos are 320x240, so the model is scaled by 1/2.
    calibration_ = (dir_ / "stereo.yml").string();
    cv::FileStorage fs(calibration_, cv::FileStorage::WRITE);
    const cv::Matx33d K(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
    fs << "image_width" << 640 << "image_height" << 480 << "M1" << cv::Mat(K) << "D1"
       << cv::Mat::zeros(1, 5, CV_64F) << "M2" << cv::Mat(K) << "D2" << cv::Mat::zeros(1, 5, CV_64F)
       << "R" << cv::Mat(cv::Matx33d::eye()) << "T" << cv::Mat(cv::Vec3d(-60, 0, 0));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Frame i of the left stream is grey 40 + 20 i, of the right stream 200 - 20 i.
  static uint8_t LeftValue(int i) { return static_cast<uint8_t>(40 + 20 * i); }
  static uint8_t RightValue(int i) { return static_cast<uint8_t>(200 - 20 * i); }

  std::string Write(const std::string& name, int width, bool side_by_side, bool right) {
    const std::string path = (dir_ / name).string();
    cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10,
                      cv::Size(width, 240));
    EXPECT_TRUE(w.isOpened()) << path;
    for (int i = 0; i < kFrames; ++i) {
      cv::Mat f(240, width, CV_8UC3);
      if (side_by_side) {
        f(cv::Rect(0, 0, width / 2, 240)).setTo(cv::Scalar::all(LeftValue(i)));
        f(cv::Rect(width / 2, 0, width / 2, 240)).setTo(cv::Scalar::all(RightValue(i)));
      } else {
        f.setTo(cv::Scalar::all(right ? RightValue(i) : LeftValue(i)));
      }
      w.write(f);
    }
    return path;
  }

  StereoCameraOptions Options() {
    StereoCameraOptions o;
    o.calibration_path = calibration_;
    o.clock_s = [this] { return 100.0 + 0.25 * ticks_++; };
    return o;
  }

  static void ExpectFrames(StereoCamera* cam) {
    StereoFrame f;
    for (int i = 0; i < kFrames; ++i) {
      ASSERT_TRUE(cam->Grab(&f)) << i;
      ASSERT_EQ(f.left_bgr.size(), cv::Size(320, 240));
      ASSERT_EQ(f.right_bgr.type(), CV_8UC3);
      EXPECT_DOUBLE_EQ(f.timestamp_s, 100.0 + 0.25 * i);  // from the injected clock
      // Identity rectification: the centre keeps each stream's value.
      EXPECT_NEAR(f.left_bgr.at<cv::Vec3b>(120, 160)[1], LeftValue(i), 3) << i;
      EXPECT_NEAR(f.right_bgr.at<cv::Vec3b>(120, 160)[1], RightValue(i), 3) << i;
      EXPECT_DOUBLE_EQ(f.camera.fx_px, 300.0);
      EXPECT_TRUE(f.disparity_px16.empty());
    }
    EXPECT_FALSE(cam->Grab(&f));  // end of the recording
  }

  std::filesystem::path dir_;
  std::string calibration_;
  int ticks_ = 0;
};

TEST_F(UvcStereoTest, PairOfSourcesGivesRectifiedTimestampedFrames) {
  const std::string l = Write("left.mkv", 320, false, false);
  const std::string r = Write("right.mkv", 320, false, true);
  auto cam = OpenStereoCamera("uvc:" + l + "," + r, Options());
  EXPECT_EQ(cam->Describe(), "uvc:" + l + "," + r);
  const CameraModel m = cam->Model();
  EXPECT_EQ(m.width_px, 320);
  EXPECT_DOUBLE_EQ(m.fx_px, 300.0);
  EXPECT_NEAR(m.baseline_mm, 60.0, 1e-9);
  ExpectFrames(cam.get());
}

TEST_F(UvcStereoTest, SideBySideSourceIsSplitInHalves) {
  const std::string s = Write("sbs.mkv", 640, true, false);
  auto cam = OpenStereoCamera("uvc-sbs:" + s, Options());
  EXPECT_EQ(cam->Model().width_px, 320);
  ExpectFrames(cam.get());
}

TEST_F(UvcStereoTest, TimestampsStayStrictlyIncreasingWithAStuckClock) {
  const std::string l = Write("left.mkv", 320, false, false);
  const std::string r = Write("right.mkv", 320, false, true);
  StereoCameraOptions o = Options();
  o.clock_s = [] { return 5.0; };
  auto cam = OpenStereoCamera("uvc:" + l + "," + r, o);
  StereoFrame a, b;
  ASSERT_TRUE(cam->Grab(&a));
  ASSERT_TRUE(cam->Grab(&b));
  EXPECT_DOUBLE_EQ(a.timestamp_s, 5.0);
  EXPECT_GT(b.timestamp_s, a.timestamp_s);
}

TEST_F(UvcStereoTest, ClearErrors) {
  const std::string l = Write("left.mkv", 320, false, false);
  StereoCameraOptions o = Options();
  o.clock_s = nullptr;
  EXPECT_THAT([&] { OpenStereoCamera("uvc:" + l + "," + l + "x", o); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("StereoCameraOptions.clock_s is empty")));
  o = Options();
  o.calibration_path.clear();
  EXPECT_THAT([&] { OpenStereoCamera("uvc-sbs:" + l, o); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("StereoCameraOptions.calibration_path is empty: uvc-sbs:")));
  const std::string missing = (dir_ / "none.mkv").string();
  EXPECT_THAT(
      [&] { OpenStereoCamera("uvc:" + l + "," + missing, Options()); },
      testing::ThrowsMessage<std::runtime_error>(AllOf(
          HasSubstr("cannot open video source '" + missing + "'"), HasSubstr("no such file"))));
  EXPECT_THAT([&] { OpenStereoCamera("uvc:97,98", Options()); },
              testing::ThrowsMessage<std::runtime_error>(
                  HasSubstr("uvc:97,98: cannot open video source '97' (no such camera")));
}

}  // namespace uvc_stereo_camera_test
}  // namespace heed::hw
