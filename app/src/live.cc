#include "heed/app/live.h"

#include "heed/app/mcap_output.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "heed/io/session.h"
#include "heed/loop/sinks.h"
#include "heed/tracker/tracker.h"

namespace heed::app {

namespace fs = std::filesystem;

namespace {

// The recording keeps the calibration it was rectified with (io/README.md).
void CopyCalibration(const std::string& calibration_path, const std::string& record_dir) {
  const fs::path from(calibration_path);
  const fs::path to = fs::path(record_dir) / ("calibration" + from.extension().string());
  std::error_code error;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, error);
  if (error) {
    throw std::runtime_error(calibration_path + ": cannot copy into the recording as " +
                             to.string() + ": " + error.message());
  }
}

}  // namespace

LiveSummary RunLive(StereoCamera& camera, PanTiltUnit* pantilt, const LiveOptions& o,
                    const std::atomic<bool>& stop,
                    const std::function<void(std::int64_t)>& progress) {
  PanTiltGuard guard(pantilt);
  pantilt = guard.unit();  // calls serialised with the emergency stop
  Tracker tracker(o.params, o.rig);
  tracker.SetWholeFrameDepth(o.on_frame ||
                             !o.mcap_path.empty());  // the view and MCAP show all of D
  loop::Config config;
  config.max_frames = o.max_frames;
  config.stop = &stop;
  config.read_pantilt = true;
  config.device_errors_end_run = true;
  config.timing_spill_stem = (fs::path(o.out_dir) / ".timing").string();  // hours: none held
  loop::Loop live(camera, pantilt, tracker, config);
  loop::OutputsSink outputs((fs::path(o.out_dir) / "outputs.jsonl").string(), o.params, true);
  std::unique_ptr<loop::RecorderSink> recorder;
  if (!o.record_dir.empty()) {
    recorder = std::make_unique<loop::RecorderSink>(
        o.record_dir, io::SessionInfo{camera.Model(), o.rig, camera.Describe()});
    if (!o.calibration_path.empty()) CopyCalibration(o.calibration_path, o.record_dir);
    live.AddSink(recorder.get());
  }
  live.AddSink(&outputs);
  const std::unique_ptr<mcap::McapSink> mcap = MaybeMcapSink(
      o.mcap_path, camera.Model(), o.rig, heed::X_WP(0.0, 0.0, o.rig.base_height_mm, 0.0), o.params,
      {{"source", camera.Describe()}});
  if (mcap) live.AddSink(mcap.get());
  loop::CallbackSink view(o.on_frame);
  live.AddSink(&view);
  loop::CallbackSink progress_sink([&progress](const loop::FrameEvent& e) {
    if (progress) progress(e.index + 1);
  });
  live.AddSink(&progress_sink);
  const loop::Result ran = live.Run();
  LiveSummary summary{ran.frames, recorder ? recorder->frames() : 0, ran.reason, ran.message};
  if (recorder && !recorder->error().empty()) {  // a full disk: the run went on without it
    summary.ended_because = loop::EndReason::kDeviceError;
    summary.message = recorder->error();
  }
  return summary;
}

}  // namespace heed::app
