#pragma once
// The seed's visual feedback (2): the tracker's state drawn over the left image -- head states
// with their ids, search rectangles, the interested person marked, the tracked one, the pan/tilt
// command and the horopter.

#include <vector>

#include <opencv2/core.hpp>

#include "heed/tracker/output.h"

namespace heed::view {

/// Returns a copy of `left_bgr` scaled by `scale` with the tracker's state drawn on it.
cv::Mat DrawTrackerOverlay(const cv::Mat& left_bgr, const TrackerOutput& output, int scale = 2);

/// A ground-truth head as the report's pictures show it (the simulator's head box in the left
/// image, in pixels of the unscaled image).
struct TruthHead {
  int id = 0;
  cv::Rect2d head_box_px;
  bool intent = false;  ///< the person wants to interact (the scenario's intent)
};

/// Draws each ground-truth head box over a view made by DrawTrackerOverlay (same `scale`): a
/// thin white box labelled "P<id>", "P<id>*" when the person has intent.
void DrawTruthHeads(const std::vector<TruthHead>& heads, int scale, cv::Mat* view);

/// Appends a legend strip under `view` naming what each colour means (with the ground-truth
/// box when `with_truth`), so a key frame or a video reads without the docs.
cv::Mat WithLegend(const cv::Mat& view, bool with_truth);

}  // namespace heed::view
