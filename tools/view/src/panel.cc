#include "heed/view/panel.h"

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "heed/view/overlay.h"

namespace heed::view {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
const cv::Size kTile(320, 240);

void Label(cv::Mat& image, const std::string& text, cv::Point at) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}

// Puts `image` (BGR or 8-bit grey) into `tile`, or a grey tile saying why there is none.
void FillTile(cv::Mat tile, const cv::Mat& image, const std::string& name,
              const std::string& why_empty) {
  if (image.empty()) {
    tile.setTo(cv::Scalar(70, 70, 70));
    Label(tile, name + ": " + why_empty, cv::Point(8, tile.rows / 2));
  } else {
    cv::Mat bgr;
    if (image.channels() == 1) {
      cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
    } else {
      bgr = image;
    }
    cv::resize(bgr, tile, tile.size(), 0, 0, cv::INTER_NEAREST);
  }
  Label(tile, name, cv::Point(6, 16));
}

// Depth as colour: near (0.5 m) red through far (6 m) blue, no depth black.
cv::Mat DepthImage(const cv::Mat& depth_mm) {
  if (depth_mm.empty()) return {};
  cv::Mat scaled;  // 255 at 500 mm down to 0 at 6000 mm, saturating outside
  depth_mm.convertTo(scaled, CV_8U, -255.0 / 5500.0, 255.0 * 6000.0 / 5500.0);
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar(0, 0, 0), depth_mm <= 0.0f);
  return colour;
}

}  // namespace

cv::Mat ComposeViewPanel(const cv::Mat& left_bgr, const TrackerOutput& output,
                         const TrackerDebugImages& debug, const PanTiltState& pantilt,
                         const std::string& source) {
  cv::Mat panel(kPanelHeightPx, kPanelWidthPx, CV_8UC3, cv::Scalar(24, 24, 24));
  const cv::Rect main_tile(0, 0, 2 * kTile.width, 2 * kTile.height);
  if (!left_bgr.empty()) {
    const cv::Mat overlay = DrawTrackerOverlay(left_bgr, output, 2);
    cv::resize(overlay, panel(main_tile), main_tile.size(), 0, 0, cv::INTER_NEAREST);
  }
  FillTile(panel(cv::Rect(main_tile.width, 0, kTile.width, kTile.height)), debug.skin_mask,
           "skin C_m", "none yet");
  FillTile(panel(cv::Rect(main_tile.width, kTile.height, kTile.width, kTile.height)),
           debug.motion_mask, "motion M_m", "off while the pan/tilt moves");
  FillTile(panel(cv::Rect(main_tile.width, 2 * kTile.height, kTile.width, kTile.height)),
           DepthImage(debug.depth_mm), "depth 0.5-6 m", "none yet");

  // Status lines and the heads table under the main tile.
  cv::Mat text = panel(cv::Rect(0, main_tile.height, main_tile.width, kTile.height));
  char line[200];
  int y = 20;
  std::snprintf(line, sizeof(line), "%s   t %.2f s   pan %+.1f deg  tilt %+.1f deg  %s",
                source.c_str(), output.timestamp_s, pantilt.pan_rad * kRadToDeg,
                pantilt.tilt_rad * kRadToDeg, pantilt.moving ? "moving" : "still");
  Label(text, line, cv::Point(8, y));
  y += 22;
  std::snprintf(line, sizeof(line), "interested %s   tracked %s (%s)   command %s",
                output.interested_id ? std::to_string(*output.interested_id).c_str() : "-",
                output.tracked_id ? std::to_string(*output.tracked_id).c_str() : "-",
                ToString(output.tracked_reason), output.command.move ? "move" : "hold");
  Label(text, line, cv::Point(8, y));
  y += 26;
  Label(text, "  id   depth m   f-hat   m-hat   face ago s   age s", cv::Point(8, y));
  for (const HeadReport& h : output.heads) {
    y += 20;
    if (y > text.rows - 6) break;
    std::snprintf(line, sizeof(line), "%4d   %7.2f   %5.2f   %5.2f   %10.1f   %5.1f", h.id,
                  h.p_LoH_L_mm.z() / 1000.0, h.f_hat, h.m_hat,
                  std::isfinite(h.since_face_s) ? h.since_face_s : -1.0, h.age_s);
    Label(text, line, cv::Point(8, y));
  }
  return panel;
}

}  // namespace heed::view
