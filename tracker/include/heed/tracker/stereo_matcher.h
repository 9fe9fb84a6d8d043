#pragma once
// The disparity channel D (seed 2.1.3): a block matcher (OpenCV StereoBM) with an 11x11 window
// and 48 disparities whose x offset (the horopter, StereoBM's minDisparity) the tracker moves to
// keep its target inside. Replaces the SVS library's matcher.
//
// Output convention (camera_model.h): CV_16S in 1/16 px, invalid pixels 0 (StereoBM's own
// "minDisparity - 1" marker is positive when the offset is > 1, so it is rewritten).
//
// Left border: StereoBM leaves offset + disparities + window/2 columns at the left without a
// result. With `pad_left`, both images are padded on the left (replicated border) by
// disparities + window/2 columns before matching, so every column u >= offset gets a result;
// columns u < offset cannot have one (their match would lie left of the right image).

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace heed {

struct StereoMatcherConfig {
  int window_px = 11;          ///< side of the matched window (odd, 5..255)
  int disparities = 48;        ///< searched disparities (px); rounded up to a multiple of 16
  int texture_threshold = 10;  ///< StereoBM textureThreshold
  int uniqueness_ratio = 5;    ///< StereoBM uniquenessRatio (percent)
  bool pad_left = true;
};

class StereoMatcher final {
 public:
  explicit StereoMatcher(const StereoMatcherConfig& config);
  /// Matches rectified CV_8U grey images of equal size with the search range
  /// [offset_px, offset_px + disparities). Writes CV_16S, 1/16 px, 0 invalid.
  void Compute(const cv::Mat& left_grey, const cv::Mat& right_grey, int offset_px,
               cv::Mat* disparity_px16);
  const StereoMatcherConfig& config() const { return config_; }
  /// The disparities actually searched (config.disparities rounded up to a multiple of 16).
  int disparities() const { return disparities_; }

 private:
  StereoMatcherConfig config_;
  int disparities_ = 48;
  cv::Ptr<cv::StereoBM> bm_;
  cv::Mat left_pad_, right_pad_, raw_;
};

}  // namespace heed
