#include "heed/hardware/calibrate_run.h"

#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "heed/hardware/stereo_calibrate.h"
#include "heed/hardware/stereo_calibration.h"
#include "heed/hardware/svs_params.h"

namespace heed::hw {

namespace {

[[gnu::format(printf, 2, 3)]] void Say(const CalibrateLog& log, const char* format, ...) {
  if (!log) return;
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  log(buf);
}

ChessboardSpec Board(const CalibrateRunOptions& o) {
  ChessboardSpec board{ParseBoardSize(o.board), o.square_mm};
  board.Validate();
  return board;
}

// Calibrates, writes options.out (and the SVS file, the report), and reads each back as heed
// live will.
void CalibrateAndWrite(const std::vector<DetectedPair>& detected,
                       const std::vector<CalibrationPair>& pairs, const ChessboardSpec& board,
                       cv::Size size, const StereoCalibrateOptions& calibrate,
                       const std::vector<std::string>& rejected, const CalibrateRunOptions& o,
                       const CalibrateLog& log) {
  const StereoCalibrateResult result = CalibrateStereo(detected, board, size, calibrate, rejected);
  if (log) log(CalibrationSummary(result));
  WriteOpenCvStereoCalibration(result, o.out);
  // What heed live will read: the written file must load (and rectify) as it is.
  const StereoCalibration reloaded = LoadOpenCvStereoCalibration(o.out);
  const StereoRectifier check(reloaded, reloaded.size_px);
  Say(log, "wrote %s (rectified: f %.1f px, baseline %.2f mm)\n", o.out.c_str(),
      check.Model().fx_px, check.Model().baseline_mm);
  if (!o.svs.empty()) {
    SaveSvsParamsFile(SvsParamsFromCalibration(result), o.svs);
    CalibrationFromSvs(LoadSvsParamsFile(o.svs), o.svs);
    Say(log, "wrote %s (SVS parameters)\n", o.svs.c_str());
  }
  if (!o.report.empty()) {
    WriteCalibrationReport(result, pairs, board, o.report);
    Say(log, "report in %s/index.html\n", o.report.c_str());
  }
}

}  // namespace

void CalibrateFromImages(const std::vector<std::string>& patterns, const CalibrateRunOptions& o,
                         const CalibrateLog& log) {
  const ChessboardSpec board = Board(o);
  if (patterns.size() != 2) {
    throw std::invalid_argument(
        "--images takes two patterns, left then right, each in quotes so the shell does not "
        "expand them: --images 'left*.jpg' 'right*.jpg' (got " +
        std::to_string(patterns.size()) + " arguments)");
  }
  const std::vector<std::string> left = GlobFiles(patterns[0]);  // left first: its error first
  const std::vector<std::string> right = GlobFiles(patterns[1]);
  const std::vector<CalibrationPair> pairs = ReadImagePairs(left, right);
  Say(log, "calibrate: %zu pairs, looking for a %s board\n", pairs.size(), o.board.c_str());
  std::vector<std::string> rejected;
  cv::Size size;
  const std::vector<DetectedPair> detected = DetectPairs(pairs, board, &size, &rejected);
  StereoCalibrateOptions calibrate;
  calibrate.min_pairs = o.min_pairs;
  CalibrateAndWrite(detected, pairs, board, size, calibrate, rejected, o, log);
}

void CalibrateFromCamera(StereoCamera& camera, const CalibrateRunOptions& o,
                         const CalibrateLog& log, const std::function<bool()>& stop,
                         const std::function<void()>& captured_callback) {
  const ChessboardSpec board = Board(o);
  CaptureOptions capture;
  capture.target_pairs = o.pairs;
  capture.max_frames = o.frames;
  capture.every_nth = o.every;
  Say(log,
      "calibrate: %s, show the %s board to both cameras at many places, distances and "
      "tilts; %d pairs wanted (Ctrl-C calibrates with the pairs taken so far)\n",
      camera.Describe().c_str(), o.board.c_str(), o.pairs);
  int frames = 0;
  CapturedPairs captured = CapturePairs(
      camera, board, capture,
      [&](const StereoFrame&, int accepted, bool taken) {
        ++frames;
        if (taken) Say(log, "  frame %d: pair %d taken\n", frames - 1, accepted);
      },
      stop);
  if (captured_callback) captured_callback();
  Say(log, "calibrate: %zu pairs taken from %d frames, %.0f%% of the left image covered\n",
      captured.pairs.size(), frames, 100.0 * captured.coverage.CoveredFraction());
  StereoCalibrateOptions calibrate;
  calibrate.min_pairs = o.min_pairs;
  calibrate.drop_outliers = true;  // one side of a live pair may lag
  CalibrateAndWrite(captured.detected, captured.pairs, board, captured.image_size, calibrate, {}, o,
                    log);
}

}  // namespace heed::hw
