#pragma once
// The seed's visual feedback (2): the tracker's state drawn over the left image -- head states
// with their ids, search rectangles, the interested person marked, the tracked one, the pan/tilt
// command and the horopter.

#include <opencv2/core.hpp>

#include "heed/tracker/output.h"

namespace heed::view {

/// Returns a copy of `left_bgr` scaled by `scale` with the tracker's state drawn on it.
cv::Mat DrawTrackerOverlay(const cv::Mat& left_bgr, const TrackerOutput& output, int scale = 2);

}  // namespace heed::view
