#pragma once
// The device options of the command line (--camera, --pantilt), turned into ports. What a name
// means is decided here, once, for every subcommand that takes it:
//
//   --camera  megadcs[:GUID], uvc:LEFT,RIGHT, uvc-sbs:N (hardware/README.md), session:DIR (a
//             recorded session, io/README.md); "sim" is refused: the simulated camera needs a
//             scenario (`heed run`).
//   --pantilt sim, none (no device: null), trackerpod, ptu46:PORT.
//
// Without the hardware backends (HEED_BUILD_HARDWARE=OFF) a real device's name is refused with
// std::invalid_argument saying so.

#include <functional>
#include <memory>
#include <string>

#include "heed/tracker/geometry.h"
#include "heed/tracker/ports.h"

namespace heed::app {

/// --pantilt: null for "sim" (the caller's simulated unit) and "none" (a fixed camera), else the
/// real unit the name opens.
std::shared_ptr<PanTiltUnit> OpenPanTiltOption(const std::string& device);

/// --pantilt of `heed live` / `heed record --camera`: as OpenPanTiltOption, and "sim" gives a
/// simulated unit on `clock_s` (MakeClockedSimPanTilt; refused when built without the simulator).
std::shared_ptr<PanTiltUnit> OpenLivePanTiltOption(const std::string& device,
                                                   std::function<double()> clock_s);

/// --camera of `heed live` / `heed record`: a real camera (stamping frames with `clock_s`,
/// rectified with `calibration`) or a recorded session, which sets *rig to the session's.
std::unique_ptr<StereoCamera> OpenCameraOption(const std::string& device,
                                               const std::string& calibration,
                                               std::function<double()> clock_s, RigGeometry* rig);

/// --camera of `heed calibrate`: raw (unrectified) pairs from a real camera at `size` ("WxH",
/// empty: the device's default), or a recorded session.
std::unique_ptr<StereoCamera> OpenRawCameraOption(const std::string& device,
                                                  const std::string& size,
                                                  std::function<double()> clock_s);

/// `heed devices`: what is connected, in words.
std::string ListDevices();

}  // namespace heed::app
