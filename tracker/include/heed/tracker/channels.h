#pragma once
// The tracker's input channels (seed 2.1) and the image helpers of the updating process (2.2.2):
//   - SkinClassifier: the colour mask C_m (2.1.2), usual HSV with H in [0,360), S, V in [0,255],
//     hue in Circ(h_l, h_u); exact for real-valued H and S, evaluated through a lookup table.
//   - FaceSkinModel (heed, skin_face_model): one person's skin colour learned from a face.
//   - ComputeMotionMask: M_m = |I(t) - I(t-1)| > delta_m (2.1.1).
//   - DepthFromDisparity / DisparityFromDepth: D (CV_16S, 1/16 px) <-> depth (CV_32F, mm).
//   - FilterDepth: the seed's filter(D, a, b) (2.2.2), on the metric depth image.
//   - CountInRect, MaxRect: count(A, r) and maxRect(A, r, w, h) (2.2.2), on integral images.
//   - Calc3DPos: calc3DPos(D, r, A) (2.2.2), the mean 3D point of valid depth pixels.
// Stereo matching itself (2.1.3) lives in stereo_matcher.h.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "heed/tracker/camera_model.h"
#include "heed/tracker/params.h"

namespace heed {

/// Usual HSV of an 8-bit colour: V = max(R,G,B), S = 255 (V - min) / V (0 when V = 0),
/// H in degrees [0, 360) from the sector of the maximum (R first, then G, then B); H = 0 when
/// max = min. (The seed's formulas divide by S; tracker/README.md reads them as the usual HSV.)
struct Hsv {
  double h_deg = 0.0;
  double s = 0.0;
  double v = 0.0;
};
Hsv ToHsv(std::uint8_t b, std::uint8_t g, std::uint8_t r);

/// True when h lies in the seed's Circ(a, b) (2.1.2): [a, b[ if a <= b, else the interval that
/// wraps through 360: [a, 360[ u [0, b[. (The seed prints [b, 360[ u [0, a[ for b < a, which
/// covers the whole circle; we read it as the wrapping interval, see tracker/README.md.)
bool InCircularInterval(double h_deg, double a_deg, double b_deg);

/// The skin colour mask C_m (seed 2.1.2). The per-pixel test is exact for the real-valued HSV of
/// ToHsv: S and V are tested with integer cross-multiplication and H through a table indexed by
/// (sector of the maximum, max - min, the numerator of the hue formula), built once.
class SkinClassifier final {
 public:
  explicit SkinClassifier(const TrackerParams& params);
  /// One pixel (for tests).
  bool IsSkin(std::uint8_t b, std::uint8_t g, std::uint8_t r) const;
  /// C_m of a CV_8UC3 BGR image: CV_8U, 255 for skin, 0 otherwise. Reuses *mask's buffer.
  void Compute(const cv::Mat& bgr, cv::Mat* mask) const;
  /// Replaces the lower bound on V (skin_exposure_relative); the tables are rebuilt only when
  /// the integer bound changes.
  void SetValueLow(int v_low);
  int value_low() const { return v_low_; }

 private:
  bool SvOk(int v, int mn) const;
  // True when the S and V test in 16-bit lanes (s_l max <= 255 (max - min) <= s_u max, v_l <=
  // max <= v_u, integers) gives sv_ok_ for every (max, max - min); checked whenever the bounds
  // change, so Compute's vector path equals the table for any bounds (else it is not used).
  bool SvLanesExact() const;
  bool sv_lanes_exact_ = false;
  int s_low_int_ = 0, s_high_int_ = 0;
  // hue_ok_[(sector * 256 + delta) * 511 + numerator + 255]
  std::vector<std::uint8_t> hue_ok_;
  // sv_ok_[max * 256 + (max - min)]: 255 when S and V pass
  std::vector<std::uint8_t> sv_ok_;
  int v_low_ = 0, v_high_ = 0;  // V in [v_low_, v_high_]
  double s_low_ = 0.0, s_high_ = 0.0;
};

/// heed (TrackerParams::skin_face_model): one person's skin colour, learned from the pixels of
/// a detected face. Chromaticity c = (R, G) / (R + G + B) does not change with shading or the
/// light's intensity, so a Gaussian on c (mean, covariance) with a brightness range describes
/// skin from very light to very dark under one light; the fixed HSV bounds reject both ends
/// (very light skin is under s_l, very dark skin under v_l).
struct FaceSkinModel {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d inv_cov = Eigen::Matrix2d::Identity();
  int v_low = 0, v_high = 255;  ///< V = max(R, G, B) in [v_low, v_high]
  int pixels = 0;               ///< the face pixels it was learned from
};

/// The patch of a face box the model learns from: the cheeks and the nose (x 0.2-0.8, y
/// 0.45-0.75 of the box), clipped to the image.
cv::Rect FaceSkinPatch(const cv::Rect& face, int width, int height);

/// Learns the model from the patch of `face` in the CV_8UC3 BGR image: pixels further than 2.5
/// robust deviations from the median chromaticity are dropped (eyes, brows, a lip), the rest
/// give the mean and covariance, widened by the chromaticity noise of a 3-grey-level sensor
/// noise at the patch's brightness; V spans 0.5 x its 10th to 1.5 x its 90th percentile (+10).
/// nullopt when fewer than 20 pixels are usable.
std::optional<FaceSkinModel> LearnFaceSkinModel(const cv::Mat& bgr, const cv::Rect& face);

/// The model's mask over `roi` of the BGR image: CV_8U of roi's size, 255 where the pixel's V
/// lies in range and its chromaticity within `sigma` (Mahalanobis) of the mean.
void FaceSkinMask(const FaceSkinModel& model, const cv::Mat& bgr, const cv::Rect& roi, double sigma,
                  cv::Mat* mask);

/// The loose candidate mask of skin_face_model's exploration (CV_8U 0/255, the whole image):
/// hue in [0, hue_max_deg), S >= sat_min, V >= val_min; far wider than any one person's skin,
/// so only a face detection turns a blob of it into a head.
void SkinCandidateMask(const cv::Mat& bgr, double hue_max_deg, double sat_min, double val_min,
                       cv::Mat* mask);

/// The exposure of a CV_8UC3 BGR image: the 95th percentile of max(B, G, R) over every fourth
/// pixel of every fourth row.
int ExposureLevel(const cv::Mat& bgr);

/// M_m = |I(t) - I(t-1)| > threshold (seed 2.1.1), CV_8U 0/255. The caller computes it only
/// while the pan/tilt is still and was still at the previous frame.
void ComputeMotionMask(const cv::Mat& grey_now, const cv::Mat& grey_prev, int threshold_grey,
                       cv::Mat* mask);

/// Depth (CV_32F mm, 0 invalid) from a disparity image (CV_16S, 1/16 px, <= 0 invalid).
void DepthFromDisparity(const cv::Mat& disparity_px16, const CameraModel& camera,
                        cv::Mat* depth_mm);
/// Disparity (CV_16S, 1/16 px, 0 invalid) from a depth image (CV_32F mm, 0 or NaN invalid).
void DisparityFromDepth(const cv::Mat& depth_mm, const CameraModel& camera,
                        cv::Mat* disparity_px16);
/// Copies a depth image replacing NaN, infinities and negatives by 0 (invalid).
void SanitizeDepth(const cv::Mat& depth_mm, cv::Mat* out);

/// The seed's filter(D, a, b) (2.2.2) inside `roi` (clipped to the image): CV_8U of the ROI's
/// size, 255 where a <= depth <= b and the depth is valid.
cv::Mat FilterDepth(const cv::Mat& depth_mm, const cv::Rect& roi, double low_mm, double high_mm);
/// FilterDepth over the whole image AND the CV_8U `mask` (same size) in one pass: `out` is 255
/// where the mask is set and low <= depth <= high (as cv::inRange compares, in float), else 0.
/// Returns the bounding box of out's set pixels (empty when none), as cv::boundingRect would.
cv::Rect FilterDepthMasked(const cv::Mat& depth_mm, const cv::Mat& mask, double low_mm,
                           double high_mm, cv::Mat* out);

/// Clips r to the image rectangle [0, width) x [0, height).
cv::Rect ClipRect(const cv::Rect& r, int width, int height);

/// Sum of a CV_32S integral image (cv::integral of a 0/1 or 0/255 mask) over the rectangle
/// [x, x + w) x [y, y + h) of the source image.
inline int IntegralSum(const cv::Mat& integral, int x, int y, int w, int h) {
  const int* top = integral.ptr<int>(y);
  const int* bottom = integral.ptr<int>(y + h);
  return bottom[x + w] - bottom[x] - top[x + w] + top[x];
}

/// count(A, r) (seed 2.2.2): on-pixels (non-zero) of the CV_8U mask A inside r (clipped).
int CountInRect(const cv::Mat& mask, const cv::Rect& r);

/// The result of maxRect.
struct MaxRectResult {
  cv::Rect rect;  ///< in image coordinates
  int count = 0;  ///< on-pixels of the mask inside rect
};

/// maxRect(A, r, w, h) (seed 2.2.2): the w x h rectangle inside r (clipped to the image) covering
/// the most non-zero pixels of the CV_8U mask A, computed on an integral image of A's ROI. When r
/// is smaller than w x h, w and h shrink to r's size. Ties go to the rectangle whose centre is
/// nearest to `prefer_centre` (in image pixels), then to the first in raster order (top row first,
/// then left). Returns nullopt when r does not intersect the image or w, h <= 0.
std::optional<MaxRectResult> MaxRect(const cv::Mat& mask, const cv::Rect& r, int w, int h,
                                     const cv::Point2d& prefer_centre);

/// calc3DPos(D, r, A) (seed 2.2.2): the mean of the back-projected valid depth pixels inside r
/// (clipped), counting only pixels where the optional CV_8U mask A is non-zero. A may cover only
/// part of the image: its pixel (0, 0) lies at image pixel `mask_origin`, and image pixels outside
/// A count as zero. Returns nullopt when fewer than min_pixels are valid (the seed's "failed").
std::optional<Eigen::Vector3d> Calc3DPos(const cv::Mat& depth_mm, const CameraModel& camera,
                                         const cv::Rect& r, const cv::Mat* mask, int min_pixels,
                                         const cv::Point& mask_origin = cv::Point(0, 0));

/// calc3DPos restricted to depths in [low_mm, high_mm] (the mask filter(D, low, high) without
/// building it): used for T(t+1) = calc3DPos(D, searchRect(T''), K).
std::optional<Eigen::Vector3d> Calc3DPosInBand(const cv::Mat& depth_mm, const CameraModel& camera,
                                               const cv::Rect& r, double low_mm, double high_mm,
                                               int min_pixels);

}  // namespace heed
