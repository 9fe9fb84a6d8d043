#pragma once
// Sensor effects applied to rendered colour images (both cameras alike: the MEGA-DCS shares
// exposure and gain between its imagers, docs/notes.md). All off by default.

#include <cstdint>
#include <random>

#include <opencv2/core.hpp>

#include "heed/tracker/camera_model.h"

namespace heed::sim {

struct SensorConfig {
  /// Relative exposure time (1 = as rendered); multiplies the image.
  double exposure = 1.0;
  /// Analogue gain in dB (0 = none); multiplies the image by 10^(gain_db / 20) and the noise too.
  double gain_db = 0.0;
  /// Gaussian read noise, standard deviation in grey levels (0..255) at 0 dB; 0 = none.
  double noise_sigma = 0.0;
  /// Radial lens distortion (Brown: x_d = x_u (1 + k1 r^2 + k2 r^4), normalised coordinates).
  /// 0 = an ideal rectified image. Ground truth (depth, disparity, ids, boxes) stays in the
  /// ideal model: distortion is a nuisance the tracker must tolerate, not part of the camera.
  double k1 = 0.0;
  double k2 = 0.0;

  bool Active() const {
    return exposure != 1.0 || gain_db != 0.0 || noise_sigma > 0 || k1 != 0 || k2 != 0;
  }
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// Applies the effects in the order distortion, exposure x gain, noise, rounding to 8 bits.
/// Noise comes from `rng` (a seeded generator owned by the caller); two 32-bit draws per call
/// seeds OpenCV's generator for the image, so the result depends only on the generator's state.
/// `image` is CV_8UC3 (any channel order); `camera` gives the principal point and focal length
/// for the distortion.
void ApplySensorEffects(const SensorConfig& config, const CameraModel& camera, std::mt19937* rng,
                        cv::Mat* image);

}  // namespace heed::sim
