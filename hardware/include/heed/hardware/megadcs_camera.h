#pragma once
// The MEGA-DCS stereo head over IEEE 1394 (libdc1394 2.2). The libdc1394 calls are kept thin:
// mode choice, deinterlacing, Bayer decoding and calibration are the pure functions of
// stereo_raw.h, svs_params.h and stereo_calibration.h. UNTESTED without a camera (no FireWire
// mock exists); see hardware/README.md.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "heed/hardware/options.h"
#include "heed/tracker/ports.h"

namespace heed::hw {

struct Dc1394CameraInfo {
  uint64_t guid = 0;
  int unit = 0;
  std::string vendor;
  std::string model;
};

/// The IEEE 1394 cameras libdc1394 sees (may be empty). Throws std::runtime_error when libdc1394
/// cannot start (no IEEE 1394 support on this machine).
std::vector<Dc1394CameraInfo> EnumerateDc1394Cameras();

/// "megadcs:00b09d01006fb1c2" for a GUID.
std::string MegaDcsDeviceString(uint64_t guid);

/// A fixed-size IIDC video mode as the camera lists it.
struct VideoModeInfo {
  int id = 0;  ///< the library's mode id
  int width_px = 0;
  int height_px = 0;
  bool yuv422 = false;  ///< the pixel-interlaced stereo pair travels as YUV422
};
/// The id of the YUV422 mode of exactly width x height; throws std::runtime_error listing the
/// YUV422 sizes the camera offers when there is none.
int PickStereoVideoMode(const std::vector<VideoModeInfo>& modes, int width_px, int height_px,
                        const std::string& device);
/// The id of the rate nearest to `hz` among (id, rate in Hz); throws when the list is empty.
int PickFramerate(const std::vector<std::pair<int, double>>& rates, double hz,
                  const std::string& device);

class MegaDcsCamera final : public StereoCamera {
 public:
  /// Opens the camera with this GUID (0 = the first one). Throws std::runtime_error with a clear
  /// message when no camera is found, the GUID is absent, or the mode/calibration is unusable.
  static std::unique_ptr<MegaDcsCamera> Open(uint64_t guid, const StereoCameraOptions& options);
  ~MegaDcsCamera() override;
  MegaDcsCamera(const MegaDcsCamera&) = delete;
  MegaDcsCamera& operator=(const MegaDcsCamera&) = delete;

  /// Throws std::runtime_error naming the device when no frame arrives within
  /// grab_timeout_ms (a camera that disappeared) or capture fails.
  bool Grab(StereoFrame* frame) override;
  CameraModel Model() const override;
  std::string Describe() const override;

  /// Exposure and gain (raw IIDC values, one value for both imagers); throw
  /// std::invalid_argument with the camera's range when out of range.
  void SetExposure(int value);
  void SetGain(int value);

 private:
  struct Impl;
  explicit MegaDcsCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed::hw
