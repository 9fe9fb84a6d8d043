// The one list of TrackerParams fields (params_fields.h), and the profiles.
#include "heed/tracker/params_fields.h"

#include <sstream>
#include <stdexcept>

#include "heed/common/checked_number.h"

namespace heed {

namespace {

constexpr double kBig = 1e9;

}  // namespace

const std::vector<TrackerParamField>& TrackerParamFields() {
  using P = TrackerParams;
  using C = FieldCheck;
  static const std::vector<TrackerParamField> fields = {
#define F(name, ...) {#name, &P::name, __VA_ARGS__}
      F(profile, C::kNone),
      F(motion_threshold_grey, C::kRange, 0, 254),
      F(skin_hue_low_deg, C::kRange, 0, 360),
      F(skin_hue_high_deg, C::kRange, 0, 360),
      F(skin_sat_low, C::kRange, 0, 255),
      F(skin_sat_high, C::kNone),
      F(skin_val_low, C::kRange, 0, 255),
      F(skin_val_high, C::kNone),
      F(stereo_window_px, C::kNone),
      F(stereo_disparities, C::kRange, 16, 256),
      F(stereo_texture_threshold, C::kRange, 0, 10000),
      F(stereo_uniqueness_ratio, C::kRange, 0, 100),
      F(horopter_margin_px, C::kNone),
      F(horopter_default_offset_px, C::kRange, 0, 1000),
      F(coarse_stereo_window_px, C::kNone),
      F(stereo_pad_left, C::kNone),
      F(face_cascade_path, C::kNone),
      F(face_min_size_px, C::kRange, 1, 1000),
      F(face_min_relative_size, C::kPositive),
      F(face_max_relative_size, C::kNone),
      F(face_max_upscale, C::kRange, 1, 16),
      F(profile_faces, C::kNone),
      F(profile_cascade_path, C::kNone),
      F(profile_face_interval_s, C::kNonNegative),
      F(profile_face_min_size_px, C::kRange, 1, 1000),
      F(face_resolution_limit, C::kNone),
      F(face_min_expected_px, C::kRange, 0, 1000),
      F(blazeface_faces, C::kNone),
      F(blazeface_model_path, C::kNone),
      F(blazeface_min_score, C::kRange, 0, 1),
      F(blazeface_crop_faces, C::kRange, 1, 20),
      F(blazeface_max_turn, C::kNonNegative),
      F(blazeface_box_ratio, C::kRange, 0.25, 4),
      F(blazeface_box_shift, C::kRange, -1, 1),
      F(alpha_v, C::kRate),
      F(alpha_m, C::kRate),
      F(alpha_f, C::kRate),
      F(head_width_mm, C::kPositive),
      F(head_height_mm, C::kPositive),
      F(search_border_mm, C::kNonNegative),
      F(invisible_timeout_s, C::kPositive),
      F(face_try_interval_s, C::kNonNegative),
      F(skin_depth_band_mm, C::kPositive),
      F(depth_further_mm, C::kNonNegative),
      F(depth_closer_mm, C::kNonNegative),
      F(motion_pixels_min, C::kRange, 0, kBig),
      F(min_depth_pixels, C::kRange, 1, kBig),
      F(t2_skin_depth_mask, C::kNone),
      F(explore_band_mm, C::kPositive),
      F(explore_match_threshold, C::kRange, -1, 1),
      F(explore_min_depth_mm, C::kPositive),
      F(explore_max_depth_mm, C::kNone),
      F(explore_step_mm, C::kPositive),
      F(explore_depths_per_step, C::kRange, 0, 1000),
      F(explore_side_margin_fraction, C::kRange, 0.01, 10),
      F(explore_top_margin_fraction, C::kRange, 0.01, 10),
      F(gamma_face_s, C::kPositive),
      F(gamma_motion_s, C::kPositive),
      F(beta_face_s, C::kNonNegative),
      F(beta_motion_s, C::kNonNegative),
      F(beta_z_mm, C::kNonNegative),
      F(beta_v_mm_s, C::kNonNegative),
      F(merge_distance_mm, C::kNonNegative),
      F(merge_keeps_person, C::kNone),
      F(min_head_height_mm, C::kRange, -1e6, 1e6),
      F(max_head_height_mm, C::kNone),
      F(max_heads, C::kRange, 1, 1000),
      F(eta_lat_mm_s, C::kPositive),
      F(eta_front_mm_s, C::kPositive),
      F(theta_face, C::kRange, 0, 1),
      F(interest_front_abs, C::kNone),
      F(interest_hysteresis, C::kRange, 1, 100),
      F(mu_motion, C::kRange, 0, 1),
      F(mu_face, C::kRange, 0, 1),
      F(centre_band_fraction, C::kRange, 0, 0.5),
      F(head_shape_score, C::kNone),
      F(shape_below_crown, C::kNone),
      F(crown_drop_heights, C::kRange, 0, 10),
      F(shape_step_gate, C::kNone),
      F(shape_gate_mm, C::kPositive),
      F(shape_gate_min_age_s, C::kNonNegative),
      F(robust_prediction, C::kNone),
      F(max_head_speed_mm_s, C::kPositive),
      F(max_prediction_s, C::kPositive),
      F(interest_evidence, C::kNone),
      F(interest_min_age_s, C::kNonNegative),
      F(forgetting_per_second, C::kNone),
      F(tau_v_s, C::kPositive),
      F(tau_m_s, C::kPositive),
      F(interest_face_current, C::kNone),
      F(interest_face_hold, C::kNone),
      F(interest_face_hold_s, C::kNonNegative),
      F(stop_detector, C::kNone),
      F(stop_window_s, C::kRange, 0.05, 10),
      F(interest_fit_velocity, C::kNone),
      F(interest_fit_window_s, C::kRange, 0.1, 10),
      F(interest_fit_spread, C::kPositive),
      F(interest_fit_front, C::kNone),
      F(cover_gap_per_posture, C::kNone),
      F(cover_posture_mm, C::kPositive),
      F(interest_stop_hold, C::kNone),
      F(vhat_after_first_update, C::kNone),
      F(velocity_same_source, C::kNone),
      F(same_source_max_span_s, C::kRange, 0.05, 10),
      F(shape_face_offset, C::kNone),
      F(shape_face_offset_alpha, C::kRange, 0.01, 1),
      F(shape_face_offset_hold_s, C::kNonNegative),
      F(shape_face_offset_tolerance, C::kNonNegative),
      F(shape_face_raise_mm, C::kRange, -500, 500),
      F(moving_border_search_only, C::kNone),
      F(centre_lead, C::kNone),
      F(centre_lead_s, C::kRange, 0, 2),
      F(centre_lead_adapt, C::kNone),
      F(centre_lead_gain, C::kRange, 0, 2),
      F(centre_lead_adapt_min_rad_s, C::kRange, 0, 10),
      F(follow_hold, C::kNone),
      F(group_view, C::kNone),
      F(group_view_margin_fraction, C::kRange, 0, 0.45),
      F(busy_motion, C::kNone),
      F(busy_motion_fraction, C::kRange, 0, 1),
      F(busy_hold_s, C::kRange, 0, 10),
      F(busy_depth_band_mm, C::kRange, 0, 5000),
      F(busy_cover_mm, C::kRange, 0, 500),
      F(busy_resume, C::kNone),
      F(busy_front_motion, C::kNone),
      F(busy_front_fraction, C::kRange, 0, 1),
      F(busy_front_mm, C::kRange, 0, 5000),
      F(busy_front_heights, C::kRange, 0, 10),
      F(face_size_depth, C::kNone),
      F(face_width_ratio, C::kRange, 0.2, 5),
      F(face_depth_tolerance, C::kRange, 1.01, 10),
      F(reseat_wide_band, C::kNone),
      F(reseat_band_fraction, C::kRange, 0, 1),
      F(reseat_beyond_map, C::kNone),
      F(report_head_centre, C::kNone),
      F(head_box_width_mm, C::kPositive),
      F(head_box_height_mm, C::kPositive),
      F(walk_head_box, C::kNone),
      F(head_box_length_mm, C::kPositive),
      F(silhouette_box_from_top, C::kNone),
      F(silhouette_box_at_edge, C::kNone),
      F(lost_face_box_from_top, C::kNone),
      F(head_centre_raise_mm, C::kRange, -500, 500),
      F(head_centre_depth_mm, C::kRange, -500, 500),
      F(hide_unmeasured_heads, C::kNone),
      F(report_invisible_max_s, C::kNonNegative),
      F(hide_unmeasured_followed, C::kNone),
      F(background_heads, C::kNone),
      F(background_after_s, C::kPositive),
      F(background_memory_s, C::kNonNegative),
      F(background_depth_band_mm, C::kPositive),
      F(background_surface_test, C::kNone),
      F(surface_disparity_px, C::kNonNegative),
      F(explore_fast_unseen, C::kNone),
      F(explore_motion_depth, C::kNone),
      F(explore_motion_min_pixels, C::kRange, 1, kBig),
      F(explore_after_turn, C::kNone),
      F(explore_turn_fraction, C::kPositive),
      F(skin_exposure_relative, C::kNone),
      F(skin_exposure_ref, C::kRange, 1, 255),
      F(skin_val_min, C::kRange, 0, 255),
      F(skin_face_model, C::kNone),
      F(skin_model_sigma, C::kPositive),
      F(skin_model_seed_interval_s, C::kNonNegative),
      F(skin_candidate_hue_max_deg, C::kRange, 0, 360),
      F(skin_candidate_sat_min, C::kRange, 0, 255),
      F(skin_candidate_val_min, C::kRange, 0, 255),
      F(skin_seed_at_every_depth, C::kNone),
      F(seed_profile_faces, C::kNone),
      F(skin_seed_head_rate, C::kNone),
      F(seed_revisit_blobs, C::kNone),
      F(seed_face_counts, C::kNone),
      F(table_keeps_face_made, C::kNone),
      F(seed_revisit_nearest, C::kNone),
      F(seed_revisit_at_place, C::kNone),
      F(seed_revisit_chest, C::kNone),
      F(seed_revisit_up_heads, C::kRange, 0, 10),
      F(seed_revisit_s, C::kRange, 0, 60),
      F(seed_revisit_gap_s, C::kRange, 0, 10),
      F(seed_revisit_max, C::kRange, 1, 64),
      F(body_silhouette, C::kNone),
      F(silhouette_band_mm, C::kPositive),
      F(silhouette_body_min, C::kRange, 0, 1),
      F(silhouette_free_max, C::kRange, 0, 1),
      F(silhouette_confirm_s, C::kNonNegative),
      F(silhouette_interval, C::kNone),
      F(silhouette_interval_s, C::kNonNegative),
      F(walker_silhouette, C::kNone),
      F(walker_min_speed_mm_s, C::kNonNegative),
      F(walker_confirm_s, C::kNonNegative),
      F(walker_lose_s, C::kNonNegative),
      F(reidentify_heads, C::kNone),
      F(reid_memory_s, C::kNonNegative),
      F(reid_decide_s, C::kNonNegative),
      F(reid_min_similarity, C::kRange, 0, 1),
      F(reid_radius_mm, C::kNonNegative),
      F(reid_blind_s, C::kNonNegative),
      F(reid_height_tolerance_mm, C::kNonNegative),
      F(head_search, C::kNone),
      F(search_pan_max_deg, C::kRange, 0, 180),
      F(search_tilt_min_deg, C::kRange, -90, 0),
      F(search_tilt_max_deg, C::kRange, 0, 90),
      F(search_step_fraction, C::kRange, 0.1, 1),
      F(search_idle_s, C::kNonNegative),
      F(search_startup_cycle, C::kNone),
      F(search_dwell_s, C::kNonNegative),
      F(search_home_every, C::kRange, 1, 1000),
      F(search_home_dwell_s, C::kNonNegative),
      F(search_look_dwell_s, C::kNonNegative),
      F(search_motion_pixels, C::kNonNegative),
      F(search_hold_max_s, C::kNonNegative),
      F(search_lookahead_s, C::kRange, 0, 10),
      F(search_velocity_window_s, C::kPositive),
      F(search_follow_radius_mm, C::kNonNegative),
      F(search_memory_s, C::kNonNegative),
      F(search_look_face_s, C::kNonNegative),
      F(search_evidence_s, C::kNonNegative),
      F(search_grace_s, C::kNonNegative),
      F(search_explore_depths_per_step, C::kRange, 1, 1000),
      F(search_arrive_deg, C::kPositive),
      F(search_travel_timeout_s, C::kPositive),
#undef F
  };
  return fields;
}

const char* TrackerParamField::Kind() const {
  switch (member.index()) {
    case 0:
      return "double";
    case 1:
      return "int";
    case 2:
      return "bool";
    case 3:
      return "string";
    default:
      return "enum";
  }
}

const char* ToString(TrackerProfile profile) {
  return profile == TrackerProfile::kSeed ? "seed" : "heed";
}

std::optional<TrackerProfile> ParseTrackerProfile(const std::string& text) {
  if (text == "seed") return TrackerProfile::kSeed;
  if (text == "heed") return TrackerProfile::kHeed;
  return std::nullopt;
}

TrackerParams TrackerParams::ForProfile(TrackerProfile profile) {
  TrackerParams p;  // heed
  if (profile == TrackerProfile::kSeed) {
    p.profile = TrackerProfile::kSeed;
    p.hide_unmeasured_followed = false;
    p.head_shape_score = false;
    p.shape_below_crown = false;
    p.shape_step_gate = false;
    p.robust_prediction = false;
    p.interest_evidence = false;
    p.forgetting_per_second = false;
    p.stop_detector = false;
    p.interest_fit_velocity = false;
    p.interest_fit_front = false;
    p.cover_gap_per_posture = false;
    p.interest_stop_hold = false;
    p.vhat_after_first_update = false;
    p.velocity_same_source = false;
    p.shape_face_offset = false;
    p.moving_border_search_only = false;
    p.centre_lead = false;
    p.centre_lead_adapt = false;
    p.follow_hold = false;
    p.group_view = false;
    p.busy_motion = false;
    p.busy_resume = false;
    p.busy_front_motion = false;
    p.interest_face_current = false;
    p.interest_face_hold = false;
    p.profile_faces = false;
    p.face_resolution_limit = false;
    p.face_size_depth = false;
    p.report_head_centre = false;
    p.hide_unmeasured_heads = false;
    p.background_heads = false;
    p.background_surface_test = false;
    p.explore_fast_unseen = false;
    p.explore_motion_depth = false;
    p.explore_after_turn = false;
    p.head_search = false;
    p.skin_exposure_relative = false;
    p.skin_face_model = false;
    p.skin_seed_at_every_depth = false;
    p.seed_profile_faces = false;
    p.blazeface_faces = false;
    p.skin_seed_head_rate = false;
    p.seed_revisit_blobs = false;
    p.seed_face_counts = false;
    p.table_keeps_face_made = false;
    p.seed_revisit_nearest = false;
    p.seed_revisit_at_place = false;
    p.seed_revisit_chest = false;
    p.body_silhouette = false;
    p.silhouette_interval = false;
    p.walker_silhouette = false;
    p.walk_head_box = false;
    p.merge_keeps_person = false;
    p.silhouette_box_from_top = false;
    p.silhouette_box_at_edge = false;
    p.lost_face_box_from_top = false;
    p.search_startup_cycle = false;
    p.reseat_wide_band = false;
    p.reseat_beyond_map = false;
    p.reidentify_heads = false;
  }
  return p;
}

namespace {

[[noreturn]] void Bad(const TrackerParamOverride& o, const std::string& expected) {
  throw std::invalid_argument(o.where + ": tracker." + o.name + ": expected " + expected +
                              ", got \"" + o.value + "\"");
}

// The project's one checked conversion (heed/common/checked_number.h): finite, and for int
// fields whole and in int's range, so no value is ever cast out of range.
double ParseNumber(const TrackerParamOverride& o) {
  const std::optional<double> v = ParseFiniteIn(o.value);
  if (!v) Bad(o, "a number");
  return *v;
}

}  // namespace

void SetTrackerParam(const TrackerParamOverride& o, TrackerParams* params) {
  for (const TrackerParamField& f : TrackerParamFields()) {
    if (o.name != f.name) continue;
    if (auto m = std::get_if<double TrackerParams::*>(&f.member)) {
      params->** m = ParseNumber(o);
    } else if (auto mi = std::get_if<int TrackerParams::*>(&f.member)) {
      const std::optional<int> v = IntegerIn<int>(ParseNumber(o));
      if (!v) Bad(o, "an integer");
      params->** mi = *v;
    } else if (auto mb = std::get_if<bool TrackerParams::*>(&f.member)) {
      if (o.value == "true")
        params->** mb = true;
      else if (o.value == "false")
        params->** mb = false;
      else
        Bad(o, "true or false");
    } else if (auto ms = std::get_if<std::string TrackerParams::*>(&f.member)) {
      params->** ms = o.value;
    } else {
      const auto profile = ParseTrackerProfile(o.value);
      if (!profile) Bad(o, "seed or heed");
      *params = TrackerParams::ForProfile(*profile);
    }
    return;
  }
  throw std::invalid_argument(o.where + ": tracker." + o.name +
                              ": not a TrackerParams field (see "
                              "tracker/include/heed/tracker/params.h)");
}

TrackerParams MakeTrackerParams(const std::vector<TrackerParamOverride>& overrides,
                                std::optional<TrackerProfile> profile) {
  TrackerParams p;
  // The profile first (it resets every field), then the fields in order.
  if (profile) {
    p = TrackerParams::ForProfile(*profile);
  } else {
    for (const TrackerParamOverride& o : overrides)
      if (o.name == "profile") SetTrackerParam(o, &p);
  }
  std::string last_where = "tracker";
  for (const TrackerParamOverride& o : overrides) {
    last_where = o.where;
    if (o.name != "profile") SetTrackerParam(o, &p);
  }
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    // Name the override that set the field Validate rejects, else the last one.
    std::string where = last_where;
    const std::string what = e.what();
    for (const TrackerParamOverride& o : overrides)
      if (what.rfind("TrackerParams." + o.name + " ", 0) == 0) where = o.where;
    throw std::invalid_argument(where + ": tracker: " + what);
  }
  return p;
}

std::vector<std::pair<std::string, std::string>> TrackerParamsToStrings(const TrackerParams& p) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const TrackerParamField& f : TrackerParamFields()) {
    std::ostringstream v;
    v.precision(17);
    if (auto m = std::get_if<double TrackerParams::*>(&f.member))
      v << p.**m;
    else if (auto mi = std::get_if<int TrackerParams::*>(&f.member))
      v << p.**mi;
    else if (auto mb = std::get_if<bool TrackerParams::*>(&f.member))
      v << (p.**mb ? "true" : "false");
    else if (auto ms = std::get_if<std::string TrackerParams::*>(&f.member))
      v << p.**ms;
    else
      v << ToString(p.*std::get<TrackerProfile TrackerParams::*>(f.member));
    out.emplace_back(f.name, v.str());
  }
  return out;
}

}  // namespace heed
