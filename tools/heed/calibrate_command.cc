// heed calibrate: stereo calibration with heed itself (hardware/README.md, "heed calibrate"),
// hw::CalibrateFromImages / CalibrateFromCamera (heed/hardware/calibrate_run.h).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "heed/app/devices.h"
#ifdef HEED_HAVE_HARDWARE
#include "heed/hardware/calibrate_run.h"
#endif

namespace heed::cmd {

#ifdef HEED_HAVE_HARDWARE
namespace {

std::atomic<bool> g_calibrate_stop{false};
extern "C" void OnCalibrateSignal(int) { g_calibrate_stop.store(true); }

void Print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

}  // namespace

void AddCalibrateCommand(CLI::App& app, Commands& commands) {
  struct Args {
    std::vector<std::string> images;  // LEFT_PATTERN RIGHT_PATTERN
    std::string camera, size;
    hw::CalibrateRunOptions run;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Calibrate a stereo pair from chessboard images or a camera");
  cmd->add_option("--images", a->images,
                  "Two quoted patterns, left then right: 'left*.jpg' 'right*.jpg'")
      ->expected(1, -1);
  cmd->add_option("--camera", a->camera,
                  "uvc:LEFT,RIGHT, uvc-sbs:N, megadcs[:GUID] (raw pairs), or session:DIR");
  cmd->add_option("--board", a->run.board, "Inner corners COLUMNSxROWS")->capture_default_str();
  cmd->add_option("--square-mm", a->run.square_mm, "Side of one square in mm")
      ->capture_default_str();
  cmd->add_option("--out", a->run.out, "Calibration file to write (OpenCV YAML, stereo.yml)")
      ->required();
  cmd->add_option("--svs", a->run.svs, "Also write the calibration as an SVS .ini file");
  cmd->add_option("--report", a->run.report, "Write an HTML report with rectified images here");
  cmd->add_option("--size", a->size, "Camera image size WxH (default 320x240)");
  cmd->add_option("--pairs", a->run.pairs, "Camera: stop after this many accepted pairs")
      ->capture_default_str();
  cmd->add_option("--frames", a->run.frames, "Camera: stop after this many frames (0: no limit)")
      ->capture_default_str();
  cmd->add_option("--every", a->run.every, "Camera: look at one frame in N")->capture_default_str();
  cmd->add_option("--min-pairs", a->run.min_pairs, "Fewer usable pairs is an error")
      ->capture_default_str();
  commands.Add(cmd, [a] {
    if (a->images.empty() == a->camera.empty()) {
      throw std::invalid_argument(
          "calibrate: give --images 'LEFT_PATTERN' 'RIGHT_PATTERN' (files) or --camera DEVICE");
    }
    if (!a->images.empty()) {
      hw::CalibrateFromImages(a->images, a->run, Print);
      return 0;
    }
    const auto camera = app::OpenRawCameraOption(a->camera, a->size, MonotonicSeconds);
    g_calibrate_stop.store(false);
    std::signal(SIGINT, OnCalibrateSignal);
    std::signal(SIGTERM, OnCalibrateSignal);
    hw::CalibrateFromCamera(
        *camera, a->run, Print, [] { return g_calibrate_stop.load(); },
        [] {
          std::signal(SIGINT, SIG_DFL);
          std::signal(SIGTERM, SIG_DFL);
        });
    return 0;
  });
}

#else

void AddCalibrateCommand(CLI::App& app, Commands& commands) {
  CLI::App* cmd = app.add_subcommand("calibrate",
                                     "Calibrate a stereo pair (needs the hardware "
                                     "backends: not in this build)");
  cmd->allow_extras();
  commands.Add(cmd, []() -> int {
    throw std::invalid_argument("calibrate: this heed was built without hardware support");
  });
}

#endif

}  // namespace heed::cmd
