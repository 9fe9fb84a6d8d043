// heed live, heed record: the tracker on a camera until the stream ends or Ctrl-C.

#include <cstdio>
#include <stdexcept>

#include "commands.h"
#include "heed/app/devices.h"
#include "heed/app/live.h"
#include "heed/app/live_view.h"
#include "heed/app/progress.h"
#include "heed/app/run_summary.h"

namespace heed::cmd {

namespace {

int Live(app::LiveOptions live, const std::string& camera_device, const std::string& calibration,
         const std::string& pantilt_device, bool view) {
  const auto camera =
      app::OpenCameraOption(camera_device, calibration, MonotonicSeconds, &live.rig);
  live.calibration_path = calibration;
  const auto pantilt = app::OpenLivePanTiltOption(pantilt_device, MonotonicSeconds);
  const auto live_view = app::MaybeView(view, camera->Describe(), &live.on_frame);
  const std::atomic<bool>& stop = CatchStopSignals();
  app::Progress progress("live " + camera->Describe());
  const app::LiveSummary summary = app::RunLive(*camera, pantilt.get(), live, stop,
                                                [&](std::int64_t n) { progress.Update(n, 0); });
  progress.Finish();
  std::fputs(app::LiveSummaryText(summary, live).c_str(), stdout);
  if (summary.ended_because != loop::EndReason::kDeviceError) return 0;
  std::fprintf(stderr, "heed: %s\n", summary.message.c_str());
  return kExitBadInput;
}

}  // namespace

void AddLiveCommand(CLI::App& app, Commands& commands) {
  struct Args {
    app::LiveOptions live;
    std::string camera, pantilt = "none", calibration, tracker;
    bool view = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "live", "Track with real devices or a recorded session until Ctrl-C (optionally recording)");
  cmd->add_option("--camera", a->camera, kCameraHelp)->required();
  cmd->add_option("--pantilt", a->pantilt, kLivePanTiltHelp)->capture_default_str();
  cmd->add_option("--calibration", a->calibration,
                  "SVS .ini (megadcs) or OpenCV stereo file (uvc)");
  cmd->add_option("--record", a->live.record_dir, "Record the session into this folder");
  cmd->add_option("--mcap", a->live.mcap_path,
                  "Also write the run as an MCAP file for Foxglove (mcap/README.md)");
  cmd->add_option("--frames", a->live.max_frames, "Stop after this many frames (0: no limit)");
  cmd->add_option("--out", a->live.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--view", a->view, "Show the live view window (heed-view)");
  AddTrackerOption(cmd, &a->tracker);
  commands.Add(cmd, [a] {
    if (const auto profile = TrackerProfileOption(a->tracker))
      a->live.params = TrackerParams::ForProfile(*profile);
    return Live(a->live, a->camera, a->calibration, a->pantilt, a->view);
  });
}

void AddRecordCommand(CLI::App& app, Commands& commands) {
  struct Args {
    std::string dir, scenario, camera, pantilt = "none", calibration, out = "out/record";
    std::int64_t frames = 0;
    bool view = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "record", "Record a session: from devices (as heed live) or a scenario (as heed run)");
  cmd->add_option("DIR", a->dir, "Session folder to write (io/README.md)")->required();
  auto* scenario =
      cmd->add_option("--scenario", a->scenario, "A scenario: simulated images with ground truth");
  auto* camera = cmd->add_option("--camera", a->camera, kCameraHelp);
  scenario->excludes(camera);
  cmd->add_option("--pantilt", a->pantilt, std::string(kLivePanTiltHelp) + "; with --scenario: sim")
      ->capture_default_str();
  cmd->add_option("--calibration", a->calibration,
                  "SVS .ini (megadcs) or OpenCV stereo file (uvc)");
  cmd->add_option("--frames", a->frames, "Stop after this many frames (0: no limit)");
  cmd->add_option("--out", a->out, "Folder for the tracker's outputs")->capture_default_str();
  cmd->add_flag("--view", a->view, "Show the live view window (heed-view)");
  commands.Add(cmd, [a] {
    if (a->scenario.empty() == a->camera.empty()) {
      throw std::invalid_argument(
          "record: give --scenario FILE (simulated) or --camera DEVICE (real)");
    }
    if (!a->scenario.empty()) {
      if (a->frames != 0) {
        throw std::invalid_argument(
            "--frames: a scenario sets its own length (duration_s); --frames is for --camera");
      }
      if (!a->calibration.empty()) {
        throw std::invalid_argument(
            "--calibration: the simulated camera is calibrated by the scenario's rig.camera; "
            "--calibration is for --camera");
      }
      app::RunOptions options;
      options.scenario_path = a->scenario;
      options.out_dir = a->out;
      options.record_dir = a->dir;
      return RunScenarioCommand(options, false, a->pantilt == "none" ? "sim" : a->pantilt, a->view);
    }
    app::LiveOptions options;
    options.out_dir = a->out;
    options.record_dir = a->dir;
    options.max_frames = a->frames;
    return Live(options, a->camera, a->calibration, a->pantilt, a->view);
  });
}

}  // namespace heed::cmd
