// OpenCV stereo calibration files (YAML or XML), read and, when valid, scaled to half size.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "heed/hardware/stereo_calibration.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const heed::hw::StereoCalibration c = heed::hw::ParseOpenCvStereoCalibration(text, "fuzz.yml");
    heed::hw::ScaleCalibration(c, {c.size_px.width / 2 + 1, c.size_px.height / 2 + 1});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
