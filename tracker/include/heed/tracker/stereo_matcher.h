#pragma once
// The disparity channel D (seed 2.1.3): a block matcher (OpenCV StereoBM) with an 11x11 window
// and 48 disparities whose x offset (the horopter, StereoBM's minDisparity) the tracker moves to
// keep its target inside. Replaces the SVS library's matcher.
//
// Output convention (camera_model.h): CV_16S in 1/16 px, invalid pixels 0 (StereoBM's own
// "minDisparity - 1" marker is positive when the offset is > 1, so it is rewritten).
//
// Left border: StereoBM leaves offset + disparities + window/2 columns at the left without a
// result. With `pad_left`, both images are padded on the left (replicated border) by
// disparities + window/2 columns before matching, so every column u >= offset gets a result;
// columns u < offset cannot have one (their match would lie left of the right image).
//
// Matching in regions (Begin + Ensure): a tracker step reads D only in a few rectangles (the
// search rectangles of its head states, the skin pixels of the explored depth), so the matcher
// can match only those. StereoBM's result at a pixel depends only on a neighbourhood of it: the
// x-Sobel prefilter reads one pixel around, the window window/2 around, and the right image
// offset + disparities - 1 columns to the left; StereoBM marks window/2 columns and rows at each
// border of what it is given as invalid. Ensure(rect) therefore runs StereoBM on the (padded)
// images cut to the rectangle plus Margin() (window/2 + 1) rows and columns around it, clipped
// at the image, and keeps only the rectangle: inside it the result equals whole-frame matching
// bit for bit (tests/tracker/stereo_test.cc checks this on random rectangles and offsets; a
// margin of window/2 alone fails it). Both clear everything outside StereoBM's valid rectangle
// of what it was given: with an offset m > 0 StereoBM writes each row's last m results past the
// row's end, and those of its last row land in the bottom border (row h - window/2, columns
// 0..m-1) with values that depend on the right edge of what was matched. With an offset, a
// region away from the image's left and right edges is matched with minimum disparity 0
// against the right image moved left by the offset (the same pixel pairs, every result
// offset * 16 lower in StereoBM's integer arithmetic), which spares StereoBM those columns past
// the end. Work is tracked in tiles of kTilePx x kTilePx pixels (small, as a tile's rounding is
// matched for nothing): Ensure matches the tiles of `rect` not matched yet in this frame
// (nothing when there are none) as their bounding box or, when that would match again much
// that is matched already (a ring around a matched part), as rectangles of runs of them,
// whichever is less work for StereoBM.

#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace heed {

struct StereoMatcherConfig {
  int window_px = 11;          ///< side of the matched window (odd, 5..255)
  int disparities = 48;        ///< searched disparities (px); rounded up to a multiple of 16
  int texture_threshold = 10;  ///< StereoBM textureThreshold
  int uniqueness_ratio = 5;    ///< StereoBM uniquenessRatio (percent)
  bool pad_left = true;
};

class StereoMatcher final {
 public:
  static constexpr int kTilePx = 4;

  explicit StereoMatcher(const StereoMatcherConfig& config);
  /// Matches rectified CV_8U grey images of equal size with the search range
  /// [offset_px, offset_px + disparities). Writes CV_16S, 1/16 px, 0 invalid.
  void Compute(const cv::Mat& left_grey, const cv::Mat& right_grey, int offset_px,
               cv::Mat* disparity_px16);

  /// Starts a frame matched in regions: disparity() becomes all 0 (nothing matched yet). The
  /// images must stay alive and unchanged until the next Begin.
  void Begin(const cv::Mat& left_grey, const cv::Mat& right_grey, int offset_px);
  /// Matches what is not yet matched of `rect` (clipped to the image; whole tiles) and appends
  /// the rectangles newly written to `written` (may be null). Afterwards disparity() inside
  /// `rect` equals Compute's result on the whole frame.
  void Ensure(const cv::Rect& rect, std::vector<cv::Rect>* written);
  /// The frame's disparity so far (CV_16S, 1/16 px, 0 invalid or not matched yet).
  const cv::Mat& disparity() const { return disparity_; }
  /// Pixels matched since Begin (whole tiles, counted again when matched again), for
  /// benchmarks and tests.
  long matched_pixels() const { return matched_pixels_; }

  const StereoMatcherConfig& config() const { return config_; }
  /// The disparities actually searched (config.disparities rounded up to a multiple of 16).
  int disparities() const { return disparities_; }

 private:
  // Runs StereoBM on the padded images around `r` (image coordinates) and writes r into
  // disparity_.
  void MatchRect(const cv::Rect& r);
  // The rows and columns matched around a rectangle so that it gets the whole frame's values.
  int Margin() const { return config_.window_px / 2 + 1; }
  // StereoBM's work for matching `r` (image pixels), in pixel sweeps, to choose how to match.
  long MatchCost(const cv::Rect& r) const;
  cv::Rect TilesToPixels(const cv::Rect& tiles) const;

  StereoMatcherConfig config_;
  int disparities_ = 48;
  int pad_ = 0;
  int offset_px_ = 0;
  cv::Ptr<cv::StereoBM> bm_;
  cv::Mat left_pad_, right_pad_, raw_, disparity_;
  cv::Mat done_;                // CV_8U, one per tile: 1 = matched this frame
  std::vector<cv::Rect> runs_;  // Ensure's rectangles to match (in tiles)
  long matched_pixels_ = 0;
};

}  // namespace heed
