#pragma once
// Device strings and factories: what `heed run --camera ... --pantilt ...` and `heed devices`
// call. "sim" is handled by the caller.
//
//   cameras:   megadcs            first IEEE 1394 camera (MEGA-DCS stereo head)
//              megadcs:GUID       that camera (16 hex digits, as `heed devices` prints them)
//              uvc:L,R            two webcams; L and R are indices (0), /dev/videoN paths, or
//                                 video files (replay)
//              uvc-sbs:N          one side-by-side webcam (left half = left image)
//   pan/tilt:  trackerpod         first USB device with vendor id 0x0c35
//              ptu46:PATH         PTU-D46 on a serial port, e.g. ptu46:/dev/ttyUSB0

#include <memory>
#include <string>
#include <vector>

#include "heed/hardware/options.h"
#include "heed/tracker/ports.h"

namespace heed::hw {

/// The accepted forms, for help texts and error messages.
std::string CameraDeviceForms();
std::string PanTiltDeviceForms();

/// A camera device string split into its parts.
struct CameraDevice {
  enum class Kind { kMegaDcs, kUvcPair, kUvcSideBySide };
  Kind kind = Kind::kMegaDcs;
  uint64_t guid = 0;        ///< megadcs: 0 = first camera
  std::string left, right;  ///< uvc: sources; uvc-sbs: `left` only
};
/// Throws std::invalid_argument for an unknown or malformed string, listing the accepted forms.
CameraDevice ParseCameraDevice(const std::string& device);

struct PanTiltDevice {
  enum class Kind { kTrackerPod, kPtu46 };
  Kind kind = Kind::kTrackerPod;
  std::string port;  ///< ptu46: serial port path
};
PanTiltDevice ParsePanTiltDevice(const std::string& device);

/// Opens a stereo camera. Throws std::invalid_argument for a bad string or options, and
/// std::runtime_error naming the device when it cannot be opened.
std::unique_ptr<StereoCamera> OpenStereoCamera(const std::string& device,
                                               const StereoCameraOptions& options);

/// Opens a pan/tilt unit; same error conventions.
std::unique_ptr<PanTiltUnit> OpenPanTilt(const std::string& device, const PanTiltOptions& options);

struct ListDevicesOptions {
  std::string dev_dir = "/dev";  ///< where serial and video device nodes are looked for
  bool ieee1394 = true;          ///< query libdc1394
  bool usb = true;               ///< query libusb
};

/// A printable description of what is connected: IEEE 1394 cameras (GUID, vendor, model), USB
/// devices with vendor 0x0c35, serial ports (ttyUSB*, ttyACM*) and video devices (video*), each
/// with the device string to use; says so plainly when nothing is found. Never throws.
std::string ListDevices(const ListDevicesOptions& options = {});

}  // namespace heed::hw
