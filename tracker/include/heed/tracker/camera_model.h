#pragma once
// The camera model shared by the tracker, the simulator and the hardware backends.
//
// Axes (one page, used everywhere in heed):
//   Camera frames (L, R): x right, y down, z forward along the optical axis; millimetres.
//     (The seed, 2.1.3, says "x positive to the left, when facing the camera": facing the camera,
//     the camera's right is on your left, so this is the usual x-right frame.)
//   Pixels: u right, v down, from the top-left pixel's centre at (0, 0).
//   Disparity: d = u_left - u_right >= 0 for points in front of the rig, in pixels; images of it
//     are CV_16S in 1/16 px (the seed's D, SVS and OpenCV StereoBM all use 1/16 px).

#include <Eigen/Core>

namespace heed {

/// Pinhole model of the rectified left camera of a stereo pair with a horizontal baseline.
struct CameraModel {
  int width_px = 320;
  int height_px = 240;
  double fx_px = 577.0;       ///< focal length in pixels along u
  double fy_px = 577.0;       ///< focal length in pixels along v
  double cx_px = 159.5;       ///< principal point u
  double cy_px = 119.5;       ///< principal point v
  double baseline_mm = 90.0;  ///< distance between the left and right optical centres
  bool rectified = true;      ///< the tracker requires rectified images

  /// The assumed MEGA-DCS at 320x240: 12 mm lens (seed 2), 1280x960 imager of 5.2 um pixels
  /// binned x4 (20.8 um effective pixels), so f = 12 / 0.0208 = 577 px; 90 mm baseline. The real
  /// head's calibration replaces these values (hardware/ reads it from the SVS parameters).
  static CameraModel MegaDcs320x240() { return CameraModel{}; }

  /// Throws std::invalid_argument naming the field and value when the model is unusable.
  void Validate() const;

  /// Projects a point in the camera frame (mm, z > 0) to pixel coordinates.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_C_mm) const {
    return {cx_px + fx_px * p_C_mm.x() / p_C_mm.z(), cy_px + fy_px * p_C_mm.y() / p_C_mm.z()};
  }
  /// The point at depth z (mm) seen at pixel (u, v).
  Eigen::Vector3d BackProject(double u_px, double v_px, double depth_mm) const {
    return {(u_px - cx_px) * depth_mm / fx_px, (v_px - cy_px) * depth_mm / fy_px, depth_mm};
  }
  /// Disparity in pixels of a point at depth z (mm): d = f B / z.
  double DisparityPx(double depth_mm) const { return fx_px * baseline_mm / depth_mm; }
  /// Depth in mm of a disparity in pixels: z = f B / d.
  double DepthMm(double disparity_px) const { return fx_px * baseline_mm / disparity_px; }
  /// Image size in pixels of an object of the given metric size at the given depth.
  double PixelsAt(double size_mm, double depth_mm) const { return fx_px * size_mm / depth_mm; }
};

}  // namespace heed
