#pragma once
// What the tracker consumes each time step (seed 2.1): one stereo frame with the pan/tilt state
// at capture. The simulator, the hardware backends and recorded sessions all produce this type.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "heed/tracker/camera_model.h"

namespace heed {

/// Pan/tilt angles at capture. Zero pan and tilt look along the base's forward axis.
/// Signs: pan > 0 turns the camera to its right (towards +x), tilt > 0 turns it up (towards -y).
/// See heed/tracker/geometry.h for the transforms.
struct PanTiltState {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  bool moving = false;  ///< the seed's panTiltMoving (2.2.2): doubles the search border, no motion
};

/// A head the source already knows to be a face (the simulator's oracle-faces mode). When a frame
/// carries these, the tracker's face detection looks them up instead of running the cascade.
struct KnownFace {
  cv::Rect box_px;  ///< face box in the left image
};

/// One rectified stereo frame.
struct StereoFrame {
  double timestamp_s = 0.0;  ///< capture time; strictly increasing along a stream
  cv::Mat left_bgr;          ///< C(t), CV_8UC3, camera.width_px x camera.height_px
  /// The right image, CV_8UC3 of the left's size. May be empty when disparity_px16 or depth_mm
  /// is given.
  cv::Mat right_bgr;
  /// Optional D(t) supplied by the source (e.g. simulator ground truth or the SVS library):
  /// CV_16S in 1/16 px, values <= 0 are invalid. Used instead of stereo matching.
  cv::Mat disparity_px16;
  /// Optional metric depth of the left image, CV_32F in mm, 0 or NaN invalid. Used instead of
  /// stereo matching when disparity_px16 is empty.
  cv::Mat depth_mm;
  /// Optional faces supplied by the source, used instead of the Haar cascade (oracle mode).
  std::optional<std::vector<KnownFace>> known_faces;
  PanTiltState pantilt;  ///< the pan/tilt at capture
  CameraModel camera;    ///< the left camera (and the baseline)
};

}  // namespace heed
