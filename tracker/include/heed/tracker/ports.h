#pragma once
// The two ports through which heed meets devices. The simulator (sim/), the hardware backends
// (hardware/) and recorded sessions (io/) implement them; the tracker and the run loop use only
// these interfaces, so the identical tracker runs on simulated, real and replayed devices.

#include <string>

#include "heed/tracker/frame.h"

namespace heed {

/// A source of rectified stereo frames.
class StereoCamera {
 public:
  virtual ~StereoCamera() = default;
  /// Fills `frame` with the next frame (images, timestamp, camera model; `frame->pantilt` is
  /// filled by the run loop from the pan/tilt unit). Returns false at the end of a finite stream.
  /// Throws std::runtime_error with a message naming the device when the device fails.
  virtual bool Grab(StereoFrame* frame) = 0;
  /// The camera model of the frames this source produces.
  virtual CameraModel Model() const = 0;
  /// A short human-readable description ("sim", "megadcs:GUID", "session:DIR").
  virtual std::string Describe() const = 0;
};

/// Range and speed of a pan/tilt unit.
struct PanTiltLimits {
  double pan_min_rad = -1.2;
  double pan_max_rad = 1.2;
  double tilt_min_rad = -0.8;
  double tilt_max_rad = 0.8;
  double max_speed_rad_s = 1.5;  ///< per axis
};

/// What a MoveTo actually commanded after clamping to the limits.
struct MoveResult {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  bool clamped = false;  ///< the request lay outside the limits
};

/// A pan/tilt unit carrying the stereo head.
class PanTiltUnit {
 public:
  virtual ~PanTiltUnit() = default;
  virtual PanTiltLimits Limits() const = 0;
  /// Current angles and whether the unit is moving.
  virtual PanTiltState Read() = 0;
  /// Starts an absolute move; targets outside Limits() are clamped, never exceeded.
  virtual MoveResult MoveTo(double pan_rad, double tilt_rad) = 0;
  /// Stops and releases the motors (safe state). Must not throw.
  virtual void Stop() noexcept = 0;
  virtual std::string Describe() const = 0;
};

}  // namespace heed
