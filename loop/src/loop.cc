#include "heed/loop/loop.h"

#include <chrono>
#include <stdexcept>
#include <utility>

namespace heed::loop {

namespace {

using Stopwatch = std::chrono::steady_clock;

double MsBetween(Stopwatch::time_point a, Stopwatch::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

const char* ToString(EndReason reason) {
  switch (reason) {
    case EndReason::kEndOfStream:
      return "end of stream";
    case EndReason::kFrameLimit:
      return "frame limit";
    case EndReason::kStopped:
      return "stopped";
    case EndReason::kDeviceError:
      return "device error";
  }
  return "?";
}

Loop::Loop(StereoCamera& camera, PanTiltUnit* pantilt, Tracker& tracker, Config config)
    : camera_(camera), pantilt_(pantilt), tracker_(tracker), config_(std::move(config)) {
  if (config_.target_period_s < 0) {
    throw std::invalid_argument("loop: target_period_s must be >= 0");
  }
  if (config_.target_period_s > 0 && (!config_.clock_s || !config_.sleep_s)) {
    throw std::invalid_argument("loop: real-time pacing needs clock_s and sleep_s");
  }
  // The tracker's search keeps within the unit's range.
  if (pantilt_ != nullptr) tracker_.SetPanTiltLimits(pantilt_->Limits());
}

Result Loop::Run() {
  Result result;
  if (!config_.timing_spill_stem.empty()) {
    const std::string& stem = config_.timing_spill_stem;
    result.timing.source_ms = scoring::ValueSpill(stem + "-source-ms.spill", "the source timings");
    result.timing.tracker_ms =
        scoring::ValueSpill(stem + "-tracker-ms.spill", "the tracker timings");
  }
  result.timing.paced = config_.target_period_s > 0;
  const auto wall_start = Stopwatch::now();
  const double clock_start_s = result.timing.paced ? config_.clock_s() : 0.0;
  for (std::int64_t i = 0;; ++i) {
    if (config_.max_frames > 0 && i >= config_.max_frames) {
      result.reason = EndReason::kFrameLimit;
      break;
    }
    if (config_.stop != nullptr && config_.stop->load()) {
      result.reason = EndReason::kStopped;
      break;
    }
    bool late = false;
    if (result.timing.paced) {
      const double period_s = config_.target_period_s;
      const double wait_s = clock_start_s + static_cast<double>(i) * period_s - config_.clock_s();
      if (wait_s > 0) {
        config_.sleep_s(wait_s);
      } else {
        late = i > 0 && wait_s < -0.5 * period_s;
      }
    }
    bool grabbed = false;
    if (!config_.device_errors_end_run) {
      grabbed = Step(i, &result);
    } else {
      try {
        grabbed = Step(i, &result);
      } catch (const std::runtime_error& e) {
        // A camera that disappears or a pan/tilt that fails ends the run, keeping what was saved.
        result.reason = EndReason::kDeviceError;
        result.message = e.what();
        break;
      }
    }
    if (!grabbed) break;
    if (late) ++result.timing.late_frames;
  }
  if (result.message.empty()) result.message = ToString(result.reason);
  result.timing.wall_s = std::chrono::duration<double>(Stopwatch::now() - wall_start).count();
  for (Sink* sink : sinks_) sink->OnEnd(result);
  return result;
}

bool Loop::Step(std::int64_t index, Result* result) {
  StereoFrame frame;
  const auto t0 = Stopwatch::now();
  if (!camera_.Grab(&frame)) {
    result->reason = EndReason::kEndOfStream;
    return false;
  }
  if (config_.read_pantilt && pantilt_ != nullptr) frame.pantilt = pantilt_->Read();
  const auto t1 = Stopwatch::now();
  const TrackerOutput output = tracker_.Step(frame);
  const auto t2 = Stopwatch::now();
  if (pantilt_ != nullptr && output.command.move) {
    pantilt_->MoveTo(output.command.pan_rad, output.command.tilt_rad);
  }
  // The truth is asked for after the step: a simulator may compute it beside the step
  // (sim::StereoHeadConfig.threads); the time spent waiting for it counts as the source's.
  const auto t3 = Stopwatch::now();
  std::optional<io::FrameTruth> truth;
  if (config_.truth) truth = config_.truth(index);
  const auto t4 = Stopwatch::now();
  result->timing.source_ms.Add(MsBetween(t0, t1) + MsBetween(t3, t4));
  result->timing.tracker_ms.Add(MsBetween(t1, t2));
  const FrameEvent event{index, frame, output, tracker_.LastDebugImages(),
                         truth ? &*truth : nullptr};
  for (Sink* sink : sinks_) sink->OnFrame(event);
  ++result->frames;
  return true;
}

}  // namespace heed::loop
