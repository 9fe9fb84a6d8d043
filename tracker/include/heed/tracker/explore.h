#pragma once
// The exploration process (seed 2.2.3): at one depth r per call (cycled over 400..10000 mm in
// 250 mm steps), J = C_m AND filter(D, r - delta_r, r + delta_r) is searched for regions matching
// a head-shaped binary template whose inner rectangle has the size of a head (W x H mm) at depth r.
//
// Template (the seed's figure is missing; tracker/README.md): the inner rectangle I, w x h pixels
// with w = f W / r, h = f H / r, should be all ones; three margin strips should be all zeros:
//   left  L: m_x wide, h high, directly left of I      (m_x = side_margin_fraction * w, >= 1 px)
//   right R: m_x wide, h high, directly right of I
//   top   U: w + 2 m_x wide, m_y high, directly above I and both side strips
//             (m_y = top_margin_fraction * h, >= 1 px)
// Below I (neck, shoulders, body) nothing is scored.
//
// Score (normalised, in [-1, 1]):
//   score = frac(I) - max(frac(L), frac(R), frac(U))
// where frac(X) is the fraction of ones of J in the part of X inside the image (0 for a strip
// wholly outside the image; I itself must lie inside the image). A region matches when
// score > delta_f = 0.15: its inner rectangle is at least 15 percentage points denser in skin at
// the right depth than the densest of its three surrounding strips. A head-sized skin blob in
// front of a non-skin background scores up to 1; a large skin region (a floor, a wall) scores
// about 0 because at least one strip is as full as I; a horizontal floor stripe at that depth
// fills both side strips and a vertical stripe fills the top strip, so both score about 0.
//
// Search: every position of I (dense, stride 1 for heads narrower than 16 px, else a stride of
// w / 16 px) is scored from one integral image of J (16 lookups per position, I first: positions
// whose frac(I) <= delta_f are skipped). Matches are kept greedily by decreasing score (ties: first
// in raster order); a match whose inner rectangle intersects a kept one is dropped (the seed:
// "in case of an overlap, the rectangle that resulted from the best match is kept").
//
// New head states (done by the tracker): T = calc3DPos(D, I, filter(D, r - delta_r, r + delta_r))
// (needs min_depth_pixels); no state is created when faceRect(T) intersects the faceRect of an
// existing head state or T lies within delta_q (merge_distance_mm) of one.
//
// Horopter (seed 2.1.3): with f B ~ 52000 px mm, 48 disparities at offset 0 see only z > ~1.1 m,
// and the offset follows the tracked head. The tracker's choice:
//   - The full-resolution matcher's offset follows the tracked head (else the first head in the
//     controlling order; else horopter_default_offset_px). Among the offsets that keep that head
//     inside [offset + margin, offset + 48 - margin] the one covering most other heads wins (ties:
//     the one nearest to the current offset).
//   - Exploring depth r uses the main disparity map when r's disparity f B / r lies inside the
//     main range [offset, offset + 48). Otherwise a second StereoBM runs on half-resolution
//     images (a quarter of the cost) with its offset centred on r's slice (half-res disparity
//     f B / (2 r) - 24, clamped at 0), and exploration runs on the half-resolution masks; the new
//     head's rectangle and position come from that coarse map.
//   - When the frame supplies disparity or depth, no matcher runs and every depth is explored on
//     the supplied map.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "heed/tracker/camera_model.h"
#include "heed/tracker/params.h"

namespace heed {

/// Template geometry in pixels at one depth.
struct ExploreTemplate {
  int inner_w_px = 0;
  int inner_h_px = 0;
  int side_margin_px = 0;
  int top_margin_px = 0;
};

/// The template of a head (params.head_width_mm x head_height_mm) at depth_mm.
ExploreTemplate MakeExploreTemplate(const CameraModel& camera, const TrackerParams& params,
                                    double depth_mm);

/// The score above for the inner rectangle with top-left (x, y); `integral` is cv::integral
/// (CV_32S) of a 0/1 mask of width x height. I must lie inside the image.
double ExploreScore(const cv::Mat& integral01, int width, int height, int x, int y,
                    const ExploreTemplate& t);

struct ExploreMatch {
  cv::Rect inner_px;  ///< the template's inner rectangle (the head box)
  double score = 0.0;
};

/// All non-overlapping matches with score > threshold in the CV_8U mask J (non-zero = one), best
/// first. `box`: the bounding box of J's pixels when the caller has it (FilterDepthMasked), so
/// it is not searched for again.
std::vector<ExploreMatch> FindHeadMatches(const cv::Mat& mask_j, const ExploreTemplate& t,
                                          double threshold,
                                          const std::optional<cv::Rect>& box = std::nullopt);

/// The depths explored cyclically: min, min + step, ... <= max (400..9900 mm: 39 depths).
std::vector<double> ExploreDepths(const TrackerParams& params);

/// The updating process's head-shaped F_rect (heed profile, `head_shape_score`): among the
/// t.inner_w_px x t.inner_h_px rectangles inside `within` (mask coordinates; the size shrinks to
/// `within`'s when larger), the one with the best ExploreScore on the CV_8U mask (strips beside
/// and above measured on the whole mask, so give it a margin around `within`). Ties go to the
/// rectangle whose centre is nearest `prefer_centre`, then raster order. nullopt when no
/// rectangle holds a mask pixel.
std::optional<ExploreMatch> BestHeadShape(const cv::Mat& mask, const cv::Rect& within,
                                          const ExploreTemplate& t,
                                          const cv::Point2d& prefer_centre);

}  // namespace heed
