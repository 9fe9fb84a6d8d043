// TrackerParams (seed defaults, Validate), RigGeometry::Validate, ToString(TrackReason), and the
// Tracker constructor's errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/tracker/params.h"
#include "heed/tracker/tracker.h"

namespace heed {
namespace params_test {

using ::testing::HasSubstr;

std::string ValidateMessage(const TrackerParams& p) {
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Params, DefaultsAreTheSeedsValues) {
  const TrackerParams p;
  EXPECT_NO_THROW(p.Validate());
  EXPECT_EQ(p.motion_threshold_grey, 20);
  EXPECT_EQ(p.skin_hue_low_deg, 8);
  EXPECT_EQ(p.skin_hue_high_deg, 48);
  EXPECT_EQ(p.skin_sat_low, 65);
  EXPECT_EQ(p.skin_sat_high, 205);
  EXPECT_EQ(p.skin_val_low, 89);
  EXPECT_EQ(p.skin_val_high, 256);
  EXPECT_EQ(p.stereo_window_px, 11);
  EXPECT_EQ(p.stereo_disparities, 48);
  EXPECT_EQ(p.alpha_v, 0.05);
  EXPECT_EQ(p.alpha_m, 0.03);
  EXPECT_EQ(p.alpha_f, 0.3);
  EXPECT_EQ(p.head_width_mm, 140);
  EXPECT_EQ(p.head_height_mm, 168);
  EXPECT_EQ(p.search_border_mm, 66);
  EXPECT_EQ(p.invisible_timeout_s, 1.0);
  EXPECT_EQ(p.face_try_interval_s, 0.2);
  EXPECT_EQ(p.skin_depth_band_mm, 300);
  EXPECT_EQ(p.depth_further_mm, 70);
  EXPECT_EQ(p.depth_closer_mm, 200);
  EXPECT_EQ(p.motion_pixels_min, 20);
  EXPECT_EQ(p.explore_band_mm, 250);
  EXPECT_EQ(p.explore_match_threshold, 0.15);
  EXPECT_EQ(p.explore_min_depth_mm, 400);
  EXPECT_EQ(p.explore_max_depth_mm, 10000);
  EXPECT_EQ(p.explore_step_mm, 250);
  EXPECT_EQ(p.gamma_face_s, 20);
  EXPECT_EQ(p.gamma_motion_s, 7);
  EXPECT_EQ(p.beta_face_s, 5);
  EXPECT_EQ(p.beta_motion_s, 3);
  EXPECT_EQ(p.beta_z_mm, 300);
  EXPECT_EQ(p.beta_v_mm_s, 100);
  EXPECT_EQ(p.merge_distance_mm, 50);
  EXPECT_EQ(p.max_heads, 5);
  EXPECT_EQ(p.eta_lat_mm_s, 50);
  EXPECT_EQ(p.eta_front_mm_s, 20);
  EXPECT_EQ(p.theta_face, 0.5);
  EXPECT_EQ(p.interest_hysteresis, 2);
  EXPECT_EQ(p.mu_motion, 0.5);
  EXPECT_EQ(p.mu_face, 0.1);
  EXPECT_EQ(p.centre_band_fraction, 0.1);
}

TEST(Params, ValidateNamesTheFieldAndValue) {
  TrackerParams p;
  p.alpha_v = 1.5;
  EXPECT_EQ(ValidateMessage(p), "TrackerParams.alpha_v = 1.5: expected 0 < alpha_v <= 1");
  p = TrackerParams();
  p.stereo_window_px = 10;
  EXPECT_THAT(ValidateMessage(p), HasSubstr("TrackerParams.stereo_window_px = 10"));
  p = TrackerParams();
  p.head_width_mm = -3;
  EXPECT_THAT(ValidateMessage(p), HasSubstr("TrackerParams.head_width_mm = -3"));
  p = TrackerParams();
  p.max_head_height_mm = 500;
  EXPECT_THAT(ValidateMessage(p), HasSubstr("TrackerParams.max_head_height_mm = 500"));
  p = TrackerParams();
  p.face_cascade_path = "";
  EXPECT_THAT(ValidateMessage(p), HasSubstr("TrackerParams.face_cascade_path"));
  p = TrackerParams();
  p.horopter_margin_px = 30;
  EXPECT_THAT(ValidateMessage(p), HasSubstr("TrackerParams.horopter_margin_px = 30"));
  p = TrackerParams();
  p.skin_sat_high = 10;
  EXPECT_THAT(ValidateMessage(p), HasSubstr("TrackerParams.skin_sat_high = 10"));
  p = TrackerParams();
  p.alpha_f = std::nan("");
  EXPECT_THAT(ValidateMessage(p), HasSubstr("TrackerParams.alpha_f = nan"));
}

TEST(Params, RigGeometryValidate) {
  RigGeometry rig;
  EXPECT_NO_THROW(rig.Validate());
  rig.base_height_mm = -1;
  try {
    rig.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("RigGeometry.base_height_mm = -1"));
  }
  rig = RigGeometry();
  rig.p_NoL_N_mm.y() = std::nan("");
  EXPECT_THROW(rig.Validate(), std::invalid_argument);
}

TEST(Params, TrackReasonNames) {
  EXPECT_STREQ(ToString(TrackReason::kNone), "none");
  EXPECT_STREQ(ToString(TrackReason::kInterested), "interested");
  EXPECT_STREQ(ToString(TrackReason::kFallback), "fallback");
  EXPECT_STREQ(ToString(TrackReason::kGroup), "group");
}

TEST(Params, TrackerRejectsBadParamsAndMissingCascade) {
  TrackerParams p;
  p.alpha_m = 0;
  try {
    Tracker t(p, RigGeometry());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("TrackerParams.alpha_m = 0"));
  }
  p = TrackerParams();
  p.face_cascade_path = "/nonexistent/cascade.xml";
  try {
    Tracker t(p, RigGeometry());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/cascade.xml"));
  }
  RigGeometry rig;
  rig.base_height_mm = std::nan("");
  EXPECT_THROW(Tracker(TrackerParams(), rig), std::invalid_argument);
}

TEST(Params, TrackerIsMovable) {
  Tracker a{TrackerParams(), RigGeometry()};
  Tracker b(std::move(a));
  EXPECT_EQ(b.params().alpha_v, 0.05);
  EXPECT_EQ(b.rig().base_height_mm, 1200.0);
  EXPECT_TRUE(b.LastDebugImages().skin_mask.empty());
}

}  // namespace params_test
}  // namespace heed
