// TrackerParams::Validate, RigGeometry::Validate and ToString(TrackReason).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "heed/tracker/geometry.h"
#include "heed/tracker/output.h"
#include "heed/tracker/params.h"

namespace heed {

namespace {

template <typename T>
[[noreturn]] void Fail(const char* type, const char* field, const T& value, const char* expected) {
  std::ostringstream os;
  os << type << "." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

struct Checker {
  const char* type;
  void Positive(const char* field, double v) const {
    if (!(v > 0) || !std::isfinite(v)) Fail(type, field, v, (std::string(field) + " > 0").c_str());
  }
  void NonNegative(const char* field, double v) const {
    if (!(v >= 0) || !std::isfinite(v))
      Fail(type, field, v, (std::string(field) + " >= 0").c_str());
  }
  void Rate(const char* field, double v) const {
    if (!(v > 0 && v <= 1)) Fail(type, field, v, ("0 < " + std::string(field) + " <= 1").c_str());
  }
  void Range(const char* field, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream e;
      e << lo << " <= " << field << " <= " << hi;
      Fail(type, field, v, e.str().c_str());
    }
  }
};

}  // namespace

void TrackerParams::Validate() const {
  const Checker c{"TrackerParams"};
  c.Range("motion_threshold_grey", motion_threshold_grey, 0, 254);
  c.Range("skin_hue_low_deg", skin_hue_low_deg, 0, 360);
  c.Range("skin_hue_high_deg", skin_hue_high_deg, 0, 360);
  c.Range("skin_sat_low", skin_sat_low, 0, 255);
  c.Range("skin_sat_high", skin_sat_high, skin_sat_low, 256);
  c.Range("skin_val_low", skin_val_low, 0, 255);
  c.Range("skin_val_high", skin_val_high, skin_val_low, 256);
  if (stereo_window_px < 5 || stereo_window_px > 255 || stereo_window_px % 2 == 0)
    Fail("TrackerParams", "stereo_window_px", stereo_window_px, "an odd size in 5..255");
  c.Range("stereo_disparities", stereo_disparities, 16, 256);
  c.Range("stereo_texture_threshold", stereo_texture_threshold, 0, 10000);
  c.Range("stereo_uniqueness_ratio", stereo_uniqueness_ratio, 0, 100);
  if (horopter_margin_px < 0 || 2 * horopter_margin_px >= stereo_disparities)
    Fail("TrackerParams", "horopter_margin_px", horopter_margin_px,
         "0 <= horopter_margin_px < stereo_disparities / 2");
  c.Range("horopter_default_offset_px", horopter_default_offset_px, 0, 1000);
  if (coarse_stereo_window_px < 5 || coarse_stereo_window_px > 255 ||
      coarse_stereo_window_px % 2 == 0)
    Fail("TrackerParams", "coarse_stereo_window_px", coarse_stereo_window_px,
         "an odd size in 5..255");
  if (face_cascade_path.empty())
    Fail("TrackerParams", "face_cascade_path", "\"\"", "the path of a Haar cascade XML file");
  c.Range("face_min_size_px", face_min_size_px, 1, 1000);
  c.Positive("face_min_relative_size", face_min_relative_size);
  if (!(face_max_relative_size >= face_min_relative_size) || !std::isfinite(face_max_relative_size))
    Fail("TrackerParams", "face_max_relative_size", face_max_relative_size,
         "face_max_relative_size >= face_min_relative_size");
  c.Range("face_max_upscale", face_max_upscale, 1, 16);
  c.Rate("alpha_v", alpha_v);
  c.Rate("alpha_m", alpha_m);
  c.Rate("alpha_f", alpha_f);
  c.Positive("head_width_mm", head_width_mm);
  c.Positive("head_height_mm", head_height_mm);
  c.NonNegative("search_border_mm", search_border_mm);
  c.Positive("invisible_timeout_s", invisible_timeout_s);
  c.NonNegative("face_try_interval_s", face_try_interval_s);
  c.Positive("skin_depth_band_mm", skin_depth_band_mm);
  c.NonNegative("depth_further_mm", depth_further_mm);
  c.NonNegative("depth_closer_mm", depth_closer_mm);
  c.Range("motion_pixels_min", motion_pixels_min, 0, 1e9);
  c.Range("min_depth_pixels", min_depth_pixels, 1, 1e9);
  c.Positive("explore_band_mm", explore_band_mm);
  c.Range("explore_match_threshold", explore_match_threshold, -1, 1);
  c.Positive("explore_min_depth_mm", explore_min_depth_mm);
  if (!(explore_max_depth_mm >= explore_min_depth_mm) || !std::isfinite(explore_max_depth_mm))
    Fail("TrackerParams", "explore_max_depth_mm", explore_max_depth_mm,
         "explore_max_depth_mm >= explore_min_depth_mm");
  c.Positive("explore_step_mm", explore_step_mm);
  c.Range("explore_depths_per_step", explore_depths_per_step, 0, 1000);
  c.Range("explore_side_margin_fraction", explore_side_margin_fraction, 0.01, 10);
  c.Range("explore_top_margin_fraction", explore_top_margin_fraction, 0.01, 10);
  c.Positive("gamma_face_s", gamma_face_s);
  c.Positive("gamma_motion_s", gamma_motion_s);
  c.NonNegative("beta_face_s", beta_face_s);
  c.NonNegative("beta_motion_s", beta_motion_s);
  c.NonNegative("beta_z_mm", beta_z_mm);
  c.NonNegative("beta_v_mm_s", beta_v_mm_s);
  c.NonNegative("merge_distance_mm", merge_distance_mm);
  c.Range("min_head_height_mm", min_head_height_mm, -1e6, 1e6);
  if (!(max_head_height_mm > min_head_height_mm) || !std::isfinite(max_head_height_mm))
    Fail("TrackerParams", "max_head_height_mm", max_head_height_mm,
         "max_head_height_mm > min_head_height_mm");
  c.Range("max_heads", max_heads, 1, 1000);
  c.Positive("eta_lat_mm_s", eta_lat_mm_s);
  c.Positive("eta_front_mm_s", eta_front_mm_s);
  c.Range("theta_face", theta_face, 0, 1);
  c.Range("interest_hysteresis", interest_hysteresis, 1, 100);
  c.Range("mu_motion", mu_motion, 0, 1);
  c.Range("mu_face", mu_face, 0, 1);
  c.Range("centre_band_fraction", centre_band_fraction, 0, 0.5);
}

void RigGeometry::Validate() const {
  const Checker c{"RigGeometry"};
  c.Range("base_height_mm", base_height_mm, 0, 1e5);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p_NoL_N_mm[i]) || std::abs(p_NoL_N_mm[i]) > 1e4) {
      std::ostringstream f;
      f << "p_NoL_N_mm[" << i << "]";
      Fail("RigGeometry", f.str().c_str(), p_NoL_N_mm[i], "a finite offset within 10 m");
    }
  }
}

const char* ToString(TrackReason reason) {
  switch (reason) {
    case TrackReason::kNone:
      return "none";
    case TrackReason::kInterested:
      return "interested";
    case TrackReason::kFallback:
      return "fallback";
  }
  return "unknown";
}

}  // namespace heed
