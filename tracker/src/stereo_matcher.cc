// The disparity channel D (seed 2.1.3) with OpenCV's StereoBM, on the whole frame or in regions
// (stereo_matcher.h explains why both give the same values).
#include "heed/tracker/stereo_matcher.h"

#include <algorithm>
#include <cstdint>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace heed {

namespace {

// StereoBM marks (offset - 1) * 16 outside its search range; that, and anything <= 0, is 0.
void ClearInvalid(cv::Mat d, int offset_px) {
  const short lowest = static_cast<short>(offset_px * 16);
  for (int y = 0; y < d.rows; ++y) {
    short* p = d.ptr<short>(y);
    for (int x = 0; x < d.cols; ++x)
      if (p[x] < lowest || p[x] <= 0) p[x] = 0;
  }
}

// Zeroes what StereoBM gives as a result outside its valid rectangle (window/2 rows at the top
// and bottom, the columns left of offset + disparities - 1 + window/2, window/2 at the right).
// StereoBM marks these as invalid, except where it writes past the end of its rows: with a
// minimum disparity m > 0 each row's last m results land at the start of the next row, and
// those of the last matched row land in the first bottom border row (h - window/2, columns
// 0..m-1), which nothing cleans (OpenCV 4.6). The values there depend on the width of what was
// matched (the right edge's neighbourhood), so without this a region would differ from the
// whole frame.
void ClearOutsideValid(cv::Mat d, int offset_px, int disparities, int window_px) {
  const cv::Rect all(0, 0, d.cols, d.rows);
  const cv::Rect valid = cv::getValidDisparityROI(all, all, offset_px, disparities, window_px);
  if (valid.empty()) {
    d.setTo(0);
    return;
  }
  d.rowRange(0, valid.y).setTo(0);
  d.rowRange(valid.y + valid.height, d.rows).setTo(0);
  d.colRange(0, valid.x).setTo(0);
  d.colRange(valid.x + valid.width, d.cols).setTo(0);
}

}  // namespace

StereoMatcher::StereoMatcher(const StereoMatcherConfig& config)
    : config_(config), disparities_((std::max(config.disparities, 16) + 15) / 16 * 16) {
  bm_ = cv::StereoBM::create(disparities_, config_.window_px);
  bm_->setTextureThreshold(config_.texture_threshold);
  bm_->setUniquenessRatio(config_.uniqueness_ratio);
  bm_->setSpeckleWindowSize(0);
  bm_->setDisp12MaxDiff(-1);
  pad_ = config_.pad_left ? disparities_ + config_.window_px / 2 + 1 : 0;
}

void StereoMatcher::Compute(const cv::Mat& left_grey, const cv::Mat& right_grey, int offset_px,
                            cv::Mat* disparity_px16) {
  CV_Assert(left_grey.type() == CV_8U && right_grey.type() == CV_8U &&
            left_grey.size() == right_grey.size());
  offset_px = std::max(offset_px, 0);
  bm_->setMinDisparity(offset_px);
  if (pad_ > 0) {
    // seed 2.1.3 with StereoBM: its blind left border would hide offset + 48 + 5 columns.
    cv::copyMakeBorder(left_grey, left_pad_, 0, 0, pad_, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(right_grey, right_pad_, 0, 0, pad_, 0, cv::BORDER_REPLICATE);
    bm_->compute(left_pad_, right_pad_, raw_);
    ClearOutsideValid(raw_, offset_px, disparities_, config_.window_px);
    raw_(cv::Rect(pad_, 0, left_grey.cols, left_grey.rows)).copyTo(*disparity_px16);
  } else {
    bm_->compute(left_grey, right_grey, *disparity_px16);
    ClearOutsideValid(*disparity_px16, offset_px, disparities_, config_.window_px);
  }
  ClearInvalid(*disparity_px16, offset_px);
}

void StereoMatcher::Begin(const cv::Mat& left_grey, const cv::Mat& right_grey, int offset_px) {
  CV_Assert(left_grey.type() == CV_8U && right_grey.type() == CV_8U &&
            left_grey.size() == right_grey.size());
  offset_px_ = std::max(offset_px, 0);
  bm_->setMinDisparity(offset_px_);
  // The same padded images Compute matches (no padding: the images themselves).
  cv::copyMakeBorder(left_grey, left_pad_, 0, 0, pad_, 0, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(right_grey, right_pad_, 0, 0, pad_, 0, cv::BORDER_REPLICATE);
  // A disparity handed out (a tracker's debug images) keeps its values: match into a new buffer.
  if (disparity_.u != nullptr && disparity_.u->refcount > 1) disparity_.release();
  disparity_.create(left_grey.size(), CV_16S);
  disparity_.setTo(0);
  done_.create((left_grey.rows + kTilePx - 1) / kTilePx, (left_grey.cols + kTilePx - 1) / kTilePx,
               CV_8U);
  done_.setTo(0);
  matched_pixels_ = 0;
}

void StereoMatcher::Ensure(const cv::Rect& rect, std::vector<cv::Rect>* written) {
  const cv::Rect r = rect & cv::Rect(0, 0, disparity_.cols, disparity_.rows);
  if (r.empty()) return;
  // The tiles of r not matched yet: as one bounding box of tiles, or, when that would match
  // again much of what is matched already (a ring around a matched part), as rectangles of
  // runs of tiles, whichever StereoBM does with less work (MatchCost).
  const int tx0 = r.x / kTilePx, ty0 = r.y / kTilePx;
  const int tx1 = (r.x + r.width - 1) / kTilePx, ty1 = (r.y + r.height - 1) / kTilePx;
  int bx0 = tx1 + 1, by0 = ty1 + 1, bx1 = -1, by1 = -1;
  for (int ty = ty0; ty <= ty1; ++ty) {
    const std::uint8_t* d = done_.ptr<std::uint8_t>(ty);
    for (int tx = tx0; tx <= tx1; ++tx) {
      if (d[tx]) continue;
      bx0 = std::min(bx0, tx);
      bx1 = std::max(bx1, tx);
      by0 = std::min(by0, ty);
      by1 = std::max(by1, ty);
    }
  }
  if (bx1 < 0) return;
  const cv::Rect box(bx0, by0, bx1 - bx0 + 1, by1 - by0 + 1);  // in tiles
  runs_.clear();
  bool all_undone = true;
  for (int ty = by0; ty <= by1 && all_undone; ++ty) {
    const std::uint8_t* d = done_.ptr<std::uint8_t>(ty);
    for (int tx = bx0; tx <= bx1; ++tx) all_undone = all_undone && d[tx] == 0;
  }
  if (!all_undone) {
    // Runs of undone tiles in each tile row, a run continuing the same run of the row above
    // growing that rectangle downwards.
    std::size_t above = 0;  // first rectangle that may continue into this row
    for (int ty = by0; ty <= by1; ++ty) {
      const std::uint8_t* d = done_.ptr<std::uint8_t>(ty);
      const std::size_t this_row = runs_.size();
      for (int tx = bx0; tx <= bx1;) {
        if (d[tx]) {
          ++tx;
          continue;
        }
        int end = tx;
        while (end <= bx1 && !d[end]) ++end;
        bool grown = false;
        for (std::size_t k = above; k < this_row; ++k) {
          cv::Rect& q = runs_[k];
          if (q.x == tx && q.width == end - tx && q.y + q.height == ty) {
            ++q.height;
            grown = true;
            break;
          }
        }
        if (!grown) runs_.emplace_back(tx, ty, end - tx, 1);
        tx = end;
      }
      // Rectangles that did not reach this row are finished.
      std::size_t keep = above;
      for (std::size_t k = above; k < runs_.size(); ++k)
        if (runs_[k].y + runs_[k].height < ty + 1) std::swap(runs_[keep++], runs_[k]);
      above = keep;
    }
    long split = 0;
    for (const cv::Rect& q : runs_) split += MatchCost(TilesToPixels(q));
    if (split >= MatchCost(TilesToPixels(box))) runs_.clear();
  }
  if (runs_.empty()) runs_.push_back(box);
  for (const cv::Rect& q : runs_) {
    const cv::Rect px = TilesToPixels(q);
    MatchRect(px);
    done_(q).setTo(1);
    matched_pixels_ += px.area();
    if (written != nullptr) written->push_back(px);
  }
}

cv::Rect StereoMatcher::TilesToPixels(const cv::Rect& tiles) const {
  return cv::Rect(tiles.x * kTilePx, tiles.y * kTilePx, tiles.width * kTilePx,
                  tiles.height * kTilePx) &
         cv::Rect(0, 0, disparity_.cols, disparity_.rows);
}

long StereoMatcher::MatchCost(const cv::Rect& r) const {
  // StereoBM sweeps the columns of the rectangle plus its margins (and a window's worth to
  // start), each over the rows plus margins; and each call has a fixed cost.
  const long m = 2 * Margin();
  return (r.width + m + config_.window_px) * static_cast<long>(r.height + m) + 400;
}

void StereoMatcher::MatchRect(const cv::Rect& r) {
  // Margins (stereo_matcher.h): StereoBM's invalid border (window/2) plus the prefilter's one
  // pixel, and on the left the right image's reach (offset + disparities - 1).
  const int m = Margin();
  const int w = config_.window_px;
  // StereoBM needs more columns and rows than the window (a small rectangle at a border):
  // more margin, where there is room.
  int x1 = std::min(r.x + r.width + pad_ + m, left_pad_.cols);
  // The prefilter works on pairs of rows from the top of what it is given, and a last unpaired
  // row gets no gradient: an even first row keeps the pairs (and the image's last row) the
  // whole frame's.
  int y1 = std::min(r.y + r.height + m, left_pad_.rows);
  const int y0 = std::max(std::min(r.y - m, y1 - w - 1), 0) / 2 * 2;
  y1 = std::max(y1, std::min(y0 + w + 1, left_pad_.rows));
  // With an offset, StereoBM also sweeps `offset` columns past the end of what it is given (the
  // results it writes past each row's end): matching the left crop against the right one moved
  // left by the offset, with minimum disparity 0, compares the same pixels and gives every
  // result offset * 16 lower (StereoBM's arithmetic is in integers: (k + offset) * 256 + q >> 4
  // is (k * 256 + q >> 4) + offset * 16), without those columns. Only where both crops lie
  // inside the padded images and away from their right edge (there the right crop's last
  // column, prefiltered as a border, would be read).
  const int x0_shifted = r.x + pad_ - (disparities_ - 1) - m;
  if (offset_px_ > 0 && x0_shifted - offset_px_ >= 0 && x1 < left_pad_.cols) {
    const cv::Rect crop(x0_shifted, y0, x1 - x0_shifted, y1 - y0);
    raw_.create(crop.size(), CV_16S);
    raw_.setTo(-16);
    bm_->setMinDisparity(0);
    bm_->compute(left_pad_(crop), right_pad_(crop - cv::Point(offset_px_, 0)), raw_);
    const cv::Rect all(0, 0, crop.width, crop.height);
    const cv::Rect valid = cv::getValidDisparityROI(all, all, 0, disparities_, w);
    const cv::Rect keep(r.x + pad_ - x0_shifted, r.y - y0, r.width, r.height);
    const short shift = static_cast<short>(offset_px_ * 16);
    for (int y = 0; y < r.height; ++y) {
      const short* in = raw_.ptr<short>(keep.y + y) + keep.x;
      short* out = disparity_.ptr<short>(r.y + y) + r.x;
      const bool row_valid = keep.y + y >= valid.y && keep.y + y < valid.y + valid.height;
      for (int x = 0; x < r.width; ++x) {
        const int cx = keep.x + x;
        const bool ok = row_valid && cx >= valid.x && cx < valid.x + valid.width && in[x] >= 0;
        out[x] = ok ? static_cast<short>(in[x] + shift) : 0;
      }
    }
    return;
  }
  const int reach = offset_px_ + disparities_ - 1;
  const int x0 = std::max(r.x + pad_ - reach - m, 0);
  x1 = std::max(x1, std::min(x0 + w + 1, left_pad_.cols));
  const cv::Rect crop(x0, y0, x1 - x0, y1 - y0);
  // StereoBM writes nothing at all when no pixel of the crop can have a result (all of it lies
  // in its invalid left border); the whole frame has "invalid" there.
  raw_.create(crop.size(), CV_16S);
  raw_.setTo(0);
  bm_->setMinDisparity(offset_px_);
  bm_->compute(left_pad_(crop), right_pad_(crop), raw_);
  ClearOutsideValid(raw_, offset_px_, disparities_, config_.window_px);
  cv::Mat out = disparity_(r);
  raw_(cv::Rect(r.x + pad_ - x0, r.y - y0, r.width, r.height)).copyTo(out);
  ClearInvalid(out, offset_px_);
}

}  // namespace heed
