#include "heed/hardware/devices.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <libusb.h>

#include "heed/hardware/megadcs_camera.h"
#include "heed/hardware/ptu46.h"
#include "heed/hardware/trackerpod.h"
#include "heed/hardware/trackerpod_protocol.h"
#include "heed/hardware/uvc_stereo_camera.h"

namespace heed::hw {

namespace {

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

[[noreturn]] void UnknownCamera(const std::string& device, const std::string& why) {
  throw std::invalid_argument("camera device '" + device + "' " + why + "; accepted forms:\n" +
                              CameraDeviceForms());
}

[[noreturn]] void UnknownPanTilt(const std::string& device, const std::string& why) {
  throw std::invalid_argument("pan/tilt device '" + device + "' " + why + "; accepted forms:\n" +
                              PanTiltDeviceForms());
}

std::string ReadFirstLine(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

std::string CameraDeviceForms() {
  return "  megadcs            the first IEEE 1394 camera (MEGA-DCS stereo head)\n"
         "  megadcs:GUID       the camera with that GUID (16 hex digits, see `heed devices`)\n"
         "  uvc:LEFT,RIGHT     two webcams: indices (uvc:0,1), /dev/video paths or video files\n"
         "  uvc-sbs:N          one side-by-side webcam (index, /dev/video path or video file)\n"
         "  session:DIR        a recorded session folder (heed live)\n"
         "  sim                the simulated head (heed run, heed record --scenario)";
}

std::string PanTiltDeviceForms() {
  return "  trackerpod         the first USB device with vendor id 0x0c35 (TrackerPod)\n"
         "  ptu46:PATH         a PTU-D46 on a serial port, e.g. ptu46:/dev/ttyUSB0\n"
         "  sim                a simulated unit\n"
         "  none               no pan/tilt: a fixed camera (heed live, heed record --camera)";
}

CameraDevice ParseCameraDevice(const std::string& device) {
  CameraDevice d;
  if (device == "megadcs") {
    d.kind = CameraDevice::Kind::kMegaDcs;
    return d;
  }
  if (StartsWith(device, "megadcs:")) {
    std::string hex = device.substr(8);
    if (StartsWith(hex, "0x") || StartsWith(hex, "0X")) hex = hex.substr(2);
    if (hex.empty() || hex.size() > 16 ||
        hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
      UnknownCamera(device, "has a GUID that is not 1 to 16 hex digits");
    d.kind = CameraDevice::Kind::kMegaDcs;
    d.guid = std::stoull(hex, nullptr, 16);
    if (d.guid == 0) UnknownCamera(device, "has GUID 0");
    return d;
  }
  if (StartsWith(device, "uvc:")) {
    const std::string rest = device.substr(4);
    const size_t comma = rest.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == rest.size() ||
        rest.find(',', comma + 1) != std::string::npos)
      UnknownCamera(device, "needs exactly two sources, LEFT,RIGHT");
    d.kind = CameraDevice::Kind::kUvcPair;
    d.left = rest.substr(0, comma);
    d.right = rest.substr(comma + 1);
    if (d.left == d.right) UnknownCamera(device, "names the same source twice");
    return d;
  }
  if (StartsWith(device, "uvc-sbs:")) {
    d.kind = CameraDevice::Kind::kUvcSideBySide;
    d.left = device.substr(8);
    if (d.left.empty() || d.left.find(',') != std::string::npos)
      UnknownCamera(device, "needs one source");
    return d;
  }
  if (device == "sim") UnknownCamera(device, "is the simulator, which the caller opens");
  UnknownCamera(device, "is not known");
}

PanTiltDevice ParsePanTiltDevice(const std::string& device) {
  PanTiltDevice d;
  if (device == "trackerpod") {
    d.kind = PanTiltDevice::Kind::kTrackerPod;
    return d;
  }
  if (StartsWith(device, "ptu46:")) {
    d.kind = PanTiltDevice::Kind::kPtu46;
    d.port = device.substr(6);
    if (d.port.empty()) UnknownPanTilt(device, "needs a serial port path");
    return d;
  }
  if (device == "sim") UnknownPanTilt(device, "is the simulator, which the caller opens");
  UnknownPanTilt(device, "is not known");
}

std::unique_ptr<StereoCamera> OpenStereoCamera(const std::string& device,
                                               const StereoCameraOptions& options) {
  const CameraDevice d = ParseCameraDevice(device);
  switch (d.kind) {
    case CameraDevice::Kind::kMegaDcs:
      return MegaDcsCamera::Open(d.guid, options);
    case CameraDevice::Kind::kUvcPair:
      return UvcStereoCamera::OpenPair(d.left, d.right, options);
    case CameraDevice::Kind::kUvcSideBySide:
      return UvcStereoCamera::OpenSideBySide(d.left, options);
  }
  UnknownCamera(device, "is not known");
}

std::unique_ptr<PanTiltUnit> OpenPanTilt(const std::string& device, const PanTiltOptions& options) {
  const PanTiltDevice d = ParsePanTiltDevice(device);
  switch (d.kind) {
    case PanTiltDevice::Kind::kTrackerPod:
      return TrackerPod::Open(options);
    case PanTiltDevice::Kind::kPtu46:
      return Ptu46::Open(d.port, options);
  }
  UnknownPanTilt(device, "is not known");
}

std::string ListDevices(const ListDevicesOptions& options) {
  std::ostringstream os;
  int found = 0;

  // IEEE 1394 cameras.
  os << "IEEE 1394 cameras (libdc1394) -> --camera megadcs:GUID\n";
  if (options.ieee1394) {
    try {
      const std::vector<Dc1394CameraInfo> cams = EnumerateDc1394Cameras();
      for (const Dc1394CameraInfo& c : cams)
        os << "  " << MegaDcsDeviceString(c.guid) << "  vendor '" << c.vendor << "', model '"
           << c.model << "'\n";
      if (cams.empty()) os << "  none found\n";
      found += static_cast<int>(cams.size());
    } catch (const std::exception& e) {
      os << "  none found (" << e.what() << ")\n";
    }
  } else {
    os << "  not queried\n";
  }

  // USB pan/tilt (TrackerPod).
  os << "USB devices of vendor 0x0c35 (Eagletron TrackerPod) -> --pantilt trackerpod\n";
  if (options.usb) {
    libusb_context* ctx = nullptr;
    if (libusb_init(&ctx) != 0) {
      os << "  none found (libusb cannot start)\n";
    } else {
      libusb_device** list = nullptr;
      const ssize_t n = libusb_get_device_list(ctx, &list);
      int pods = 0;
      for (ssize_t i = 0; i < n; ++i) {
        libusb_device_descriptor d{};
        if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != trackerpod::kVendorId)
          continue;
        char line[128];
        std::snprintf(line, sizeof line, "  bus %d device %d  %04x:%04x",
                      libusb_get_bus_number(list[i]), libusb_get_device_address(list[i]),
                      d.idVendor, d.idProduct);
        os << line;
        libusb_device_handle* h = nullptr;
        const int r = libusb_open(list[i], &h);
        if (r == 0) {
          os << "  (accessible)\n";
          libusb_close(h);
        } else if (r == LIBUSB_ERROR_ACCESS) {
          os << "  (permission denied: install hardware/udev/60-heed-trackerpod.rules)\n";
        } else {
          os << "  (cannot open: " << libusb_error_name(r) << ")\n";
        }
        ++pods;
      }
      if (n >= 0) libusb_free_device_list(list, 1);
      libusb_exit(ctx);
      if (pods == 0) os << "  none found\n";
      found += pods;
    }
  } else {
    os << "  not queried\n";
  }

  // Serial ports and video devices, in name order.
  std::set<std::string> serial, video;
  try {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(options.dev_dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (StartsWith(name, "ttyUSB") || StartsWith(name, "ttyACM")) serial.insert(name);
      if (StartsWith(name, "video")) video.insert(name);
    }
  } catch (const std::exception&) {
    // An unreadable directory lists as empty.
  }
  const std::filesystem::path dev(options.dev_dir);
  os << "Serial ports -> --pantilt ptu46:PATH\n";
  for (const std::string& s : serial) os << "  " << (dev / s).string() << "\n";
  if (serial.empty()) os << "  none found\n";
  os << "Video devices -> --camera uvc:L,R or uvc-sbs:N\n";
  for (const std::string& v : video) {
    os << "  " << (dev / v).string();
    const std::string label = ReadFirstLine("/sys/class/video4linux/" + v + "/name");
    if (!label.empty()) os << "  '" << label << "'";
    os << "\n";
  }
  if (video.empty()) os << "  none found\n";
  found += static_cast<int>(serial.size() + video.size());

  if (found == 0)
    os << "Nothing found: no camera, pan/tilt unit, serial port or video device is connected.\n";
  return os.str();
}

}  // namespace heed::hw
