// heed calibrate: stereo calibration with heed itself (hardware/README.md, "heed calibrate").
// Wiring only: the work is heed::hw's stereo_calibrate.h. Registered from main.cc with one line;
// bad input is thrown, and main turns it into exit 2 with the message.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"

#include "heed/io/session.h"

#ifdef HEED_HAVE_HARDWARE
#include "heed/hardware/stereo_calibrate.h"
#endif

namespace heed::cli {

namespace {

struct CalibrateArgs {
  std::vector<std::string> images;  // LEFT_PATTERN RIGHT_PATTERN
  std::string camera;               // uvc:L,R | uvc-sbs:N | megadcs[:GUID] | session:DIR
  std::string board = "9x6";
  double square_mm = 25.0;
  std::string out;
  std::string svs;
  std::string report;
  std::string size;  // WxH for cameras
  int pairs = 15;
  int frames = 0;
  int every = 1;
  int min_pairs = 6;
};

std::atomic<bool> g_calibrate_stop{false};
extern "C" void OnCalibrateSignal(int) { g_calibrate_stop.store(true); }

#ifdef HEED_HAVE_HARDWARE
double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

cv::Size ParseSize(const std::string& text) {
  try {
    return hw::ParseBoardSize(text);  // the same WxH syntax
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--size '" + text + "': expected WIDTHxHEIGHT, e.g. 640x480");
  }
}

int RunCalibrate(const CalibrateArgs& a) {
  if (a.images.empty() == a.camera.empty())
    throw std::invalid_argument(
        "calibrate: give --images 'LEFT_PATTERN' 'RIGHT_PATTERN' (files) or --camera DEVICE");
  hw::ChessboardSpec board{hw::ParseBoardSize(a.board), a.square_mm};
  board.Validate();
  hw::StereoCalibrateOptions options;
  options.min_pairs = a.min_pairs;

  std::vector<hw::CalibrationPair> pairs;
  std::vector<hw::DetectedPair> detected;
  std::vector<std::string> rejected;
  cv::Size size;
  if (!a.images.empty()) {
    if (a.images.size() != 2)
      throw std::invalid_argument(
          "--images takes two patterns, left then right, each in quotes so the shell does not "
          "expand them: --images 'left*.jpg' 'right*.jpg' (got " +
          std::to_string(a.images.size()) + " arguments)");
    const std::vector<std::string> left = hw::GlobFiles(a.images[0]);
    const std::vector<std::string> right = hw::GlobFiles(a.images[1]);
    pairs = hw::ReadImagePairs(left, right);
    std::printf("calibrate: %zu pairs, looking for a %s board\n", pairs.size(), a.board.c_str());
    detected = hw::DetectPairs(pairs, board, &size, &rejected);
  } else {
    std::unique_ptr<StereoCamera> camera;
    if (a.camera.rfind("session:", 0) == 0) {
      camera = std::make_unique<io::SessionReader>(a.camera.substr(8));
    } else {
      hw::StereoCameraOptions camera_options;
      if (!a.size.empty()) {
        const cv::Size s = ParseSize(a.size);
        camera_options.width_px = s.width;
        camera_options.height_px = s.height;
      }
      camera_options.clock_s = SteadySeconds;
      camera = hw::OpenRawStereoCamera(a.camera, camera_options);
    }
    hw::CaptureOptions capture;
    capture.target_pairs = a.pairs;
    capture.max_frames = a.frames;
    capture.every_nth = a.every;
    g_calibrate_stop.store(false);
    std::signal(SIGINT, OnCalibrateSignal);
    std::signal(SIGTERM, OnCalibrateSignal);
    std::printf(
        "calibrate: %s, show the %s board to both cameras at many places, distances and "
        "tilts; %d pairs wanted (Ctrl-C calibrates with the pairs taken so far)\n",
        camera->Describe().c_str(), a.board.c_str(), a.pairs);
    int frames = 0;
    hw::CapturedPairs captured = hw::CapturePairs(
        *camera, board, capture,
        [&](const StereoFrame&, int accepted, bool taken) {
          ++frames;
          if (taken) std::printf("  frame %d: pair %d taken\n", frames - 1, accepted);
          std::fflush(stdout);
        },
        [] { return g_calibrate_stop.load(); });
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    std::printf("calibrate: %zu pairs taken from %d frames, %.0f%% of the left image covered\n",
                captured.pairs.size(), frames, 100.0 * captured.coverage.CoveredFraction());
    pairs = std::move(captured.pairs);
    detected = std::move(captured.detected);
    size = captured.image_size;
    options.drop_outliers = true;  // one side of a live pair may lag
  }

  const hw::StereoCalibrateResult result =
      hw::CalibrateStereo(detected, board, size, options, rejected);
  std::printf("%s", hw::CalibrationSummary(result).c_str());
  hw::WriteOpenCvStereoCalibration(result, a.out);
  // What heed live will read: the written file must load (and rectify) as it is.
  const hw::StereoCalibration reloaded = hw::LoadOpenCvStereoCalibration(a.out);
  const hw::StereoRectifier check(reloaded, reloaded.size_px);
  std::printf("wrote %s (rectified: f %.1f px, baseline %.2f mm)\n", a.out.c_str(),
              check.Model().fx_px, check.Model().baseline_mm);
  if (!a.svs.empty()) {
    hw::SaveSvsParamsFile(hw::SvsParamsFromCalibration(result), a.svs);
    hw::CalibrationFromSvs(hw::LoadSvsParamsFile(a.svs), a.svs);
    std::printf("wrote %s (SVS parameters)\n", a.svs.c_str());
  }
  if (!a.report.empty()) {
    hw::WriteCalibrationReport(result, pairs, board, a.report);
    std::printf("report in %s/index.html\n", a.report.c_str());
  }
  return 0;
}
#endif

}  // namespace
}  // namespace heed::cli

namespace heed::cmd {

using cli::CalibrateArgs;

void AddCalibrateCommand(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Calibrate a stereo pair from chessboard images or a camera");
  cmd->add_option("--images", args->images,
                  "Two quoted patterns, left then right: 'left*.jpg' 'right*.jpg'")
      ->expected(1, -1);
  cmd->add_option("--camera", args->camera,
                  "uvc:LEFT,RIGHT, uvc-sbs:N, megadcs[:GUID] (raw pairs), or session:DIR");
  cmd->add_option("--board", args->board, "Inner corners COLUMNSxROWS")->capture_default_str();
  cmd->add_option("--square-mm", args->square_mm, "Side of one square in mm")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Calibration file to write (OpenCV YAML, stereo.yml)")
      ->required();
  cmd->add_option("--svs", args->svs, "Also write the calibration as an SVS .ini file");
  cmd->add_option("--report", args->report, "Write an HTML report with rectified images here");
  cmd->add_option("--size", args->size, "Camera image size WxH (default 320x240)");
  cmd->add_option("--pairs", args->pairs, "Camera: stop after this many accepted pairs")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "Camera: stop after this many frames (0: no limit)")
      ->capture_default_str();
  cmd->add_option("--every", args->every, "Camera: look at one frame in N")->capture_default_str();
  cmd->add_option("--min-pairs", args->min_pairs, "Fewer usable pairs is an error")
      ->capture_default_str();
  commands.Add(cmd, [args] {
#ifdef HEED_HAVE_HARDWARE
    return cli::RunCalibrate(*args);
#else
    throw std::invalid_argument("calibrate: this heed was built without hardware support");
    return kExitBadInput;
#endif
  });
}

}  // namespace heed::cmd
