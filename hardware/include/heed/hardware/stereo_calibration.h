#pragma once
// Stereo calibration in OpenCV's terms, read from an SVS parameter text or an OpenCV
// cv::FileStorage file, and the rectifier that turns raw pairs into the rectified pairs and the
// heed::CameraModel the tracker needs.
//
// OpenCV stereo calibration file (YAML or XML, cv::FileStorage), keys:
//   image_width, image_height   int, size the calibration refers to (or image_size: [w, h])
//   M1, D1, M2, D2              left/right camera matrix (3x3) and distortion (1x4, 1x5, 1x8...)
//                               (K1, K2 are accepted as aliases of M1, M2)
//   R, T                        rotation (3x3) and translation (3x1, in MILLIMETRES) of the right
//                               camera from the left, as cv::stereoCalibrate returns them
//   R1, R2, P1, P2              optional stereoRectify outputs; when all four are present they are
//                               used as they are, else they are computed with cv::stereoRectify
//                               (CALIB_ZERO_DISPARITY, alpha 0). T may then be omitted.

#include <string>

#include <opencv2/core.hpp>

#include "heed/hardware/svs_params.h"
#include "heed/tracker/camera_model.h"

namespace heed::hw {

struct StereoCalibration {
  cv::Size size_px;  ///< image size the values refer to
  cv::Matx33d K1 = cv::Matx33d::eye(), K2 = cv::Matx33d::eye();
  cv::Mat D1, D2;  ///< distortion, CV_64F 1xN (OpenCV order k1 k2 p1 p2 [k3 ...])
  cv::Matx33d R1 = cv::Matx33d::eye(), R2 = cv::Matx33d::eye();      ///< rectifying rotations
  cv::Matx34d P1 = cv::Matx34d::zeros(), P2 = cv::Matx34d::zeros();  ///< rectified projections
  std::string source;  ///< where it came from, for messages

  /// Baseline in mm from P2 (P2(0,3) = -f B). Throws std::invalid_argument when not positive.
  double BaselineMm() const;
  /// Throws std::invalid_argument naming the source and field when unusable.
  void Validate() const;
};

/// From SVS parameters: K from f fy Cx Cy (alpha skew), D = (kappa1 kappa2 tau1 tau2 kappa3),
/// R1/R2 = rect, P1/P2 = proj. When the right proj carries no translation (P2(0,3) = 0) it is
/// filled from [external] |T|.
StereoCalibration CalibrationFromSvs(const SvsParams& params, const std::string& source);

/// Reads an OpenCV stereo calibration file (keys above). Throws std::invalid_argument naming the
/// file, the line and the missing or malformed key. The file is read with yaml-cpp (YAML) or
/// tinyxml2 (XML, when it starts with '<'), never with cv::FileStorage, whose parser crashes or
/// hangs on some damaged files; matrices are at most 16x16 of finite numbers, files at most 1 MB.
StereoCalibration LoadOpenCvStereoCalibration(const std::string& path);

/// The same from the text of such a file; `path` names it in messages.
StereoCalibration ParseOpenCvStereoCalibration(const std::string& text, const std::string& path);

/// The calibration for images of `target` size (decimated or binned capture of the calibrated
/// imager): focal lengths scale by the size ratio, principal points as (c + 0.5) s - 0.5 (pixel
/// centres at integers). Distortion and rotations are unchanged.
StereoCalibration ScaleCalibration(const StereoCalibration& calibration, cv::Size target);

/// Rectifies raw pairs with cv::initUndistortRectifyMap. Both images are mapped into ONE
/// projection (the left's P1: f, fy, cx, cy), so disparity is d = u_left - u_right = f B / z as
/// heed::CameraModel assumes, even when the file's P2 has another principal point.
class StereoRectifier final {
 public:
  /// `calibration` is scaled to `capture_size` first.
  StereoRectifier(const StereoCalibration& calibration, cv::Size capture_size);
  StereoRectifier(const StereoRectifier&) = default;
  StereoRectifier& operator=(const StereoRectifier&) = default;

  /// Rectifies a raw pair (any type remap accepts, typically CV_8UC3) of the capture size.
  void Rectify(const cv::Mat& left_raw, const cv::Mat& right_raw, cv::Mat* left,
               cv::Mat* right) const;
  /// The rectified left camera and the baseline.
  const CameraModel& Model() const { return model_; }
  const StereoCalibration& Calibration() const { return scaled_; }

 private:
  StereoCalibration scaled_;
  CameraModel model_;
  cv::Mat map1_left_, map2_left_, map1_right_, map2_right_;
};

}  // namespace heed::hw
