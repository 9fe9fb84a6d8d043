#pragma once
// The one loop of heed: every subcommand that runs the tracker (run, replay, live, record) is
// this loop with a different camera, pan/tilt unit and set of sinks.
//
// One frame:  frame limit? stop flag?  ->  wait for the frame's due time (real-time pacing,
//   when a target period and a clock are given)  ->  camera.Grab  ->  (pan/tilt Read into the
//   frame)  ->  tracker.Step  ->  pan/tilt MoveTo (the tracker's command)  ->  the frame's
//   ground truth (Config::truth)  ->  every sink, in the order added.
//
// The camera port decides what time it is: the simulator's scenario camera (sim/scenario) poses
// the world and advances the simulated pan/tilt before it renders, a session replays its own
// timestamps, a real camera stamps its frames. Ground truth, when the source has it, reaches the
// sinks beside the tracker's output and never the tracker.
//
// The loop ends with a Result (EndReason plus message): the camera's stream ended, the frame
// limit was reached, the stop flag was set (Ctrl-C), or a device failed. Without
// `device_errors_end_run` a device error propagates as the exception it is.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "heed/io/frame_truth.h"
#include "heed/scoring/spill.h"
#include "heed/tracker/frame.h"
#include "heed/tracker/output.h"
#include "heed/tracker/ports.h"
#include "heed/tracker/tracker.h"

namespace heed::loop {

enum class EndReason {
  kEndOfStream,  ///< the camera's stream ended (a session, a scenario's last frame)
  kFrameLimit,   ///< Config::max_frames frames were run
  kStopped,      ///< the stop flag was set
  kDeviceError,  ///< a camera or pan/tilt error ended the run (Result::message says which)
};
/// "end of stream", "frame limit", "stopped", "device error".
const char* ToString(EndReason reason);

/// Wall-clock cost of the frames run (measured with std::chrono::steady_clock; reported in
/// metrics.json `timing`, never used to decide anything).
/// The per-frame figures are kept for their exact upper medians only: spilled to files
/// (Config::timing_spill_stem) or held in memory.
struct Timing {
  scoring::ValueSpill source_ms;   ///< per frame: camera Grab (rendering, reading a session)
                                   ///< plus the wait for the frame's truth after the step
  scoring::ValueSpill tracker_ms;  ///< per frame: Tracker::Step
  double wall_s = 0.0;
  int late_frames = 0;  ///< paced runs: frames that started more than half a period late
  bool paced = false;   ///< the loop kept a target real-time rate
};

struct Result {
  EndReason reason = EndReason::kEndOfStream;
  std::string message;  ///< ToString(reason), or the device's error message
  std::int64_t frames = 0;
  Timing timing;
};

/// What every sink sees of one frame.
struct FrameEvent {
  std::int64_t index = 0;  ///< from 0
  const StereoFrame& frame;
  const TrackerOutput& output;
  const TrackerDebugImages& debug;
  const io::FrameTruth* truth = nullptr;  ///< null when the source has no ground truth
};

/// A consumer of the loop's frames (outputs.jsonl, a recording, the scorer, the live view...).
/// Adding a sink is one small class: override OnFrame, and OnEnd when the sink has something to
/// close. Errors are thrown (std::runtime_error naming the file).
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void OnFrame(const FrameEvent& event) = 0;
  virtual void OnEnd(const Result& /*result*/) {}
};

struct Config {
  std::int64_t max_frames = 0;  ///< 0: until the stream ends or stop is set
  const std::atomic<bool>* stop = nullptr;
  /// Real-time pacing: frame i is grabbed no earlier than i * target_period_s after the loop
  /// started on `clock_s`. 0: as fast as the frames come. Needs clock_s and sleep_s (injected,
  /// so tests run without waiting).
  double target_period_s = 0.0;
  std::function<double()> clock_s;
  std::function<void(double)> sleep_s;
  /// Read the pan/tilt unit into frame.pantilt after each grab (a camera that does not know
  /// the unit: real devices, a session). Off when the camera fills it itself.
  bool read_pantilt = false;
  /// A std::runtime_error from the camera, the pan/tilt or a sink ends the run with
  /// kDeviceError and its message, keeping what the sinks wrote; off: it propagates.
  bool device_errors_end_run = false;
  /// Set: the per-frame timings go to STEM-source-ms.spill and STEM-tracker-ms.spill (spill.h;
  /// removed with the Result), so a run of any length holds none of them; empty: in memory.
  std::string timing_spill_stem;
  /// The ground truth of the frame just grabbed (index from 0); empty or nullopt: none.
  std::function<std::optional<io::FrameTruth>(std::int64_t index)> truth;
};

class Loop final {
 public:
  /// `pantilt` may be null (a fixed camera: no commands are sent). Throws std::invalid_argument
  /// when pacing is asked for without a clock.
  Loop(StereoCamera& camera, PanTiltUnit* pantilt, Tracker& tracker, Config config);
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  /// Sinks see each frame in the order they were added; the loop does not own them.
  void AddSink(Sink* sink) { sinks_.push_back(sink); }
  /// Runs until one of the EndReasons, then calls every sink's OnEnd.
  Result Run();

 private:
  bool Step(std::int64_t index, Result* result);  // false: the stream ended

  StereoCamera& camera_;
  PanTiltUnit* pantilt_;
  Tracker& tracker_;
  Config config_;
  std::vector<Sink*> sinks_;
};

}  // namespace heed::loop
