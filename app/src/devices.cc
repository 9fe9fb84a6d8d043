#include "heed/app/devices.h"

#include <cstdio>

#include <stdexcept>

#include "heed/app/live.h"
#include "heed/io/session.h"
#ifdef HEED_HAVE_HARDWARE
#include "heed/hardware/devices.h"
#include "heed/hardware/stereo_calibrate.h"
#endif

namespace heed::app {

namespace {

#ifndef HEED_HAVE_HARDWARE
[[noreturn]] void NoHardware(const std::string& what) {
  throw std::invalid_argument(what + ": built without hardware support (HEED_BUILD_HARDWARE=OFF)");
}
#endif

std::unique_ptr<StereoCamera> OpenSession(const std::string& device) {
  return std::make_unique<io::SessionReader>(device.substr(8));
}

bool IsSession(const std::string& device) { return device.rfind("session:", 0) == 0; }

}  // namespace

std::shared_ptr<PanTiltUnit> OpenPanTiltOption(const std::string& device) {
  if (device == "sim" || device == "none") return nullptr;
#ifdef HEED_HAVE_HARDWARE
  return hw::OpenPanTilt(device, hw::PanTiltOptions{});
#else
  NoHardware("--pantilt " + device);
#endif
}

std::shared_ptr<PanTiltUnit> OpenLivePanTiltOption(const std::string& device,
                                                   std::function<double()> clock_s) {
  if (device != "sim") return OpenPanTiltOption(device);
#ifdef HEED_HAVE_SIM
  return MakeClockedSimPanTilt(std::move(clock_s));
#else
  (void)clock_s;
  throw std::invalid_argument("--pantilt sim: built without the simulator (HEED_BUILD_SIM=OFF)");
#endif
}

std::unique_ptr<StereoCamera> OpenCameraOption(const std::string& device,
                                               const std::string& calibration,
                                               std::function<double()> clock_s, RigGeometry* rig) {
  if (device == "sim") {
    throw std::invalid_argument(
        "--camera sim: the simulated camera needs a scenario: use `heed run SCENARIO` (or "
        "`heed record DIR --scenario SCENARIO`)");
  }
  if (IsSession(device)) {
    auto reader = std::make_unique<io::SessionReader>(device.substr(8));
    for (const std::string& w : reader->warnings())
      std::fprintf(stderr, "heed: warning: %s\n", w.c_str());
    *rig = reader->info().rig;
    return reader;
  }
#ifdef HEED_HAVE_HARDWARE
  hw::StereoCameraOptions options;
  options.calibration_path = calibration;
  options.clock_s = std::move(clock_s);
  return hw::OpenStereoCamera(device, options);
#else
  (void)calibration;
  (void)clock_s;
  NoHardware("--camera " + device);
#endif
}

std::unique_ptr<StereoCamera> OpenRawCameraOption(const std::string& device,
                                                  const std::string& size,
                                                  std::function<double()> clock_s) {
  if (IsSession(device)) return OpenSession(device);
#ifdef HEED_HAVE_HARDWARE
  hw::StereoCameraOptions options;
  if (!size.empty()) {
    cv::Size s;
    try {
      s = hw::ParseBoardSize(size);  // the same WxH syntax
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument("--size '" + size + "': expected WIDTHxHEIGHT, e.g. 640x480");
    }
    options.width_px = s.width;
    options.height_px = s.height;
  }
  options.clock_s = std::move(clock_s);
  return hw::OpenRawStereoCamera(device, options);
#else
  (void)size;
  (void)clock_s;
  NoHardware("--camera " + device);
#endif
}

std::string ListDevices() {
#ifdef HEED_HAVE_HARDWARE
  return hw::ListDevices();
#else
  throw std::invalid_argument(
      "this heed was built without hardware support (HEED_BUILD_HARDWARE=OFF)");
#endif
}

}  // namespace heed::app
