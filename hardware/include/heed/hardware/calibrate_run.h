#pragma once
// `heed calibrate` as a procedure (hardware/README.md, "heed calibrate"): chessboard pairs from
// image files or from a camera, the stereo calibration, and the files heed live reads, each
// checked by reading it back. Built from stereo_calibrate.h; the command line only declares the
// options and opens the camera.

#include <functional>
#include <string>
#include <vector>

#include "heed/tracker/ports.h"

namespace heed::hw {

struct CalibrateRunOptions {
  std::string board = "9x6";  ///< inner corners COLUMNSxROWS
  double square_mm = 25.0;
  std::string out;     ///< the OpenCV stereo calibration to write (stereo.yml)
  std::string svs;     ///< also this SVS .ini (empty: none)
  std::string report;  ///< an HTML report in this folder (empty: none)
  int min_pairs = 6;   ///< fewer usable pairs is an error
  // From a camera:
  int pairs = 15;  ///< stop after this many accepted pairs
  int frames = 0;  ///< stop after this many frames (0: no limit)
  int every = 1;   ///< look at one frame in N
};

/// Where the procedure reports what it does (lines ending in '\n'; the command line prints them).
using CalibrateLog = std::function<void(const std::string&)>;

/// From two glob patterns, left then right (matched in sorted order). Throws
/// std::invalid_argument naming the pattern, file or option that is wrong, std::runtime_error for
/// too few usable pairs or a file that cannot be written.
void CalibrateFromImages(const std::vector<std::string>& patterns,
                         const CalibrateRunOptions& options, const CalibrateLog& log);

/// From a raw (unrectified) camera (OpenRawStereoCamera, or a recorded session), until
/// options.pairs pairs, options.frames frames, the stream's end or `stop` (Ctrl-C: calibrate with
/// the pairs taken so far). Pairs whose two sides disagree are dropped as outliers (one side of a
/// live pair may lag). `captured` (may be empty) is called when the capture ends, before the
/// calibration is computed (the command line gives Ctrl-C its default meaning back there).
/// Throws as CalibrateFromImages.
void CalibrateFromCamera(StereoCamera& camera, const CalibrateRunOptions& options,
                         const CalibrateLog& log, const std::function<bool()>& stop,
                         const std::function<void()>& captured = {});

}  // namespace heed::hw
