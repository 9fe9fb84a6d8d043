#pragma once
// Limit handling shared by the pan/tilt backends: validation, clamping, and the conversion of
// angles to whole motor steps that never lands outside the limits.

#include <string>

#include "heed/tracker/ports.h"

namespace heed::hw {

/// Throws std::invalid_argument "WHO.limits.FIELD = VALUE: expected ..." when the limits are not
/// finite, min >= max, or the speed is not positive.
void ValidateLimits(const PanTiltLimits& limits, const std::string& who);

/// Throws std::invalid_argument when `limits` reach outside `device` (the device's own range;
/// only its angle fields are used).
void CheckLimitsWithin(const PanTiltLimits& limits, const PanTiltLimits& device,
                       const std::string& who);

/// Clamps a target to the limits; `clamped` says whether it had to. Throws std::invalid_argument
/// for a NaN or infinite target.
MoveResult ClampToLimits(const PanTiltLimits& limits, double pan_rad, double tilt_rad);

/// The whole number of steps nearest to `angle_rad` (angle = sign * steps * rad_per_step) whose
/// angle lies inside [min_rad, max_rad]; the caller clamps the angle first.
int AngleToStepsWithin(double angle_rad, double rad_per_step, int sign, double min_rad,
                       double max_rad);

}  // namespace heed::hw
