#include "heed/hardware/options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "heed/hardware/pantilt_limits.h"

namespace heed::hw {

namespace {
template <typename T>
[[noreturn]] void Fail(const char* who, const char* field, const T& value, const char* expected) {
  std::ostringstream os;
  os << who << "." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}
}  // namespace

void StereoCameraOptions::Validate() const {
  constexpr const char* kWho = "StereoCameraOptions";
  if (width_px < 16 || width_px > 4096) Fail(kWho, "width_px", width_px, "16..4096");
  if (height_px < 16 || height_px > 4096) Fail(kWho, "height_px", height_px, "16..4096");
  if (width_px % 2 || height_px % 2)
    Fail(kWho, width_px % 2 ? "width_px" : "height_px", width_px % 2 ? width_px : height_px,
         "an even size (Bayer tiles are 2x2)");
  if (!(framerate_hz > 0) || framerate_hz > 1000)
    Fail(kWho, "framerate_hz", framerate_hz, "a rate in (0, 1000] Hz");
  if (megadcs.exposure < -1) Fail(kWho, "megadcs.exposure", megadcs.exposure, ">= 0, or -1");
  if (megadcs.gain < -1) Fail(kWho, "megadcs.gain", megadcs.gain, ">= 0, or -1");
  if (megadcs.dma_buffers < 2 || megadcs.dma_buffers > 64)
    Fail(kWho, "megadcs.dma_buffers", megadcs.dma_buffers, "2..64");
  if (megadcs.grab_timeout_ms < 1 || megadcs.grab_timeout_ms > 60000)
    Fail(kWho, "megadcs.grab_timeout_ms", megadcs.grab_timeout_ms, "1..60000");
}

void PanTiltOptions::Validate() const {
  constexpr const char* kWho = "PanTiltOptions";
  ValidateLimits(limits, kWho);
  if (pan_sign != 1 && pan_sign != -1) Fail(kWho, "pan_sign", pan_sign, "+1 or -1");
  if (tilt_sign != 1 && tilt_sign != -1) Fail(kWho, "tilt_sign", tilt_sign, "+1 or -1");
  if (timeout_ms < 1 || timeout_ms > 60000) Fail(kWho, "timeout_ms", timeout_ms, "1..60000");
  const TrackerPodSettings& t = trackerpod;
  if (!(t.pan_rad_per_step > 0) || !std::isfinite(t.pan_rad_per_step))
    Fail(kWho, "trackerpod.pan_rad_per_step", t.pan_rad_per_step, "a positive angle");
  if (!(t.tilt_rad_per_step > 0) || !std::isfinite(t.tilt_rad_per_step))
    Fail(kWho, "trackerpod.tilt_rad_per_step", t.tilt_rad_per_step, "a positive angle");
  if (t.pan_range_steps < 1 || t.pan_range_steps > 32767)
    Fail(kWho, "trackerpod.pan_range_steps", t.pan_range_steps, "1..32767");
  if (t.tilt_range_steps < 1 || t.tilt_range_steps > 32767)
    Fail(kWho, "trackerpod.tilt_range_steps", t.tilt_range_steps, "1..32767");
  if (t.step_size < 1 || t.step_size > 5) Fail(kWho, "trackerpod.step_size", t.step_size, "1..5");
  if (ptu46.baud != 9600 && ptu46.baud != 19200 && ptu46.baud != 38400)
    Fail(kWho, "ptu46.baud", ptu46.baud, "9600, 19200 or 38400");
}

}  // namespace heed::hw
