#pragma once
// The TrackerPod pan/tilt unit over USB (libusb-1.0). The USB byte encoding lives only in
// trackerpod_protocol.h/.cc and is UNVERIFIED against a real device.

#include <memory>
#include <string>

#include "heed/common/signal_safe_stop.h"
#include "heed/hardware/options.h"
#include "heed/tracker/ports.h"

namespace heed::hw {

class TrackerPod final : public PanTiltUnit, public SignalSafeStop {
 public:
  /// Finds the first USB device with vendor 0x0c35 (and options.trackerpod.product_id unless 0),
  /// opens and claims it, sets the step size and reads the position once. Throws
  /// std::invalid_argument for bad options and std::runtime_error when no device is found, access
  /// is denied (the message says how to install hardware/udev/60-heed-trackerpod.rules) or the
  /// device does not answer.
  static std::unique_ptr<TrackerPod> Open(const PanTiltOptions& options);
  /// Stops, releases the motors and the interface; never throws.
  ~TrackerPod() override;
  TrackerPod(const TrackerPod&) = delete;
  TrackerPod& operator=(const TrackerPod&) = delete;

  PanTiltLimits Limits() const override;
  PanTiltState Read() override;
  /// Absolute move to the nearest whole steps inside the limits.
  MoveResult MoveTo(double pan_rad, double tilt_rad) override;
  /// Relative move from the read-back position; the target is clamped like MoveTo's.
  MoveResult MoveBy(double pan_delta_rad, double tilt_delta_rad);
  void SetStepSize(int step_size);  ///< 1..5
  void SetLed(bool on);
  void MotorsOff();
  /// Releases the motors (motors_off); never throws.
  void Stop() noexcept override;
  /// For a crash (heed/loop/stop.h): the same motors_off, as one usbfs control transfer
  /// (ioctl USBDEVFS_CONTROL, at most 200 ms) prepared at Open on a second descriptor of the
  /// device node, /dev/bus/usb/BBB/DDD, opened then; no libusb call, no allocation, no lock.
  /// Does nothing when that node could not be opened. Like the rest of the encoding, whether
  /// motors_off stops a real TrackerPod is UNVERIFIED.
  void StopFromSignalHandler() noexcept override;
  /// "trackerpod (USB bus B device D, 0c35:PPPP)".
  std::string Describe() const override;

 private:
  struct Impl;
  explicit TrackerPod(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed::hw
