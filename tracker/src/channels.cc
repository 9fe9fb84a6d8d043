// Input channels (seed 2.1) and the image helpers of the updating process (seed 2.2.2).
#include "heed/tracker/channels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/LU>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace heed {

namespace {

// The skin hue table is indexed by (sector of the maximum, max - min, the sector's numerator).
int HueTableIndex(int sector, int delta, int num) {
  return (sector * 256 + delta) * 511 + num + 255;
}

// seed 2.1.2's three hue cases: the maximum in R, then G, then B, as in ToHsv.
int HueTableIndexOf(int b, int g, int r, int mx, int delta) {
  if (mx == r) return HueTableIndex(0, delta, g - b);
  if (mx == g) return HueTableIndex(1, delta, b - r);
  return HueTableIndex(2, delta, r - g);
}

// The hue (degrees, before wrapping into [0, 360[) of a colour whose largest channel is R
// (sector 0), G (1) or B (2), with delta = max - min > 0 and num the sector's numerator (G - B,
// B - R or R - G): seed 2.1.2's hue with the usual HSV offsets 0, 120, 240 (the seed prints 180
// for the G sector, read as the usual 120). ToHsv and both skin tables use this arithmetic.
double SectorHueDeg(int sector, int delta, int num) {
  constexpr double kOffsetDeg[3] = {0.0, 120.0, 240.0};
  return kOffsetDeg[sector] + 60.0 * num / delta;
}

double WrapHueDeg(double h) {
  if (h < 0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

}  // namespace

Hsv ToHsv(std::uint8_t b, std::uint8_t g, std::uint8_t r) {
  const int mx = std::max({r, g, b});
  const int mn = std::min({r, g, b});
  const int delta = mx - mn;
  Hsv hsv;
  hsv.v = mx;
  hsv.s = mx == 0 ? 0.0 : 255.0 * delta / mx;
  if (delta == 0) return hsv;  // grey: H = 0
  // seed 2.1.2: the sector of the maximum, R first, then G, then B.
  double h;
  if (mx == r) {
    h = SectorHueDeg(0, delta, g - b);
  } else if (mx == g) {
    h = SectorHueDeg(1, delta, b - r);
  } else {
    h = SectorHueDeg(2, delta, r - g);
  }
  hsv.h_deg = WrapHueDeg(h);
  return hsv;
}

bool InCircularInterval(double h_deg, double a_deg, double b_deg) {
  if (a_deg <= b_deg) return h_deg >= a_deg && h_deg < b_deg;  // [a, b[
  return h_deg >= a_deg || h_deg < b_deg;                      // [a, 360[ u [0, b[
}

SkinClassifier::SkinClassifier(const TrackerParams& params)
    : hue_ok_(3 * 256 * 511, 0), s_low_(params.skin_sat_low), s_high_(params.skin_sat_high) {
  // V in [v_l, v_u] on integers.
  v_low_ = static_cast<int>(std::ceil(params.skin_val_low));
  v_high_ = static_cast<int>(std::floor(params.skin_val_high));
  // The hue table: exact real-valued hue of every (sector, delta, numerator) in the same
  // arithmetic as ToHsv.
  for (int sector = 0; sector < 3; ++sector) {
    for (int delta = 0; delta < 256; ++delta) {
      for (int num = -delta; num <= delta; ++num) {
        const double h = delta > 0 ? WrapHueDeg(SectorHueDeg(sector, delta, num)) : 0.0;
        hue_ok_[HueTableIndex(sector, delta, num)] =
            InCircularInterval(h, params.skin_hue_low_deg, params.skin_hue_high_deg) ? 1 : 0;
      }
    }
  }
  // S and V tests as one table over (max, max - min).
  sv_ok_.assign(256 * 256, 0);
  for (int v = 0; v < 256; ++v)
    for (int d = 0; d <= v; ++d) sv_ok_[v * 256 + d] = SvOk(v, v - d) ? 255 : 0;
  s_low_int_ = static_cast<int>(std::clamp(std::ceil(s_low_), 0.0, 256.0));
  s_high_int_ = static_cast<int>(std::clamp(std::floor(s_high_), 0.0, 256.0));
  sv_lanes_exact_ = SvLanesExact();
}

void SkinClassifier::SetValueLow(int v_low) {
  if (v_low == v_low_) return;
  v_low_ = v_low;
  for (int v = 0; v < 256; ++v)
    for (int d = 0; d <= v; ++d) sv_ok_[v * 256 + d] = SvOk(v, v - d) ? 255 : 0;
  sv_lanes_exact_ = SvLanesExact();
}

bool SkinClassifier::SvLanesExact() const {
  if (v_low_ < 0 || v_low_ > 256 || v_high_ < 0 || v_high_ > 256) return false;
  for (int v = 0; v < 256; ++v)
    for (int d = 0; d <= v; ++d) {
      const bool lanes =
          v >= v_low_ && v <= v_high_ && s_low_int_ * v <= 255 * d && 255 * d <= s_high_int_ * v;
      if (lanes != (sv_ok_[v * 256 + d] != 0)) return false;
    }
  return true;
}

cv::Rect FaceSkinPatch(const cv::Rect& f, int width, int height) {
  const cv::Rect p(f.x + static_cast<int>(0.2 * f.width), f.y + static_cast<int>(0.45 * f.height),
                   std::max(1, static_cast<int>(0.6 * f.width)),
                   std::max(1, static_cast<int>(0.3 * f.height)));
  return ClipRect(p, width, height);
}

std::optional<FaceSkinModel> LearnFaceSkinModel(const cv::Mat& bgr, const cv::Rect& face) {
  CV_Assert(bgr.type() == CV_8UC3);
  const cv::Rect patch = FaceSkinPatch(face, bgr.cols, bgr.rows);
  std::vector<Eigen::Vector2d> c;
  std::vector<int> v, sum;
  for (int y = patch.y; y < patch.y + patch.height; ++y) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    for (int x = patch.x; x < patch.x + patch.width; ++x) {
      const int b = row[3 * x], g = row[3 * x + 1], r = row[3 * x + 2];
      const int s = b + g + r;
      if (std::max({b, g, r}) < 8) continue;  // black: no colour to learn
      c.emplace_back(static_cast<double>(r) / s, static_cast<double>(g) / s);
      v.push_back(std::max({b, g, r}));
      sum.push_back(s);
    }
  }
  constexpr std::size_t kMinPixels = 20;
  if (c.size() < kMinPixels) return std::nullopt;
  auto median = [](std::vector<double> x) {
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    return x[x.size() / 2];
  };
  std::vector<double> cr, cg;
  for (const auto& q : c) {
    cr.push_back(q.x());
    cg.push_back(q.y());
  }
  const Eigen::Vector2d med(median(cr), median(cg));
  std::vector<double> dev;
  for (const auto& q : c) dev.push_back((q - med).norm());
  const double spread = std::max(1.4826 * median(dev), 1e-3);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  std::vector<int> kept_v;
  double kept_sum = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if ((c[i] - med).norm() > 2.5 * spread) continue;
    mean += c[i];
    kept_v.push_back(v[i]);
    kept_sum += sum[i];
  }
  if (kept_v.size() < kMinPixels) return std::nullopt;
  const double n = static_cast<double>(kept_v.size());
  mean /= n;
  for (std::size_t i = 0; i < c.size(); ++i)
    if ((c[i] - med).norm() <= 2.5 * spread) cov += (c[i] - mean) * (c[i] - mean).transpose();
  cov /= n;
  // Sensor noise of about 3 grey levels per channel moves c by about 3 / (R + G + B).
  const double noise = 3.0 / std::max(kept_sum / n, 1.0);
  cov += Eigen::Matrix2d::Identity() * (noise * noise + 1e-6);
  std::sort(kept_v.begin(), kept_v.end());
  FaceSkinModel m;
  m.mean = mean;
  m.inv_cov = cov.inverse();
  const int p10 = kept_v[kept_v.size() / 10], p90 = kept_v[kept_v.size() * 9 / 10];
  m.v_low = std::max(8, static_cast<int>(0.5 * p10));
  m.v_high = std::min(255, static_cast<int>(1.5 * p90) + 10);
  m.pixels = static_cast<int>(kept_v.size());
  return m;
}

void FaceSkinMask(const FaceSkinModel& m, const cv::Mat& bgr, const cv::Rect& roi, double sigma,
                  cv::Mat* mask) {
  CV_Assert(bgr.type() == CV_8UC3);
  const cv::Rect r = ClipRect(roi, bgr.cols, bgr.rows);
  mask->create(roi.height, roi.width, CV_8U);
  mask->setTo(0);
  const double s2 = sigma * sigma;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* out = mask->ptr<std::uint8_t>(y - roi.y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int b = row[3 * x], g = row[3 * x + 1], rr = row[3 * x + 2];
      const int v = std::max({b, g, rr});
      if (v < m.v_low || v > m.v_high) continue;
      const double s = b + g + rr;
      const Eigen::Vector2d d(rr / s - m.mean.x(), g / s - m.mean.y());
      if (d.dot(m.inv_cov * d) <= s2) out[x - roi.x] = 255;
    }
  }
}

void SkinCandidateMask(const cv::Mat& bgr, double hue_max_deg, double sat_min, double val_min,
                       cv::Mat* mask) {
  CV_Assert(bgr.type() == CV_8UC3);
  // The test below as two tables, built with the same arithmetic when the bounds change: S and
  // V over (max, max - min), the hue over (R or G the largest, max - min, the numerator).
  struct Tables {
    double hue_max = -1, sat_min = -1, val_min = -1;
    std::vector<std::uint8_t> sv, hue;
    // Both tables as integer tests in 16-bit lanes, when those give every entry exactly.
    bool lanes = false;
    int v_min = 0, s_min = 0, h_max = 0;
  };
  thread_local Tables t;
  if (t.sv.empty() || t.hue_max != hue_max_deg || t.sat_min != sat_min || t.val_min != val_min) {
    t.hue_max = hue_max_deg;
    t.sat_min = sat_min;
    t.val_min = val_min;
    t.sv.assign(256 * 256, 0);
    for (int mx = 0; mx < 256; ++mx)
      for (int d = 0; d <= mx; ++d)
        t.sv[mx * 256 + d] = d > 0 && mx >= val_min && 255.0 * d >= sat_min * mx ? 1 : 0;
    t.hue.assign(2 * 256 * 511, 0);
    for (int sector = 0; sector < 2; ++sector)
      for (int d = 1; d < 256; ++d)
        for (int num = -d; num <= d; ++num) {
          // ToHsv's sectors: R the largest (H in [-60, 60]), else G (H in [60, 180]).
          const double h = SectorHueDeg(sector, d, num);
          t.hue[(sector * 256 + d) * 511 + num + 255] = h >= 0.0 && h < hue_max_deg ? 1 : 0;
        }
    // The lanes' tests: d > 0, max >= v_min, 255 d >= s_min max; R the largest: num >= 0 and
    // 60 num < h_max d; G: 60 num < (h_max - 120) d. Used only if they match both tables.
    t.v_min = static_cast<int>(std::ceil(val_min));
    t.s_min = static_cast<int>(std::lround(sat_min));
    t.h_max = static_cast<int>(std::lround(hue_max_deg));
    t.lanes = t.s_min >= 0 && t.s_min <= 255 && t.h_max >= 0 && t.h_max <= 128;
    for (int mx = 0; mx < 256 && t.lanes; ++mx)
      for (int d = 0; d <= mx; ++d)
        t.lanes = t.lanes &&
                  t.sv[mx * 256 + d] == (d > 0 && mx >= t.v_min && 255 * d >= t.s_min * mx ? 1 : 0);
    for (int d = 1; d < 256 && t.lanes; ++d)
      for (int num = -d; num <= d; ++num) {
        const bool r_ok = num >= 0 && 60 * num < t.h_max * d;
        const bool g_ok = 60 * num < (t.h_max - 120) * d;
        t.lanes = t.lanes && t.hue[d * 511 + num + 255] == (r_ok ? 1 : 0) &&
                  t.hue[(256 + d) * 511 + num + 255] == (g_ok ? 1 : 0);
      }
  }
  const std::uint8_t* sv = t.sv.data();
  const std::uint8_t* hue = t.hue.data();
  mask->create(bgr.rows, bgr.cols, CV_8U);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* out = mask->ptr<std::uint8_t>(y);
    int x = 0;
#if CV_SIMD128
    if (t.lanes) {
      const cv::v_uint16x8 v_min = cv::v_setall_u16(static_cast<std::uint16_t>(t.v_min));
      const cv::v_uint16x8 s_min = cv::v_setall_u16(static_cast<std::uint16_t>(t.s_min));
      const cv::v_uint16x8 k255 = cv::v_setall_u16(255), zero = cv::v_setzero_u16();
      const cv::v_int16x8 k60 = cv::v_setall_s16(60);
      const cv::v_int16x8 h_r = cv::v_setall_s16(static_cast<std::int16_t>(t.h_max));
      const cv::v_int16x8 h_g = cv::v_setall_s16(static_cast<std::int16_t>(t.h_max - 120));
      // Eight pixels in 16-bit lanes: 0xFFFF where the candidate test passes.
      auto lane_ok = [&](const cv::v_uint16x8& b, const cv::v_uint16x8& g,
                         const cv::v_uint16x8& r) {
        const cv::v_uint16x8 mx = cv::v_max(cv::v_max(b, g), r);
        const cv::v_uint16x8 d = mx - cv::v_min(cv::v_min(b, g), r);
        const cv::v_uint16x8 sv_ok =
            (d > zero) & (mx >= v_min) & (cv::v_mul_wrap(d, k255) >= cv::v_mul_wrap(mx, s_min));
        const cv::v_int16x8 sd = cv::v_reinterpret_as_s16(d);
        const cv::v_int16x8 num_r = cv::v_reinterpret_as_s16(g) - cv::v_reinterpret_as_s16(b);
        const cv::v_int16x8 num_g = cv::v_reinterpret_as_s16(b) - cv::v_reinterpret_as_s16(r);
        const cv::v_int16x8 r_ok =
            (num_r >= cv::v_setzero_s16()) & (cv::v_mul_wrap(num_r, k60) < cv::v_mul_wrap(h_r, sd));
        const cv::v_int16x8 g_ok = cv::v_mul_wrap(num_g, k60) < cv::v_mul_wrap(h_g, sd);
        const cv::v_uint16x8 is_r = mx == r;
        const cv::v_uint16x8 hue_ok =
            (is_r & cv::v_reinterpret_as_u16(r_ok)) | (~is_r & cv::v_reinterpret_as_u16(g_ok));
        return sv_ok & ~(mx == b) & hue_ok;
      };
      for (; x + 16 <= bgr.cols; x += 16) {
        cv::v_uint8x16 b, g, r;
        cv::v_load_deinterleave(row + 3 * x, b, g, r);
        cv::v_uint16x8 b0, b1, g0, g1, r0, r1;
        cv::v_expand(b, b0, b1);
        cv::v_expand(g, g0, g1);
        cv::v_expand(r, r0, r1);
        cv::v_store(out + x, cv::v_pack(lane_ok(b0, g0, r0), lane_ok(b1, g1, r1)));
      }
    }
#endif
    for (; x < bgr.cols; ++x) {
      const int b = row[3 * x], g = row[3 * x + 1], r = row[3 * x + 2];
      const int mx = std::max({b, g, r}), mn = std::min({b, g, r});
      bool ok = false;
      if (sv[mx * 256 + mx - mn] != 0 && mx != b) {
        const int d = mx - mn;
        ok = mx == r ? hue[d * 511 + g - b + 255] != 0 : hue[(256 + d) * 511 + b - r + 255] != 0;
      }
      out[x] = ok ? 255 : 0;
    }
  }
}

int ExposureLevel(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  int hist[256] = {0};
  int n = 0;
  for (int y = 0; y < bgr.rows; y += 4) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; x += 4, ++n) {
      const std::uint8_t* q = p + 3 * x;
      ++hist[std::max(q[0], std::max(q[1], q[2]))];
    }
  }
  const int target = n - n / 20;  // the 95th percentile
  int acc = 0;
  for (int v = 0; v < 256; ++v) {
    acc += hist[v];
    if (acc >= target) return v;
  }
  return 255;
}

bool SkinClassifier::SvOk(int v, int mn) const {
  if (v < v_low_ || v > v_high_) return false;
  const double s = v == 0 ? 0.0 : 255.0 * (v - mn) / v;
  return s >= s_low_ && s <= s_high_;
}

bool SkinClassifier::IsSkin(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
  const int mx = std::max({r, g, b});
  const int mn = std::min({r, g, b});
  if (!SvOk(mx, mn)) return false;
  return hue_ok_[HueTableIndexOf(b, g, r, mx, mx - mn)] != 0;
}

void SkinClassifier::Compute(const cv::Mat& bgr, cv::Mat* mask) const {
  CV_Assert(bgr.type() == CV_8UC3);
  mask->create(bgr.size(), CV_8U);
  const std::uint8_t* hue = hue_ok_.data();
  const std::uint8_t* sv = sv_ok_.data();
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* out = mask->ptr<std::uint8_t>(y);
    int x = 0;
#if CV_SIMD128
    // S and V of 16 pixels at once in 16-bit lanes (exact: SvLanesExact); the hue is looked up
    // only for the pixels that pass them, as below.
    if (sv_lanes_exact_) {
      const cv::v_uint16x8 v_lo = cv::v_setall_u16(static_cast<std::uint16_t>(v_low_));
      const cv::v_uint16x8 v_hi = cv::v_setall_u16(static_cast<std::uint16_t>(v_high_));
      const cv::v_uint16x8 s_lo = cv::v_setall_u16(static_cast<std::uint16_t>(s_low_int_));
      const cv::v_uint16x8 s_hi = cv::v_setall_u16(static_cast<std::uint16_t>(s_high_int_));
      const cv::v_uint16x8 k255 = cv::v_setall_u16(255);
      alignas(16) std::uint8_t pass[16];
      for (; x + 16 <= bgr.cols; x += 16, p += 48) {
        cv::v_uint8x16 b, g, r;
        cv::v_load_deinterleave(p, b, g, r);
        const cv::v_uint8x16 mx = cv::v_max(cv::v_max(b, g), r);
        const cv::v_uint8x16 delta = mx - cv::v_min(cv::v_min(b, g), r);
        cv::v_uint16x8 mx0, mx1, d0, d1;
        cv::v_expand(mx, mx0, mx1);
        cv::v_expand(delta, d0, d1);
        auto sv_ok = [&](const cv::v_uint16x8& m, const cv::v_uint16x8& d) {
          const cv::v_uint16x8 sd = cv::v_mul_wrap(d, k255);
          return (m >= v_lo) & (m <= v_hi) & (cv::v_mul_wrap(m, s_lo) <= sd) &
                 (sd <= cv::v_mul_wrap(m, s_hi));
        };
        const cv::v_uint8x16 ok = cv::v_pack(sv_ok(mx0, d0), sv_ok(mx1, d1));
        if (!cv::v_check_any(ok)) {
          cv::v_store(out + x, cv::v_setzero_u8());
          continue;
        }
        cv::v_store_aligned(pass, ok);
        for (int i = 0; i < 16; ++i) {
          const std::uint8_t* q = p + 3 * i;
          const int bb = q[0], gg = q[1], rr = q[2];
          const int m = std::max(rr, std::max(gg, bb));
          out[x + i] =
              pass[i] != 0 &&
                      hue[HueTableIndexOf(bb, gg, rr, m, m - std::min(rr, std::min(gg, bb)))]
                  ? 255
                  : 0;
        }
      }
    }
#endif
    for (; x < bgr.cols; ++x, p += 3) {
      const int b = p[0], g = p[1], r = p[2];
      const int mx = std::max(r, std::max(g, b));
      const int mn = std::min(r, std::min(g, b));
      const int delta = mx - mn;
      // Most pixels fail S or V (grey, dark): the hue is looked up only for the others.
      const std::uint8_t ok = sv[mx * 256 + delta];
      out[x] = ok != 0 && hue[HueTableIndexOf(b, g, r, mx, delta)] != 0 ? ok : 0;
    }
  }
}

void ComputeMotionMask(const cv::Mat& grey_now, const cv::Mat& grey_prev, int threshold_grey,
                       cv::Mat* mask) {
  CV_Assert(grey_now.type() == CV_8U && grey_prev.type() == CV_8U &&
            grey_now.size() == grey_prev.size());
  cv::Mat diff;
  cv::absdiff(grey_now, grey_prev, diff);
  // seed 2.1.1: M_m = |I(t) - I(t-1)| > delta_m
  cv::threshold(diff, *mask, threshold_grey, 255, cv::THRESH_BINARY);
}

void DepthFromDisparity(const cv::Mat& disparity_px16, const CameraModel& camera,
                        cv::Mat* depth_mm) {
  CV_Assert(disparity_px16.type() == CV_16S);
  depth_mm->create(disparity_px16.size(), CV_32F);
  // z = f B / (D / 16), through a table over the 1/16 px disparities (built when f B changes).
  thread_local std::vector<float> lut;
  thread_local double lut_k = 0.0;
  const double k = 16.0 * camera.fx_px * camera.baseline_mm;
  if (lut.empty() || lut_k != k) {
    lut.assign(32768, 0.0f);
    for (int d = 1; d < 32768; ++d) lut[d] = static_cast<float>(k / d);
    lut_k = k;
  }
  const float* table = lut.data();
  for (int y = 0; y < disparity_px16.rows; ++y) {
    const short* d = disparity_px16.ptr<short>(y);
    float* z = depth_mm->ptr<float>(y);
    for (int x = 0; x < disparity_px16.cols; ++x) z[x] = d[x] > 0 ? table[d[x]] : 0.0f;
  }
}

void DisparityFromDepth(const cv::Mat& depth_mm, const CameraModel& camera,
                        cv::Mat* disparity_px16) {
  CV_Assert(depth_mm.type() == CV_32F);
  disparity_px16->create(depth_mm.size(), CV_16S);
  const double k = 16.0 * camera.fx_px * camera.baseline_mm;
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* z = depth_mm.ptr<float>(y);
    short* d = disparity_px16->ptr<short>(y);
    for (int x = 0; x < depth_mm.cols; ++x) {
      const double v = z[x] > 0 && std::isfinite(z[x]) ? std::round(k / z[x]) : 0.0;
      d[x] = static_cast<short>(std::min(v, 32767.0));
    }
  }
}

void SanitizeDepth(const cv::Mat& depth_mm, cv::Mat* out) {
  CV_Assert(depth_mm.type() == CV_32F);
  out->create(depth_mm.size(), CV_32F);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* z = depth_mm.ptr<float>(y);
    float* o = out->ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; ++x) o[x] = (z[x] > 0 && std::isfinite(z[x])) ? z[x] : 0.0f;
  }
}

cv::Rect ClipRect(const cv::Rect& r, int width, int height) {
  return r & cv::Rect(0, 0, width, height);
}

cv::Mat FilterDepth(const cv::Mat& depth_mm, const cv::Rect& roi, double low_mm, double high_mm) {
  const cv::Rect c = ClipRect(roi, depth_mm.cols, depth_mm.rows);
  cv::Mat out;
  if (c.empty())
    return cv::Mat(std::max(roi.height, 0), std::max(roi.width, 0), CV_8U, cv::Scalar(0));
  // Depth 0 marks invalid pixels: never inside the band.
  const double low = std::max(low_mm, static_cast<double>(std::numeric_limits<float>::min()));
  cv::inRange(depth_mm(c), low, high_mm, out);
  return out;
}

cv::Rect FilterDepthMasked(const cv::Mat& depth_mm, const cv::Mat& mask, double low_mm,
                           double high_mm, cv::Mat* out) {
  CV_Assert(depth_mm.type() == CV_32F && mask.type() == CV_8U && mask.size() == depth_mm.size());
  // cv::inRange converts its bounds to the image's type, then tests lo <= v && v <= hi.
  const float lo =
      static_cast<float>(std::max(low_mm, static_cast<double>(std::numeric_limits<float>::min())));
  const float hi = static_cast<float>(high_mm);
  out->create(depth_mm.size(), CV_8U);
  int x0 = depth_mm.cols, x1 = -1, y0 = -1, y1 = -1;
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* d = depth_mm.ptr<float>(y);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    std::uint8_t* o = out->ptr<std::uint8_t>(y);
    std::uint8_t any = 0;
    int x = 0;
#if CV_SIMD128
    {
      const cv::v_float32x4 vlo = cv::v_setall_f32(lo), vhi = cv::v_setall_f32(hi);
      const cv::v_uint8x16 zero = cv::v_setzero_u8();
      cv::v_uint8x16 acc = zero;
      auto in_band = [&](int i) {
        const cv::v_float32x4 v = cv::v_load(d + i);
        return cv::v_reinterpret_as_s32((v >= vlo) & (v <= vhi));  // -1 or 0 per lane
      };
      for (; x + 16 <= depth_mm.cols; x += 16) {
        // Signed saturating packs keep -1 and 0: 0xFF or 0 per pixel.
        const cv::v_int16x8 a = cv::v_pack(in_band(x), in_band(x + 4));
        const cv::v_int16x8 b = cv::v_pack(in_band(x + 8), in_band(x + 12));
        const cv::v_uint8x16 v =
            cv::v_reinterpret_as_u8(cv::v_pack(a, b)) & ~(cv::v_load(m + x) == zero);
        cv::v_store(o + x, v);
        acc = acc | v;
      }
      any = cv::v_check_any(acc) ? 255 : 0;
    }
#endif
    for (; x < depth_mm.cols; ++x) {
      const std::uint8_t v = m[x] != 0 && lo <= d[x] && d[x] <= hi ? 255 : 0;
      o[x] = v;
      any |= v;
    }
    if (any == 0) continue;
    if (y0 < 0) y0 = y;
    y1 = y;
    // Only columns left of the box so far (right of it) can widen it.
    for (int a = 0; a < x0; ++a)
      if (o[a] != 0) {
        x0 = a;
        break;
      }
    for (int b = depth_mm.cols - 1; b > x1; --b)
      if (o[b] != 0) {
        x1 = b;
        break;
      }
  }
  if (y0 < 0) return cv::Rect();
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

int CountInRect(const cv::Mat& mask, const cv::Rect& r) {
  const cv::Rect c = ClipRect(r, mask.cols, mask.rows);
  if (c.empty()) return 0;
  return cv::countNonZero(mask(c));
}

std::optional<MaxRectResult> MaxRect(const cv::Mat& mask, const cv::Rect& r, int w, int h,
                                     const cv::Point2d& prefer_centre) {
  CV_Assert(mask.type() == CV_8U);
  const cv::Rect c = ClipRect(r, mask.cols, mask.rows);
  if (c.empty() || w <= 0 || h <= 0) return std::nullopt;
  w = std::min(w, c.width);
  h = std::min(h, c.height);
  cv::Mat ones, integral;
  cv::min(mask(c), 1, ones);  // non-zero -> 1
  cv::integral(ones, integral, CV_32S);
  MaxRectResult best;
  double best_d2 = std::numeric_limits<double>::infinity();
  bool have = false;
  for (int y = 0; y + h <= c.height; ++y) {
    for (int x = 0; x + w <= c.width; ++x) {
      const int n = IntegralSum(integral, x, y, w, h);
      if (have && n < best.count) continue;
      const double dx = c.x + x + (w - 1) / 2.0 - prefer_centre.x;
      const double dy = c.y + y + (h - 1) / 2.0 - prefer_centre.y;
      const double d2 = dx * dx + dy * dy;
      if (!have || n > best.count || d2 < best_d2) {
        best.rect = cv::Rect(c.x + x, c.y + y, w, h);
        best.count = n;
        best_d2 = d2;
        have = true;
      }
    }
  }
  return best;
}

namespace {

template <typename Accept>
std::optional<Eigen::Vector3d> Mean3D(const cv::Mat& depth_mm, const CameraModel& camera,
                                      const cv::Rect& r, int min_pixels, Accept&& accept) {
  CV_Assert(depth_mm.type() == CV_32F);
  const cv::Rect c = ClipRect(r, depth_mm.cols, depth_mm.rows);
  double su = 0, sv = 0, sz = 0;
  long n = 0;
  for (int y = c.y; y < c.y + c.height; ++y) {
    const float* z = depth_mm.ptr<float>(y);
    double row_u = 0, row_z = 0;
    long row_n = 0;
    for (int x = c.x; x < c.x + c.width; ++x) {
      const float zz = z[x];
      if (zz > 0 && accept(x, y, zz)) {
        row_u += x * static_cast<double>(zz);
        row_z += zz;
        ++row_n;
      }
    }
    su += row_u;
    sv += y * row_z;
    sz += row_z;
    n += row_n;
  }
  if (n < min_pixels || n == 0) return std::nullopt;
  // mean of ((u - cx) z / fx, (v - cy) z / fy, z)
  return Eigen::Vector3d((su - camera.cx_px * sz) / (n * camera.fx_px),
                         (sv - camera.cy_px * sz) / (n * camera.fy_px), sz / n);
}

}  // namespace

std::optional<Eigen::Vector3d> Calc3DPos(const cv::Mat& depth_mm, const CameraModel& camera,
                                         const cv::Rect& r, const cv::Mat* mask, int min_pixels,
                                         const cv::Point& mask_origin) {
  if (mask == nullptr || mask->empty())
    return Mean3D(depth_mm, camera, r, min_pixels, [](int, int, float) { return true; });
  CV_Assert(mask->type() == CV_8U);
  // Only the part of r the mask covers can count.
  const cv::Rect covered = r & cv::Rect(mask_origin, mask->size());
  return Mean3D(depth_mm, camera, covered, min_pixels, [&](int x, int y, float) {
    return mask->at<std::uint8_t>(y - mask_origin.y, x - mask_origin.x) != 0;
  });
}

std::optional<Eigen::Vector3d> Calc3DPosInBand(const cv::Mat& depth_mm, const CameraModel& camera,
                                               const cv::Rect& r, double low_mm, double high_mm,
                                               int min_pixels) {
  const float lo = static_cast<float>(low_mm), hi = static_cast<float>(high_mm);
  return Mean3D(depth_mm, camera, r, min_pixels,
                [lo, hi](int, int, float z) { return z >= lo && z <= hi; });
}

}  // namespace heed
