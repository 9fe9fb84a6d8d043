#include "heed/hardware/pantilt_limits.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace heed::hw {

namespace {
[[noreturn]] void Fail(const std::string& who, const char* field, double value,
                       const std::string& expected) {
  std::ostringstream os;
  os << who << ".limits." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}
}  // namespace

void ValidateLimits(const PanTiltLimits& l, const std::string& who) {
  if (!std::isfinite(l.pan_min_rad)) Fail(who, "pan_min_rad", l.pan_min_rad, "a finite angle");
  if (!std::isfinite(l.pan_max_rad)) Fail(who, "pan_max_rad", l.pan_max_rad, "a finite angle");
  if (!std::isfinite(l.tilt_min_rad)) Fail(who, "tilt_min_rad", l.tilt_min_rad, "a finite angle");
  if (!std::isfinite(l.tilt_max_rad)) Fail(who, "tilt_max_rad", l.tilt_max_rad, "a finite angle");
  if (!(l.pan_min_rad < l.pan_max_rad))
    Fail(who, "pan_min_rad", l.pan_min_rad, "less than pan_max_rad");
  if (!(l.tilt_min_rad < l.tilt_max_rad))
    Fail(who, "tilt_min_rad", l.tilt_min_rad, "less than tilt_max_rad");
  if (!(l.max_speed_rad_s > 0) || !std::isfinite(l.max_speed_rad_s))
    Fail(who, "max_speed_rad_s", l.max_speed_rad_s, "a positive speed");
}

void CheckLimitsWithin(const PanTiltLimits& l, const PanTiltLimits& d, const std::string& who) {
  std::ostringstream pan, tilt;
  pan << "within the device's pan range [" << d.pan_min_rad << ", " << d.pan_max_rad << "] rad";
  tilt << "within the device's tilt range [" << d.tilt_min_rad << ", " << d.tilt_max_rad << "] rad";
  if (l.pan_min_rad < d.pan_min_rad) Fail(who, "pan_min_rad", l.pan_min_rad, pan.str());
  if (l.pan_max_rad > d.pan_max_rad) Fail(who, "pan_max_rad", l.pan_max_rad, pan.str());
  if (l.tilt_min_rad < d.tilt_min_rad) Fail(who, "tilt_min_rad", l.tilt_min_rad, tilt.str());
  if (l.tilt_max_rad > d.tilt_max_rad) Fail(who, "tilt_max_rad", l.tilt_max_rad, tilt.str());
}

MoveResult ClampToLimits(const PanTiltLimits& l, double pan_rad, double tilt_rad) {
  if (!std::isfinite(pan_rad) || !std::isfinite(tilt_rad)) {
    std::ostringstream os;
    os << "pan/tilt target (" << pan_rad << ", " << tilt_rad << ") rad is not finite";
    throw std::invalid_argument(os.str());
  }
  MoveResult r;
  r.pan_rad = std::clamp(pan_rad, l.pan_min_rad, l.pan_max_rad);
  r.tilt_rad = std::clamp(tilt_rad, l.tilt_min_rad, l.tilt_max_rad);
  r.clamped = r.pan_rad != pan_rad || r.tilt_rad != tilt_rad;
  return r;
}

int AngleToStepsWithin(double angle_rad, double rad_per_step, int sign, double min_rad,
                       double max_rad) {
  const double s = sign >= 0 ? 1.0 : -1.0;
  int steps = static_cast<int>(std::lround(s * angle_rad / rad_per_step));
  auto angle = [&](int n) { return s * n * rad_per_step; };
  // Rounding may step just past a limit: move back inside one step at a time.
  for (int i = 0; i < 4 && angle(steps) > max_rad; ++i) steps -= static_cast<int>(s);
  for (int i = 0; i < 4 && angle(steps) < min_rad; ++i) steps += static_cast<int>(s);
  return steps;
}

}  // namespace heed::hw
