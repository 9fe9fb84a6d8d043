#include "heed/cli/tracker_params_io.h"

#include <cmath>
#include <stdexcept>
#include <variant>

namespace heed::cli {

namespace {

using Field = std::variant<double TrackerParams::*, int TrackerParams::*>;

// Every numeric field of TrackerParams (params.h), by its C++ name.
const std::map<std::string, Field>& Fields() {
  static const std::map<std::string, Field> fields = {
#define HEED_FIELD(name) {#name, &TrackerParams::name}
      HEED_FIELD(motion_threshold_grey),
      HEED_FIELD(skin_hue_low_deg),
      HEED_FIELD(skin_hue_high_deg),
      HEED_FIELD(skin_sat_low),
      HEED_FIELD(skin_sat_high),
      HEED_FIELD(skin_val_low),
      HEED_FIELD(skin_val_high),
      HEED_FIELD(stereo_window_px),
      HEED_FIELD(stereo_disparities),
      HEED_FIELD(stereo_texture_threshold),
      HEED_FIELD(stereo_uniqueness_ratio),
      HEED_FIELD(horopter_margin_px),
      HEED_FIELD(horopter_default_offset_px),
      HEED_FIELD(coarse_stereo_window_px),
      HEED_FIELD(face_max_relative_size),
      HEED_FIELD(face_max_upscale),
      HEED_FIELD(explore_side_margin_fraction),
      HEED_FIELD(explore_top_margin_fraction),
      HEED_FIELD(face_min_size_px),
      HEED_FIELD(face_min_relative_size),
      HEED_FIELD(alpha_v),
      HEED_FIELD(alpha_m),
      HEED_FIELD(alpha_f),
      HEED_FIELD(head_width_mm),
      HEED_FIELD(head_height_mm),
      HEED_FIELD(search_border_mm),
      HEED_FIELD(invisible_timeout_s),
      HEED_FIELD(face_try_interval_s),
      HEED_FIELD(skin_depth_band_mm),
      HEED_FIELD(depth_further_mm),
      HEED_FIELD(depth_closer_mm),
      HEED_FIELD(motion_pixels_min),
      HEED_FIELD(min_depth_pixels),
      HEED_FIELD(explore_band_mm),
      HEED_FIELD(explore_match_threshold),
      HEED_FIELD(explore_min_depth_mm),
      HEED_FIELD(explore_max_depth_mm),
      HEED_FIELD(explore_step_mm),
      HEED_FIELD(explore_depths_per_step),
      HEED_FIELD(gamma_face_s),
      HEED_FIELD(gamma_motion_s),
      HEED_FIELD(beta_face_s),
      HEED_FIELD(beta_motion_s),
      HEED_FIELD(beta_z_mm),
      HEED_FIELD(beta_v_mm_s),
      HEED_FIELD(merge_distance_mm),
      HEED_FIELD(min_head_height_mm),
      HEED_FIELD(max_head_height_mm),
      HEED_FIELD(max_heads),
      HEED_FIELD(eta_lat_mm_s),
      HEED_FIELD(eta_front_mm_s),
      HEED_FIELD(theta_face),
      HEED_FIELD(interest_hysteresis),
      HEED_FIELD(mu_motion),
      HEED_FIELD(mu_face),
      HEED_FIELD(centre_band_fraction),
#undef HEED_FIELD
  };
  return fields;
}

}  // namespace

std::vector<std::string> TrackerParamNames() {
  std::vector<std::string> names;
  for (const auto& [name, field] : Fields()) names.push_back(name);
  return names;
}

void ApplyTrackerOverrides(const std::map<std::string, double>& overrides, const std::string& where,
                           TrackerParams* params) {
  for (const auto& [name, value] : overrides) {
    const auto it = Fields().find(name);
    if (it == Fields().end()) {
      throw std::invalid_argument(where + ": tracker." + name +
                                  ": not a TrackerParams field (see "
                                  "tracker/include/heed/tracker/params.h)");
    }
    if (std::holds_alternative<int TrackerParams::*>(it->second)) {
      if (value != std::floor(value)) {
        throw std::invalid_argument(where + ": tracker." + name + ": expected an integer, got " +
                                    std::to_string(value));
      }
      params->*std::get<int TrackerParams::*>(it->second) = static_cast<int>(value);
    } else {
      params->*std::get<double TrackerParams::*>(it->second) = value;
    }
  }
  try {
    params->Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": tracker: " + e.what());
  }
}

}  // namespace heed::cli
