#pragma once
// The live view's picture: the seed's visual feedback (2) in one image of 960 x 720 pixels.
//
//   +---------------------------------+----------------+
//   | left image x2 with the tracker's | skin mask C_m  |
//   | state (overlay.h): head states,  +----------------+
//   | ids, search rectangles, the      | motion mask M_m|
//   | interested person, the band      +----------------+
//   +---------------------------------+ depth           |
//   | pan/tilt angles, heads table     |                |
//   +---------------------------------+----------------+

#include <string>

#include <opencv2/core.hpp>

#include "heed/tracker/frame.h"
#include "heed/tracker/output.h"
#include "heed/tracker/tracker.h"

namespace heed::view {

inline constexpr int kPanelWidthPx = 960;
inline constexpr int kPanelHeightPx = 720;

/// `left_bgr` is the left image the tracker saw (any size; it is fitted into its tile). Masks and
/// depth that are empty (e.g. no motion mask while the pan/tilt moves) are drawn as a grey tile
/// saying so. `source` names the camera in the status lines.
cv::Mat ComposeViewPanel(const cv::Mat& left_bgr, const TrackerOutput& output,
                         const TrackerDebugImages& debug, const PanTiltState& pantilt,
                         const std::string& source);

}  // namespace heed::view
