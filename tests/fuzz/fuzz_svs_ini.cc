// SVS stereo parameter text (.ini files, and what a MEGA-DCS stores), parsed and turned into a
// stereo calibration.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "heed/hardware/stereo_calibration.h"
#include "heed/hardware/svs_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const heed::hw::SvsParams p = heed::hw::ParseSvsParams(text, "fuzz.ini");
    heed::hw::CalibrationFromSvs(p, "fuzz.ini");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
