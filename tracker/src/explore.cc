// The exploration process's template matching (seed 2.2.3); the score is documented in explore.h.
#include "heed/tracker/explore.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "heed/tracker/channels.h"

namespace heed {

ExploreTemplate MakeExploreTemplate(const CameraModel& camera, const TrackerParams& params,
                                    double depth_mm) {
  ExploreTemplate t;
  // seed 2.2.3: the inner rectangle has the expected size of a head at depth r.
  t.inner_w_px =
      std::max(1, static_cast<int>(std::lround(camera.fx_px * params.head_width_mm / depth_mm)));
  t.inner_h_px =
      std::max(1, static_cast<int>(std::lround(camera.fy_px * params.head_height_mm / depth_mm)));
  t.side_margin_px = std::max(
      1, static_cast<int>(std::lround(params.explore_side_margin_fraction * t.inner_w_px)));
  t.top_margin_px =
      std::max(1, static_cast<int>(std::lround(params.explore_top_margin_fraction * t.inner_h_px)));
  return t;
}

namespace {

// Fraction of ones in [x0, x1) x [y0, y1) clipped to the image; 0 when nothing is inside.
// `integral` may cover only a part of the image, whose pixel (0, 0) is the image's `origin`:
// the rectangle, clipped to the image, must lie in that part.
double ClippedFraction(const cv::Mat& integral, int width, int height, int x0, int y0, int x1,
                       int y1, const cv::Point& origin = cv::Point(0, 0)) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width);
  y1 = std::min(y1, height);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const int area = (x1 - x0) * (y1 - y0);
  return static_cast<double>(
             IntegralSum(integral, x0 - origin.x, y0 - origin.y, x1 - x0, y1 - y0)) /
         area;
}

// max(L, R, U) of the window at (x, y): the fractions of ones in the strips beside it (left,
// right) and above it. A strip whose fraction makes `done` true ends the scan there, and its
// fraction is returned (FindHeadMatches: a strip that alone fails the score decides).
template <typename Done>
double MarginFraction(const cv::Mat& integral, int width, int height, int x, int y,
                      const ExploreTemplate& t, const cv::Point& o, Done done) {
  const int w = t.inner_w_px, h = t.inner_h_px, m = t.side_margin_px, mt = t.top_margin_px;
  const int strips[3][4] = {
      {x - m, y, x, y + h}, {x + w, y, x + w + m, y + h}, {x - m, y - mt, x + w + m, y}};
  double most = 0.0;  // fractions are >= 0
  for (const auto& s : strips) {
    const double f = ClippedFraction(integral, width, height, s[0], s[1], s[2], s[3], o);
    if (done(f)) return f;
    most = std::max(most, f);
  }
  return most;
}

double MarginFraction(const cv::Mat& integral, int width, int height, int x, int y,
                      const ExploreTemplate& t) {
  return MarginFraction(integral, width, height, x, y, t, cv::Point(0, 0),
                        [](double) { return false; });
}

}  // namespace

double ExploreScore(const cv::Mat& integral01, int width, int height, int x, int y,
                    const ExploreTemplate& t) {
  const double inner =
      static_cast<double>(IntegralSum(integral01, x, y, t.inner_w_px, t.inner_h_px)) /
      (static_cast<double>(t.inner_w_px) * t.inner_h_px);
  return inner - MarginFraction(integral01, width, height, x, y, t);
}

std::vector<ExploreMatch> FindHeadMatches(const cv::Mat& mask_j, const ExploreTemplate& t,
                                          double threshold,
                                          const std::optional<cv::Rect>& known_box) {
  CV_Assert(mask_j.type() == CV_8U);
  std::vector<ExploreMatch> matches;
  const int width = mask_j.cols, height = mask_j.rows;
  const int w = t.inner_w_px, h = t.inner_h_px;
  if (w > width || h > height) return matches;
  const int stride = w < 16 ? 1 : w / 16;
  const double area = static_cast<double>(w) * h;
  // A window holding no pixel of J has inner = 0 <= threshold: only the windows that meet J's
  // bounding box can match (the same positions of the stride's grid, in the same order).
  int x_begin = 0, y_begin = 0, x_end = width - w, y_end = height - h;  // last positions
  // The part of the image the integral covers: every window scanned and its strips lie in it.
  cv::Rect part(0, 0, width, height);
  if (threshold >= 0) {
    const cv::Rect box = known_box ? *known_box : cv::boundingRect(mask_j);
    if (box.empty()) return matches;
    auto first_on_grid = [stride](int v) {
      return v <= 0 ? 0 : (v + stride - 1) / stride * stride;
    };
    x_begin = first_on_grid(box.x - w + 1);
    y_begin = first_on_grid(box.y - h + 1);
    x_end = std::min(x_end, box.x + box.width - 1);
    y_end = std::min(y_end, box.y + box.height - 1);
    if (x_end < x_begin || y_end < y_begin) return matches;
    // J is 0 outside box, so sums over the windows [x_begin - m, x_end + w + m) x
    // [y_begin - mt, y_end + h) (clipped to the image) are the same over this part alone.
    part = cv::Rect(x_begin - t.side_margin_px, y_begin - t.top_margin_px,
                    x_end + w + t.side_margin_px - (x_begin - t.side_margin_px),
                    y_end + h - (y_begin - t.top_margin_px)) &
           part;
  }
  cv::Mat ones, integral;
  cv::min(mask_j(part), 1, ones);
  cv::integral(ones, integral, CV_32S);
  const cv::Point o = part.tl();
  for (int y = y_begin; y <= y_end; y += stride) {
    for (int x = x_begin; x <= x_end; x += stride) {
      const double inner = IntegralSum(integral, x - o.x, y - o.y, w, h) / area;
      if (inner <= threshold) continue;  // score <= frac(I)
      // score = inner - max(L, R, U) <= inner - each: a strip that fails alone ends the test.
      const double score =
          inner - MarginFraction(integral, width, height, x, y, t, o,
                                 [&](double strip) { return inner - strip <= threshold; });
      if (score > threshold) matches.push_back({cv::Rect(x, y, w, h), score});
    }
  }
  // Best first; equal scores keep raster order (stable).
  std::stable_sort(matches.begin(), matches.end(),
                   [](const ExploreMatch& a, const ExploreMatch& b) { return a.score > b.score; });
  std::vector<ExploreMatch> kept;
  for (const ExploreMatch& m : matches) {
    bool overlaps = false;
    for (const ExploreMatch& k : kept) {
      if ((m.inner_px & k.inner_px).area() > 0) {
        overlaps = true;
        break;
      }
    }
    if (!overlaps) kept.push_back(m);
  }
  return kept;
}

std::optional<ExploreMatch> BestHeadShape(const cv::Mat& mask, const cv::Rect& within,
                                          const ExploreTemplate& t,
                                          const cv::Point2d& prefer_centre) {
  CV_Assert(mask.type() == CV_8U);
  const cv::Rect r = within & cv::Rect(0, 0, mask.cols, mask.rows);
  if (r.width <= 0 || r.height <= 0) return std::nullopt;
  ExploreTemplate tt = t;
  tt.inner_w_px = std::min(t.inner_w_px, r.width);
  tt.inner_h_px = std::min(t.inner_h_px, r.height);
  if (tt.inner_w_px <= 0 || tt.inner_h_px <= 0) return std::nullopt;
  cv::Mat ones, integral;
  cv::min(mask, 1, ones);
  cv::integral(ones, integral, CV_32S);
  const int w = tt.inner_w_px, h = tt.inner_h_px;
  std::optional<ExploreMatch> best;
  double best_dist = 0.0;
  for (int y = r.y; y + h <= r.y + r.height; ++y) {
    for (int x = r.x; x + w <= r.x + r.width; ++x) {
      const int n = IntegralSum(integral, x, y, w, h);
      if (n == 0) continue;
      // score = frac(I) - max(...) <= frac(I): below the best score it can neither win nor tie.
      const double inner = static_cast<double>(n) / (static_cast<double>(w) * h);
      if (best && inner < best->score) continue;
      const double score = inner - MarginFraction(integral, mask.cols, mask.rows, x, y, tt);
      const double dx = x + (w - 1) / 2.0 - prefer_centre.x;
      const double dy = y + (h - 1) / 2.0 - prefer_centre.y;
      const double dist = dx * dx + dy * dy;
      if (!best || score > best->score || (score == best->score && dist < best_dist)) {
        best = ExploreMatch{cv::Rect(x, y, w, h), score};
        best_dist = dist;
      }
    }
  }
  return best;
}

std::vector<double> ExploreDepths(const TrackerParams& params) {
  std::vector<double> depths;
  for (int i = 0;; ++i) {
    const double r = params.explore_min_depth_mm + i * params.explore_step_mm;
    if (r > params.explore_max_depth_mm + 1e-9) break;
    depths.push_back(r);
  }
  return depths;
}

}  // namespace heed
