// The disparity channel D (seed 2.1.3) with OpenCV's StereoBM.
#include "heed/tracker/stereo_matcher.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace heed {

StereoMatcher::StereoMatcher(const StereoMatcherConfig& config)
    : config_(config), disparities_((std::max(config.disparities, 16) + 15) / 16 * 16) {
  bm_ = cv::StereoBM::create(disparities_, config_.window_px);
  bm_->setTextureThreshold(config_.texture_threshold);
  bm_->setUniquenessRatio(config_.uniqueness_ratio);
  bm_->setSpeckleWindowSize(0);
  bm_->setDisp12MaxDiff(-1);
}

void StereoMatcher::Compute(const cv::Mat& left_grey, const cv::Mat& right_grey, int offset_px,
                            cv::Mat* disparity_px16) {
  CV_Assert(left_grey.type() == CV_8U && right_grey.type() == CV_8U &&
            left_grey.size() == right_grey.size());
  offset_px = std::max(offset_px, 0);
  bm_->setMinDisparity(offset_px);
  const int pad = config_.pad_left ? disparities_ + config_.window_px / 2 + 1 : 0;
  if (pad > 0) {
    // seed 2.1.3 with StereoBM: its blind left border would hide offset + 48 + 5 columns.
    cv::copyMakeBorder(left_grey, left_pad_, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(right_grey, right_pad_, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    bm_->compute(left_pad_, right_pad_, raw_);
    raw_(cv::Rect(pad, 0, left_grey.cols, left_grey.rows)).copyTo(*disparity_px16);
  } else {
    bm_->compute(left_grey, right_grey, *disparity_px16);
  }
  // Outside the search range (StereoBM marks it (offset - 1) * 16) or <= 0: invalid, 0.
  const short lowest = static_cast<short>(offset_px * 16);
  for (int y = 0; y < disparity_px16->rows; ++y) {
    short* d = disparity_px16->ptr<short>(y);
    for (int x = 0; x < disparity_px16->cols; ++x)
      if (d[x] < lowest || d[x] <= 0) d[x] = 0;
  }
}

}  // namespace heed
