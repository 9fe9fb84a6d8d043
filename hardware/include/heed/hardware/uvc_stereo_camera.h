#pragma once
// A generic stereo source through OpenCV VideoCapture: two webcams, or one side-by-side webcam,
// rectified with an OpenCV stereo calibration file. A source may also be a video file (replaying
// a recording); then Grab returns false at its end.

#include <memory>
#include <string>

#include "heed/hardware/options.h"
#include "heed/hardware/stereo_calibration.h"
#include "heed/tracker/ports.h"

namespace heed::hw {

class UvcStereoCamera final : public StereoCamera {
 public:
  /// Two sources ("0", "/dev/video2", or a video file path). Needs options.clock_s and
  /// options.calibration_path. Throws std::runtime_error naming a source that cannot be opened.
  static std::unique_ptr<UvcStereoCamera> OpenPair(const std::string& left,
                                                   const std::string& right,
                                                   const StereoCameraOptions& options);
  /// One side-by-side source whose frames are 2 * width_px wide (left half = left image).
  static std::unique_ptr<UvcStereoCamera> OpenSideBySide(const std::string& source,
                                                         const StereoCameraOptions& options);
  ~UvcStereoCamera() override;
  UvcStereoCamera(const UvcStereoCamera&) = delete;
  UvcStereoCamera& operator=(const UvcStereoCamera&) = delete;

  bool Grab(StereoFrame* frame) override;
  CameraModel Model() const override;
  std::string Describe() const override;

 private:
  struct Impl;
  explicit UvcStereoCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed::hw
