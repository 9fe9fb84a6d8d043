#include "heed/cli/live.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "heed/cli/track.h"
#include "heed/io/json.h"
#include "heed/io/session.h"
#include "heed/sim/pantilt.h"
#include "heed/tracker/tracker.h"

namespace heed::cli {

namespace {

// The simulated unit, advanced to the clock's time before each call.
class ClockedSimPanTilt final : public PanTiltUnit {
 public:
  explicit ClockedSimPanTilt(std::function<double()> clock_s)
      : clock_s_(std::move(clock_s)), start_s_(clock_s_()) {}
  PanTiltLimits Limits() const override { return unit_.Limits(); }
  PanTiltState Read() override {
    Sync();
    return unit_.Read();
  }
  MoveResult MoveTo(double pan_rad, double tilt_rad) override {
    Sync();
    return unit_.MoveTo(pan_rad, tilt_rad);
  }
  void Stop() noexcept override { unit_.Stop(); }
  std::string Describe() const override { return "sim-pantilt (wall clock)"; }

 private:
  void Sync() { unit_.AdvanceTo(std::max(unit_.TimeS(), clock_s_() - start_s_)); }
  std::function<double()> clock_s_;
  double start_s_;
  sim::SimulatedPanTilt unit_;
};

}  // namespace

std::unique_ptr<PanTiltUnit> MakeClockedSimPanTilt(std::function<double()> clock_s) {
  return std::make_unique<ClockedSimPanTilt>(std::move(clock_s));
}

LiveSummary RunLive(StereoCamera& camera, PanTiltUnit* pantilt, const LiveOptions& o,
                    const std::atomic<bool>& stop,
                    const std::function<void(std::int64_t)>& progress) {
  PanTiltGuard guard(pantilt);
  std::filesystem::create_directories(o.out_dir);
  std::ofstream outputs(o.out_dir + "/outputs.jsonl");
  if (!outputs) throw std::runtime_error(o.out_dir + "/outputs.jsonl: cannot write");
  Tracker tracker(o.params, o.rig);
  outputs << OutputsHeaderLine(o.params) << "\n";
  std::unique_ptr<io::SessionWriter> recorder;
  if (!o.record_dir.empty()) {
    recorder = std::make_unique<io::SessionWriter>(
        o.record_dir, io::SessionInfo{camera.Model(), o.rig, camera.Describe()});
    if (!o.calibration_path.empty()) {
      // The recording keeps the calibration it was rectified with (io/README.md).
      const std::filesystem::path from(o.calibration_path);
      const std::filesystem::path to =
          std::filesystem::path(o.record_dir) / ("calibration" + from.extension().string());
      std::error_code error;
      std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing,
                                 error);
      if (error) {
        throw std::runtime_error(o.calibration_path + ": cannot copy into the recording as " +
                                 to.string() + ": " + error.message());
      }
    }
  }
  LiveSummary summary;
  StereoFrame frame;
  while (true) {
    if (stop.load()) {
      summary.ended_because = "stopped";
      break;
    }
    if (o.max_frames > 0 && summary.frames >= o.max_frames) {
      summary.ended_because = "frame limit";
      break;
    }
    try {
      if (!camera.Grab(&frame)) {
        summary.ended_because = "end of stream";
        break;
      }
      if (pantilt != nullptr) frame.pantilt = pantilt->Read();
      if (recorder) {
        recorder->Append(frame);
        ++summary.frames_recorded;
      }
      const TrackerOutput out = tracker.Step(frame);
      outputs << io::ToJson(out).dump() << "\n" << std::flush;
      if (o.on_frame) o.on_frame(frame, out, tracker.LastDebugImages());
      if (pantilt != nullptr && out.command.move) {
        pantilt->MoveTo(out.command.pan_rad, out.command.tilt_rad);
      }
    } catch (const std::runtime_error& e) {
      // A camera that disappears or a pan/tilt that fails ends the run, keeping what was saved.
      summary.ended_because = e.what();
      break;
    }
    ++summary.frames;
    if (progress) progress(summary.frames);
  }
  return summary;
}

}  // namespace heed::cli
