// heed live, heed record: the tracker on a camera until the stream ends or Ctrl-C.

#include <cstdio>
#include <stdexcept>

#include "commands.h"
#include "heed/cli/live.h"
#include "heed/cli/progress.h"

namespace heed::cmd {

namespace {

int Live(cli::LiveOptions live, const std::string& camera_device, const std::string& calibration,
         const std::string& pantilt_device, bool view) {
  std::unique_ptr<StereoCamera> camera = OpenCameraOption(camera_device, calibration, &live.rig);
  live.calibration_path = calibration;
  std::shared_ptr<PanTiltUnit> pantilt = OpenPanTiltOption(pantilt_device);
  if (pantilt_device == "sim") pantilt = cli::MakeClockedSimPanTilt(MonotonicSeconds);
  const auto live_view = MaybeView(view, camera->Describe(), &live.on_frame);
  const std::atomic<bool>& stop = CatchStopSignals();
  cli::Progress progress("live " + camera->Describe());
  const cli::LiveSummary summary = cli::RunLive(*camera, pantilt.get(), live, stop,
                                                [&](std::int64_t n) { progress.Update(n, 0); });
  progress.Finish();
  const bool device_error = summary.ended_because == loop::EndReason::kDeviceError;
  std::printf("%lld frames (%s); outputs in %s/outputs.jsonl",
              static_cast<long long>(summary.frames), summary.message.c_str(),
              live.out_dir.c_str());
  if (!live.record_dir.empty()) {
    std::printf("; %lld frames recorded in %s", static_cast<long long>(summary.frames_recorded),
                live.record_dir.c_str());
  }
  std::printf("\n");
  if (device_error) std::fprintf(stderr, "heed: %s\n", summary.message.c_str());
  return device_error ? kExitBadInput : 0;
}

}  // namespace

void AddLiveCommand(CLI::App& app, Commands& commands) {
  struct Args {
    cli::LiveOptions live;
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
      cli::RunOptions options;
      options.scenario_path = a->scenario;
      options.out_dir = a->out;
      options.record_dir = a->dir;
      return RunScenarioCommand(options, false, a->pantilt == "none" ? "sim" : a->pantilt, a->view);
    }
    cli::LiveOptions options;
    options.out_dir = a->out;
    options.record_dir = a->dir;
    options.max_frames = a->frames;
    return Live(options, a->camera, a->calibration, a->pantilt, a->view);
  });
}

}  // namespace heed::cmd
