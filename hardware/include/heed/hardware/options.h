#pragma once
// Options of the hardware backends. Plain structs with defaults; Validate() throws
// std::invalid_argument naming the field and the value.

#include <cstdint>
#include <functional>
#include <string>

#include "heed/hardware/stereo_raw.h"
#include "heed/tracker/ports.h"

namespace heed::hw {

/// MEGA-DCS specifics (libdc1394).
struct MegaDcsSettings {
  StereoByteOrder byte_order = StereoByteOrder::kLeftFirst;  ///< verify on a real head
  BayerTile bayer_tile = BayerTile::kGBRG;                   ///< OpenCV's choice; verify
  BayerMethod bayer_method = BayerMethod::kBilinear;
  ColorMode color = ColorMode::kAuto;  ///< kAuto reads the head's colour flag
  int exposure = -1;           ///< raw IIDC EXPOSURE value for both imagers; -1 leaves it as it is
  int gain = -1;               ///< raw IIDC GAIN value for both imagers; -1 leaves it as it is
  int dma_buffers = 4;         ///< capture ring size
  int grab_timeout_ms = 2000;  ///< Grab throws when no frame arrives in this time
  bool drop_stale_frames = true;  ///< deliver the newest frame of the ring, not the oldest
};

struct StereoCameraOptions {
  int width_px = 320;  ///< per image (one eye); megadcs: 320x240 default, larger modes allowed
  int height_px = 240;
  double framerate_hz = 30.0;  ///< the nearest supported rate is used
  /// megadcs: an SVS .ini file, or "" to read the parameters stored in the camera.
  /// uvc, uvc-sbs: an OpenCV stereo calibration file (required; keys in stereo_calibration.h).
  std::string calibration_path;
  MegaDcsSettings megadcs;
  /// Capture timestamps (seconds) for sources without a device clock (uvc, uvc-sbs): called once
  /// per Grab after both images are grabbed. Required for those sources; megadcs uses
  /// libdc1394's frame timestamps and ignores it.
  std::function<double()> clock_s;
  /// false: deliver the raw (unrectified) pairs and need no calibration (what `heed calibrate`
  /// captures); Model() is then a placeholder of the capture size with `rectified` false.
  bool rectify = true;

  void Validate() const;
};

/// What Stop() leaves a PTU-D46's holding current at.
enum class HoldPower { kOff, kLow, kRegular };

/// TrackerPod specifics. The step geometry is NOT published: the defaults assume the SDK sample's
/// units (x within about +-70, y within about +-50) are degrees. Verify on a real unit.
struct TrackerPodSettings {
  uint16_t product_id = 0;                          ///< 0 = any product of vendor 0x0c35
  double pan_rad_per_step = 0.017453292519943295;   ///< UNVERIFIED (1 degree)
  double tilt_rad_per_step = 0.017453292519943295;  ///< UNVERIFIED (1 degree)
  int pan_range_steps = 70;   ///< device range +-steps (SDK sample), UNVERIFIED
  int tilt_range_steps = 50;  ///< UNVERIFIED
  int step_size = 3;          ///< the SDK's pan_tilt_step_size, 1..5
};

/// PTU-D46 specifics (documented ASCII protocol).
struct Ptu46Settings {
  int baud = 9600;
  HoldPower hold_power_on_stop = HoldPower::kOff;  ///< kOff releases the motors (may let a
                                                   ///< top-heavy load sag)
  bool query_device_range = true;                  ///< check the limits against PN/PX/TN/TX at open
};

struct PanTiltOptions {
  PanTiltLimits limits;   ///< never exceeded: targets are clamped and the clamp reported
  int pan_sign = 1;       ///< +1 or -1: maps heed's pan > 0 (turn right) to device steps
  int tilt_sign = 1;      ///< +1 or -1: maps heed's tilt > 0 (turn up) to device steps
  int timeout_ms = 1000;  ///< a command not answered in this time throws
  TrackerPodSettings trackerpod;
  Ptu46Settings ptu46;

  void Validate() const;
};

}  // namespace heed::hw
