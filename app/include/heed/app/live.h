#pragma once
// `heed live`: the tracker on real (or recorded) devices, unscripted, until the stream ends or
// the user presses Ctrl-C. A composition of the one loop (heed/loop/loop.h): the camera, the
// pan/tilt read into each frame, the outputs sink, optionally the recorder.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "heed/loop/loop.h"
#include "heed/loop/stop.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/params.h"
#include "heed/tracker/ports.h"

namespace heed::app {

struct LiveOptions {
  std::string out_dir = "out/live";  ///< outputs.jsonl
  std::string record_dir;            ///< empty: do not record
  std::string mcap_path;             ///< empty: no MCAP file (mcap/README.md)
  /// The camera's calibration file, copied into the recording as calibration.<ext> (empty: none).
  std::string calibration_path;
  std::int64_t max_frames = 0;  ///< 0: until the stream ends or stop is set
  RigGeometry rig;
  TrackerParams params;
  /// Called after each frame with what the tracker saw and decided (the live view).
  std::function<void(const loop::FrameEvent&)> on_frame;
};

struct LiveSummary {
  std::int64_t frames = 0;
  std::int64_t frames_recorded = 0;
  loop::EndReason ended_because = loop::EndReason::kEndOfStream;
  std::string message;  ///< the reason in words, or the device's error
};

/// Runs until the camera's stream ends, `stop` becomes true or max_frames. `pantilt` may be
/// null (a fixed camera; the frame's own pan/tilt state is then kept). The pan/tilt is stopped
/// and released on every way out, errors included. A device error ends the run with kDeviceError
/// and its message; every frame recorded before it is kept. A recording that cannot be written
/// (a full disk) stops recording, not the run, and is reported the same way at the end.
LiveSummary RunLive(StereoCamera& camera, PanTiltUnit* pantilt, const LiveOptions& options,
                    const std::atomic<bool>& stop,
                    const std::function<void(std::int64_t)>& progress = {});

/// Stops and releases a pan/tilt unit however the run ends, on a second stop signal and on
/// std::terminate too (heed/loop/stop.h).
using PanTiltGuard = loop::PanTiltGuard;

/// A simulated pan/tilt unit (sim/pantilt.h, default dynamics) whose time follows `clock_s`
/// (seconds, monotonic): what `--pantilt sim` gives a real camera to drive.
std::unique_ptr<PanTiltUnit> MakeClockedSimPanTilt(std::function<double()> clock_s);

}  // namespace heed::app
