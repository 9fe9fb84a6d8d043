#pragma once
// Stereo calibration from chessboard image pairs, with OpenCV: corners (findChessboardCorners +
// cornerSubPix), cv::stereoCalibrate, cv::stereoRectify, per-pair and overall errors, and the
// writers of heed's calibration files (the OpenCV layout LoadOpenCvStereoCalibration reads, and
// the SVS .ini text LoadSvsParamsFile reads). What `heed calibrate` runs.
//
// Errors a user can act on throw std::invalid_argument naming the files: no board in any pair,
// too few pairs, images of different sizes, pairs out of order.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "heed/hardware/options.h"
#include "heed/hardware/stereo_calibration.h"
#include "heed/hardware/svs_params.h"
#include "heed/tracker/ports.h"

namespace heed::hw {

/// The chessboard: inner corners (columns x rows, e.g. 9x6) and the square side.
struct ChessboardSpec {
  cv::Size inner_corners{9, 6};
  double square_mm = 25.0;

  /// Throws std::invalid_argument naming the field when unusable.
  void Validate() const;
};

/// "9x6" -> {9, 6}. Throws std::invalid_argument naming the text when malformed.
cv::Size ParseBoardSize(const std::string& text);

/// One stereo pair as given: images (8-bit, grey or BGR) and the names used in messages.
struct CalibrationPair {
  std::string left_name, right_name;
  cv::Mat left, right;
};

/// The inner corners of the board in one image (sub-pixel), or empty when it is not found.
std::vector<cv::Point2f> FindChessboard(const cv::Mat& image, cv::Size inner_corners);

/// A pair whose board was found on both sides, with its corners.
struct DetectedPair {
  std::string left_name, right_name;
  std::vector<cv::Point2f> left_corners, right_corners;
};

struct StereoCalibrateOptions {
  int min_pairs = 6;  ///< fewer usable pairs is an error
  /// A pair whose reprojection error exceeds max(outlier_factor * median, outlier_floor_px) does
  /// not show one board pose in both images (pairs out of order, or one side moved): an error.
  double outlier_factor = 4.0;
  double outlier_floor_px = 2.0;
  /// An overall RMS above this says the pairs do not match (out of order) or the board is wrong.
  double max_rms_px = 2.0;
  /// false (image files): an outlier pair is an error naming it. true (live capture, where one
  /// side may lag): it is dropped, listed in `rejected`, and the rest calibrated again.
  bool drop_outliers = false;

  void Validate() const;
};

/// Per-pair result.
struct PairError {
  std::string left_name, right_name;
  double rms_left_px = 0.0, rms_right_px = 0.0;  ///< reprojection RMS of each image
  double epipolar_mean_px = 0.0;  ///< mean |v_left - v_right| of the rectified corners
  double epipolar_max_px = 0.0;
  std::vector<cv::Point2f> left_corners;  ///< as detected (reports draw coverage from them)
};

struct StereoCalibrateResult {
  StereoCalibration calibration;       ///< K, D, R1, R2, P1, P2 (stereoRectify, zero disparity)
  cv::Matx33d R = cv::Matx33d::eye();  ///< right camera from left (cv::stereoCalibrate)
  cv::Vec3d T_mm;                      ///< right camera from left, mm
  double rms_px = 0.0;                 ///< overall reprojection RMS (cv::stereoCalibrate)
  double epipolar_mean_px = 0.0;       ///< over every corner of every pair, after rectification
  double epipolar_max_px = 0.0;
  double baseline_mm = 0.0;
  std::vector<PairError> pairs;       ///< the pairs used, in input order
  std::vector<std::string> rejected;  ///< pairs left out and why ("left03.jpg: no 9x6 board")
};

/// Finds the board in every pair and keeps the pairs where both sides show it. Throws when the
/// sizes differ (naming the files) or the names' frame numbers differ (left07 with right08: out
/// of order). Pairs without a board on a side are listed in `rejected`.
std::vector<DetectedPair> DetectPairs(const std::vector<CalibrationPair>& pairs,
                                      const ChessboardSpec& board, cv::Size* image_size,
                                      std::vector<std::string>* rejected);

/// Calibrates from detected pairs (all of image_size). Throws with too few pairs (naming the
/// rejected ones), or when a pair's error says it does not show one pose in both images.
StereoCalibrateResult CalibrateStereo(const std::vector<DetectedPair>& pairs,
                                      const ChessboardSpec& board, cv::Size image_size,
                                      const StereoCalibrateOptions& options,
                                      std::vector<std::string> rejected = {});

/// Writes the calibration in the OpenCV layout LoadOpenCvStereoCalibration reads (image_width,
/// image_height, M1 D1 M2 D2 R T R1 R2 P1 P2, plus the errors as comments-like extra keys).
void WriteOpenCvStereoCalibration(const StereoCalibrateResult& result, const std::string& path);

/// The same calibration as SVS parameters: f fy Cx Cy, kappa/tau from the 5 coefficients,
/// rect = R1/R2, proj = P1/P2, [external] from R and T. Throws when D has more than 5
/// coefficients (SVS has k1 k2 k3 p1 p2 only) or K has skew.
SvsParams SvsParamsFromCalibration(const StereoCalibrateResult& result);

/// Lists "pattern" matches (POSIX glob) in natural order (left2 before left10); throws when none.
std::vector<std::string> GlobFiles(const std::string& pattern);

/// Reads the left and right files pairwise (same count, else an error naming the unpaired ones).
std::vector<CalibrationPair> ReadImagePairs(const std::vector<std::string>& left_files,
                                            const std::vector<std::string>& right_files);

/// Accepts captured pairs that add coverage: the left image is split into cells_x x cells_y
/// cells; a pair is new when its board covers a cell no accepted pair covered, or differs from
/// every accepted pair in apparent size (distance, by more than 15%), in the ratio of opposite
/// sides (tilt, by more than 0.1) or in roll (by more than 10 degrees).
class CoverageGrid final {
 public:
  CoverageGrid(cv::Size image_size, int cells_x = 4, int cells_y = 3);
  /// True when `left_corners` would add coverage (nothing is counted).
  bool Adds(const std::vector<cv::Point2f>& left_corners, cv::Size inner_corners) const;
  /// True when `left_corners` add coverage (then they are counted).
  bool Offer(const std::vector<cv::Point2f>& left_corners, cv::Size inner_corners);
  double CoveredFraction() const;
  /// Covered cells as an 8-bit mask of image size (255 = covered), for displays and reports.
  cv::Mat Mask() const;

 private:
  cv::Size size_;
  int cells_x_, cells_y_;
  std::vector<bool> covered_;
  std::vector<std::pair<double, cv::Vec3d>> shapes_;  // accepted (area fraction, tilt, roll)
};

struct CaptureOptions {
  int target_pairs = 15;  ///< stop after this many accepted pairs
  int max_frames = 0;     ///< stop after this many frames (0: until the stream ends)
  int every_nth = 1;      ///< look at one frame in n (detection is slow on large images)
};

struct CapturedPairs {
  std::vector<CalibrationPair> pairs;  ///< the accepted images ("frame 000012 (left)")
  std::vector<DetectedPair> detected;  ///< their corners, same order
  cv::Size image_size;
  CoverageGrid coverage{cv::Size(1, 1)};
};

/// Reads frames from `camera` (raw, unrectified pairs), keeps pairs where the board is in both
/// images and adds coverage. `progress` (may be empty) is called once per frame looked at with
/// the frame, the accepted count and whether this frame was accepted. `stop` ends early.
/// Throws std::runtime_error when the frame size changes or a frame lacks an image.
CapturedPairs CapturePairs(
    StereoCamera& camera, const ChessboardSpec& board, const CaptureOptions& options,
    const std::function<void(const StereoFrame&, int accepted, bool taken)>& progress,
    const std::function<bool()>& stop);

/// A raw (unrectified) source for calibration: uvc:L,R or uvc-sbs:N opened through OpenCV
/// VideoCapture without a calibration; megadcs[:GUID] through libdc1394 with rectification off.
/// Timestamps come from `clock_s`. Frames carry a placeholder camera model.
std::unique_ptr<StereoCamera> OpenRawStereoCamera(const std::string& device,
                                                  const StereoCameraOptions& options);

/// Writes DIR/index.html (summary, per-pair table), DIR/rectified_NN.png (rectified pairs side
/// by side with horizontal lines every 20 px) and DIR/coverage.png. `pairs` are the input pairs;
/// the ones the result used are found by name. Throws naming a file it cannot write.
void WriteCalibrationReport(const StereoCalibrateResult& result,
                            const std::vector<CalibrationPair>& pairs, const ChessboardSpec& board,
                            const std::string& dir);

/// A plain-text summary (the CLI prints it).
std::string CalibrationSummary(const StereoCalibrateResult& result);

}  // namespace heed::hw
