#include "heed/sim/sensor.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace heed::sim {

namespace {
[[noreturn]] void FailSensorConfig(const char* field, double value, const char* expected) {
  std::ostringstream os;
  os << "SensorConfig." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}
}  // namespace

void SensorConfig::Validate() const {
  auto_exposure.Validate();
  if (!(exposure > 0 && exposure <= 100))
    FailSensorConfig("exposure", exposure, "0 < exposure <= 100");
  if (!(gain_db >= -20 && gain_db <= 40)) FailSensorConfig("gain_db", gain_db, "-20..40 dB");
  if (!(noise_sigma >= 0 && noise_sigma <= 100))
    FailSensorConfig("noise_sigma", noise_sigma, "0..100 grey levels");
  if (!(std::fabs(k1) <= 1.0)) FailSensorConfig("k1", k1, "|k1| <= 1");
  if (!(std::fabs(k2) <= 1.0)) FailSensorConfig("k2", k2, "|k2| <= 1");
}

void AutoExposureConfig::Validate() const {
  if (!(target_grey > 0 && target_grey < 255))
    FailSensorConfig("auto_exposure.target_grey", target_grey, "0 < target_grey < 255");
  if (!(speed > 0 && speed <= 1)) FailSensorConfig("auto_exposure.speed", speed, "0 < speed <= 1");
  if (!(min_exposure > 0 && min_exposure <= 1))
    FailSensorConfig("auto_exposure.min_exposure", min_exposure, "0 < min_exposure <= 1");
  if (!(max_exposure >= 1 && max_exposure <= 100))
    FailSensorConfig("auto_exposure.max_exposure", max_exposure, "1..100");
  if (!(max_gain_db >= 0 && max_gain_db <= 40))
    FailSensorConfig("auto_exposure.max_gain_db", max_gain_db, "0..40 dB");
}

AutoExposure::AutoExposure(const AutoExposureConfig& config) : config_(config) {
  config_.Validate();
}

SensorConfig AutoExposure::Settings(const SensorConfig& base) const {
  SensorConfig s = base;
  const double exposure = std::clamp(scale_, config_.min_exposure, config_.max_exposure);
  s.exposure = base.exposure * exposure;
  const double gain = std::clamp(20.0 * std::log10(scale_ / exposure), 0.0, config_.max_gain_db);
  s.gain_db = std::clamp(base.gain_db + gain, -20.0, 40.0);
  return s;
}

void AutoExposure::Update(double rendered_mean_grey) {
  const double lo = config_.min_exposure,
               hi = config_.max_exposure * std::pow(10.0, config_.max_gain_db / 20.0);
  const double wanted = std::clamp(config_.target_grey / std::max(1.0, rendered_mean_grey), lo, hi);
  scale_ = std::clamp(scale_ * std::pow(wanted / scale_, config_.speed), lo, hi);
}

void ApplySensorEffects(const SensorConfig& config, const CameraModel& camera, std::mt19937* rng,
                        cv::Mat* image) {
  config.Validate();
  if (image == nullptr || image->type() != CV_8UC3)
    throw std::invalid_argument("ApplySensorEffects: image: expected a CV_8UC3 image");
  if (config.k1 != 0.0 || config.k2 != 0.0) {
    // For every distorted output pixel, find the ideal pixel it shows (fixed-point inversion
    // of the radial model) and sample the rendered image there.
    cv::Mat map_x(image->size(), CV_32F), map_y(image->size(), CV_32F);
    for (int v = 0; v < image->rows; ++v)
      for (int u = 0; u < image->cols; ++u) {
        const double xd = (u - camera.cx_px) / camera.fx_px, yd = (v - camera.cy_px) / camera.fy_px;
        double xu = xd, yu = yd;
        for (int it = 0; it < 8; ++it) {
          const double r2 = xu * xu + yu * yu, k = 1 + config.k1 * r2 + config.k2 * r2 * r2;
          xu = xd / k;
          yu = yd / k;
        }
        map_x.at<float>(v, u) = static_cast<float>(camera.cx_px + camera.fx_px * xu);
        map_y.at<float>(v, u) = static_cast<float>(camera.cy_px + camera.fy_px * yu);
      }
    cv::Mat distorted;
    cv::remap(*image, distorted, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    *image = distorted;
  }
  const double scale = config.exposure * std::pow(10.0, config.gain_db / 20.0);
  const double sigma = config.noise_sigma * std::pow(10.0, config.gain_db / 20.0);
  if (scale == 1.0 && sigma <= 0) return;
  cv::Mat f;
  image->convertTo(f, CV_32FC3, scale);
  if (sigma > 0) {
    if (rng == nullptr)
      throw std::invalid_argument(
          "ApplySensorEffects: rng: a seeded generator is needed for noise");
    const std::uint64_t hi = (*rng)(), lo = (*rng)();
    cv::RNG cv_rng((hi << 32) | lo);
    cv::Mat noise(f.size(), CV_32FC3);
    cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
    f += noise;
  }
  f.convertTo(*image, CV_8UC3);  // rounds and saturates
}

}  // namespace heed::sim
