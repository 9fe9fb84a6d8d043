// The heed profile's switches (params.h, tracker/README.md "Profiles"), each against the seed
// profile on synthetic scenes whose heads stand on a neck and a torso.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "heed/tracker/head_state.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace heed_profile_test {

using testing::DepthSource;

TrackerParams Seed() { return TrackerParams::ForProfile(TrackerProfile::kSeed); }
// The heed profile reporting T itself: these tests measure T against the synthetic head
// (report_head_centre is tested on its own below). Their people stand without swaying, many
// without a face for seconds, which background_heads takes for background (background_test).
TrackerParams Heed() {
  TrackerParams p = TrackerParams::ForProfile(TrackerProfile::kHeed);
  p.report_head_centre = false;
  p.background_heads = false;
  return p;
}

testing::Scene StandingPerson(const Eigen::Vector3d& head_mm, bool skin_shirt) {
  testing::Scene scene;
  scene.background_z_mm = 3500;
  testing::SceneHead h;
  h.centre_mm = head_mm;
  h.body = true;
  if (skin_shirt) h.torso_bgr = cv::Vec3b(90, 135, 195);  // H 23 deg, S 138, V 195: skin
  scene.heads.push_back(h);
  return scene;
}

// Frames of a still scene; no face is ever found (the synthetic discs are not faces), so every
// F_rect comes from J. Returns the median vertical error (T_y - true y, mm; > 0: below) of the
// head state over the last half of the frames, and whether one head was followed throughout.
struct StillRun {
  double median_dy_mm = 0.0;
  int heads_at_end = 0;
};
StillRun RunStill(const TrackerParams& p, const testing::Scene& scene, int frames, double dt) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  std::vector<double> dy;
  StillRun r;
  for (int i = 0; i < frames; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * dt, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    r.heads_at_end = static_cast<int>(out.heads.size());
    if (i >= frames / 2 && !out.heads.empty())
      dy.push_back(out.heads[0].p_LoH_L_mm.y() - scene.heads[0].centre_mm.y());
  }
  if (!dy.empty()) {
    std::nth_element(dy.begin(), dy.begin() + dy.size() / 2, dy.end());
    r.median_dy_mm = dy[dy.size() / 2];
  }
  return r;
}

// head_shape_score: the seed's maxRect counts pixels of J, so on a person in a skin-coloured
// shirt its F_rect slides down onto the chest; the shape score keeps it on the head.
TEST(HeedProfile, HeadShapeScoreKeepsTheHeadStateOnASkinShirtedHead) {
  const testing::Scene scene = StandingPerson({0, -150, 1600}, /*skin_shirt=*/true);
  const StillRun seed = RunStill(Seed(), scene, 60, 1 / 15.0);
  const StillRun heed = RunStill(Heed(), scene, 60, 1 / 15.0);
  ASSERT_GE(heed.heads_at_end, 1);
  std::printf("skin shirt: seed %.1f mm, heed %.1f mm\n", seed.median_dy_mm, heed.median_dy_mm);
  // Measured: seed 58 mm low, heed 37 mm (the rest comes from the final searchRect/K average,
  // which still holds the neck).
  EXPECT_LT(std::abs(heed.median_dy_mm), 45.0) << "heed";
  EXPECT_GT(seed.median_dy_mm, heed.median_dy_mm + 15.0) << "seed";
  // Only the switch differs.
  TrackerParams seed_with_shape = Seed();
  seed_with_shape.head_shape_score = true;
  EXPECT_LT(std::abs(RunStill(seed_with_shape, scene, 60, 1 / 15.0).median_dy_mm), 45.0);
}

TEST(HeedProfile, HeadShapeScoreOnABlueShirt) {
  const testing::Scene scene = StandingPerson({100, -150, 1800}, /*skin_shirt=*/false);
  const StillRun seed = RunStill(Seed(), scene, 60, 1 / 15.0);
  const StillRun heed = RunStill(Heed(), scene, 60, 1 / 15.0);
  ASSERT_GE(heed.heads_at_end, 1);
  std::printf("blue shirt: seed %.1f mm, heed %.1f mm\n", seed.median_dy_mm, heed.median_dy_mm);
  // Measured: seed 52 mm low, heed 36 mm.
  EXPECT_LT(std::abs(heed.median_dy_mm), std::abs(seed.median_dy_mm) - 10.0);
  EXPECT_LT(std::abs(heed.median_dy_mm), 45.0);
}

// shape_step_gate: a person stands still, then, from one frame to the next, their head and body
// stand 120 mm to the side (as a search rectangle that catches skin-coloured furniture beside a
// head sees it). Returns whether the state was measured on that frame, and how far it moved.
struct JumpRun {
  bool updated_at_jump = false;
  double moved_mm = 0.0;
};
JumpRun RunSideJump(const TrackerParams& p) {
  const testing::Scene before = StandingPerson({0, -100, 2000}, /*skin_shirt=*/false);
  const testing::Scene after = StandingPerson({120, -100, 2000}, /*skin_shirt=*/false);
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  JumpRun r;
  double x_before = 0.0;
  for (int i = 0; i <= 30; ++i) {
    StereoFrame f = testing::MakeFrame(cam, i < 30 ? before : after, i / 15.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    if (out.heads.empty()) continue;
    if (i == 29) x_before = out.heads[0].p_LoH_L_mm.x();
    if (i == 30) {
      r.updated_at_jump = out.heads[0].updated;
      r.moved_mm = out.heads[0].p_LoH_L_mm.x() - x_before;
    }
  }
  return r;
}

TEST(HeedProfile, ShapeStepGateTakesNoOneFrameJumpAcrossTheRay) {
  TrackerParams without = Heed();
  without.shape_step_gate = false;
  const JumpRun off = RunSideJump(without);
  const JumpRun on = RunSideJump(Heed());
  std::printf("jump: without updated %d moved %.0f mm; with updated %d moved %.0f mm\n",
              off.updated_at_jump, off.moved_mm, on.updated_at_jump, on.moved_mm);
  EXPECT_TRUE(off.updated_at_jump);
  EXPECT_GT(off.moved_mm, 100.0);
  EXPECT_FALSE(on.updated_at_jump);
  EXPECT_LT(std::abs(on.moved_mm), 20.0);
}

// Known faces at the head, then one detection 80 mm above it: the seed turns the jump into a
// velocity of about 80 mm / dt; heed treats it as a relocation and keeps V bounded.
struct RelocationRun {
  double v_after_jump_mm_s = 0.0;
  bool followed_after = false;
};
RelocationRun RunRelocation(const TrackerParams& p) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const testing::Scene scene = StandingPerson(head, false);
  const double dt = 1 / 15.0;
  RelocationRun r;
  std::optional<int> id;
  for (int i = 0; i < 45; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * dt, DepthSource::kDepth);
    // The face box 80 mm above the head on frames 20-22 (one face try falls in them), else at
    // the head.
    const bool jump = i >= 20 && i <= 22;
    const Eigen::Vector3d face = jump ? Eigen::Vector3d(head + Eigen::Vector3d(0, -80, 0)) : head;
    const auto box = FaceRect(cam, face, 140, 168);
    f.known_faces = std::vector<KnownFace>{{*box}};
    const TrackerOutput out = tracker.Step(f);
    if (out.heads.empty()) continue;
    if (!id) id = out.heads[0].id;
    for (const HeadReport& h : out.heads) {
      if (h.id != *id) continue;
      if (h.face_found && jump) r.v_after_jump_mm_s = h.v_L_mm_s.norm();
      if (i == 44) r.followed_after = (h.p_LoH_L_mm - head).norm() < 100.0;
    }
  }
  return r;
}

TEST(HeedProfile, RobustPredictionTreatsARelocationAsNoMotion) {
  const RelocationRun seed = RunRelocation(Seed());
  const RelocationRun heed = RunRelocation(Heed());
  EXPECT_GT(seed.v_after_jump_mm_s, 400.0);
  EXPECT_LT(heed.v_after_jump_mm_s, 200.0);
  EXPECT_TRUE(heed.followed_after);
}

// velocity_same_source: a person standing still at 1.4 m whose detected face box sits
// `face_up_mm` above the head (as the cascade's box sits on the face, not on the skin blob the
// shape score finds), so every face try places T higher than the frames between. Over the last
// 4 s of 6: the largest lateral V-hat and the fraction of frames interested.
struct StandingRun {
  double max_lateral_v_hat_mm_s = 0.0;
  double interested_fraction = 0.0;
};
StandingRun RunStandingWithOffsetFace(const TrackerParams& p, double face_up_mm, double dt) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1400);
  const testing::Scene scene = StandingPerson(head, false);
  StandingRun r;
  int frames = 0, interested = 0;
  for (int i = 0; i * dt < 6.0; ++i) {
    const double t = i * dt;
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    const Eigen::Vector3d face = head + Eigen::Vector3d(0, -face_up_mm, 0);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, face, 140, 168)}};
    const TrackerOutput out = tracker.Step(f);
    if (t < 2.0) continue;
    ++frames;
    if (out.interested_id) ++interested;
    for (const HeadReport& h : out.heads)
      r.max_lateral_v_hat_mm_s =
          std::max(r.max_lateral_v_hat_mm_s, std::hypot(h.v_hat_L_mm_s.x(), h.v_hat_L_mm_s.y()));
  }
  r.interested_fraction = frames > 0 ? static_cast<double>(interested) / frames : 0.0;
  return r;
}

TEST(HeedProfile, VelocitySameSourceTakesNoFaceOffsetForMotion) {
  // shape_face_offset removes the offset itself (T between face tries stays where the face
  // places it): off here, so the velocity's own remedy is what is measured.
  TrackerParams on = Heed();
  on.velocity_same_source = true;  // off by default (tracker/README.md)
  on.shape_face_offset = false;
  TrackerParams off = on;
  off.velocity_same_source = false;
  for (double dt : {1 / 15.0, 1 / 30.0}) {
    const StandingRun with = RunStandingWithOffsetFace(on, 70.0, dt);
    const StandingRun without = RunStandingWithOffsetFace(off, 70.0, dt);
    const StandingRun aligned = RunStandingWithOffsetFace(off, 0.0, dt);
    const StandingRun offset_only = RunStandingWithOffsetFace(Heed(), 70.0, dt);
    std::printf("dt %.3f: face 70 mm up, shape_face_offset alone: max lateral V-hat %.0f mm/s\n",
                dt, offset_only.max_lateral_v_hat_mm_s);
    EXPECT_LT(offset_only.max_lateral_v_hat_mm_s, 0.1 * Heed().eta_lat_mm_s);
    std::printf(
        "dt %.3f: face 70 mm up: max lateral V-hat %.0f mm/s, interested %.2f (off: %.0f mm/s, "
        "%.2f); face on the head, off: %.0f mm/s, %.2f\n",
        dt, with.max_lateral_v_hat_mm_s, with.interested_fraction, without.max_lateral_v_hat_mm_s,
        without.interested_fraction, aligned.max_lateral_v_hat_mm_s, aligned.interested_fraction);
    // Without the switch the offset alone moves V-hat of a head that stands still by most of
    // eta_lat after every face try (measured 39 and 45 mm/s; the simulator's faces, whose box
    // moves T by about 12 mm, gave 150-180 mm/s at 1.4 m), with it V-hat stays where a face on
    // the head leaves it.
    EXPECT_GT(without.max_lateral_v_hat_mm_s, 0.5 * Heed().eta_lat_mm_s);
    EXPECT_LT(with.max_lateral_v_hat_mm_s, 0.1 * Heed().eta_lat_mm_s);
    EXPECT_LT(with.max_lateral_v_hat_mm_s, aligned.max_lateral_v_hat_mm_s + 5.0);
    EXPECT_GE(with.interested_fraction, 0.99);
  }
}

// moving_border_search_only: a person standing still at 1.4 m, measured 2 s with the unit still,
// then 1 s of the same images flagged as taken while it moves (b doubled). The head state's
// vertical shift (mm, > 0: down) between the two.
double DropWhileMoving(const TrackerParams& p) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -60, 1400);
  const testing::Scene scene = StandingPerson(head, false);
  const double dt = 1 / 15.0;
  double still_y = 0.0, moving_y = 0.0;
  for (int i = 0; i * dt < 3.0; ++i) {
    const double t = i * dt;
    PanTiltState pt;
    pt.moving = t >= 2.0;
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth, pt);
    f.known_faces = std::vector<KnownFace>{};  // every F_rect from J: no face relocation
    const TrackerOutput out = tracker.Step(f);
    if (out.heads.empty()) continue;
    (pt.moving ? moving_y : still_y) = out.heads[0].p_LoH_L_mm.y();
  }
  return moving_y - still_y;
}

TEST(HeedProfile, MovingBorderSearchOnlyKeepsTWhereItIsWhileTheUnitMoves) {
  TrackerParams off = Heed();
  off.moving_border_search_only = false;
  const double with = DropWhileMoving(Heed());
  const double without = DropWhileMoving(off);
  std::printf("T while the unit moves: %.1f mm lower (off: %.1f mm)\n", with, without);
  EXPECT_LT(std::abs(with), 3.0);
  EXPECT_GT(without, 10.0);
}

// busy_motion: a person facing the robot at 1.8 m raises a hand (a skin disc 80 mm across) from
// 450 to 150 mm below the head at 0.5 m/s from 3 s on, `hand_dz_mm` nearer (< 0) or farther
// than the head. The time from 3 s to the first frame not interested (99: never before 4 s).
double InterestLostAfterHand(const TrackerParams& p, double hand_dz_mm) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const double dt = 1 / 15.0;
  bool interested_before = false;
  for (int i = 0; i * dt < 4.0; ++i) {
    const double t = i * dt;
    testing::Scene scene = StandingPerson(head, false);
    if (t >= 3.0) {
      testing::SceneHead hand;
      const double rise = std::min(300.0, 500.0 * (t - 3.0));
      hand.centre_mm = head + Eigen::Vector3d(120, 450 - rise, hand_dz_mm);
      hand.semi_x_mm = hand.semi_y_mm = 40;
      scene.heads.push_back(hand);
    }
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, head, 140, 168)}};
    const bool interested = tracker.Step(f).interested_id.has_value();
    if (t > 2.5 && t < 3.0) interested_before = interested;
    if (t >= 3.0 && !interested) return interested_before ? t - 3.0 : -1.0;
  }
  return interested_before ? 99.0 : -1.0;
}

// busy_motion, something held before the face: the hand rises from 3 s as above, then a glass
// (a grey disc 130 mm across, 120 mm before the mouth: it pulls T about 20 mm nearer, as the
// simulator's glass does) is held there from 3.6 to 6 s, while the face is still found. The seconds
// of interest from 3 s to 6 s, and from 6.5 s to 8 s (the glass lowered and out of the view).
struct HeldRun {
  double while_held_s = 0.0, after_s = 0.0;
  double back_after_s = 99.0;  ///< from 6 s (the glass gone) to the first frame interested
  bool busy_reported = false;  ///< a HeadReport said busy while the glass was held
  bool busy_before = false;    ///< ... or before the hand rose (it must not)
};
// `face_hidden`: the face is not found while the glass is held (the glass covers it).
HeldRun InterestWithGlassHeld(const TrackerParams& p, bool face_hidden = false) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const double dt = 1 / 15.0;
  HeldRun r;
  for (int i = 0; i * dt < 8.0; ++i) {
    const double t = i * dt;
    testing::Scene scene = StandingPerson(head, false);
    if (t >= 3.0 && t < 3.6) {
      testing::SceneHead hand;
      hand.centre_mm = head + Eigen::Vector3d(60, 450 - 500 * (t - 3.0), -150);
      hand.semi_x_mm = hand.semi_y_mm = 40;
      scene.heads.push_back(hand);
    } else if (t >= 3.6 && t < 6.0) {
      testing::SceneHead glass;
      glass.centre_mm = head + Eigen::Vector3d(0, 50, -120);
      glass.semi_x_mm = glass.semi_y_mm = 65;
      glass.bgr = cv::Vec3b(160, 160, 160);
      scene.heads.push_back(glass);
    }
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    if (!(face_hidden && t >= 3.6 && t < 6.0))
      f.known_faces->push_back({*FaceRect(cam, head, 140, 168)});
    const TrackerOutput out = tracker.Step(f);
    const bool interested = out.interested_id.has_value();
    for (const HeadReport& h : out.heads) {
      if (h.busy && t >= 3.0 && t < 6.0) r.busy_reported = true;
      if (h.busy && t < 3.0) r.busy_before = true;
    }
    if (interested && t >= 3.0 && t < 6.0) r.while_held_s += dt;
    if (interested && t >= 6.5) r.after_s += dt;
    if (interested && t >= 6.0 && r.back_after_s == 99.0) r.back_after_s = t - 6.0;
  }
  return r;
}

// cover_gap_per_posture: a person facing the robot at 2.2 m sits down from 3 s: the head (and
// the body under it) drops 350 mm in 0.6 s, which busy_motion takes for hands at work, and
// seated something nearer lies below the chin (a grey disc 80 mm before the face, as the
// simulator's seated pose brings the shoulders forward), so T lies nearer T'' than the gap
// learnt standing. Returns the seconds of interest from 5 s to 8 s (the person seated and
// still, the face found).
double InterestSeated(const TrackerParams& p) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const double dt = 1 / 15.0;
  double interested_s = 0.0;
  for (int i = 0; i * dt < 8.0; ++i) {
    const double t = i * dt;
    const double drop_mm = 350.0 * std::clamp((t - 3.0) / 0.6, 0.0, 1.0);
    const Eigen::Vector3d head(0, -100 + drop_mm, 2200);
    testing::Scene scene = StandingPerson(head, false);
    if (t >= 3.6) {
      testing::SceneHead front;
      front.centre_mm = head + Eigen::Vector3d(0, 110, -80);
      front.semi_x_mm = 60;
      front.semi_y_mm = 40;
      front.bgr = cv::Vec3b(160, 160, 160);
      scene.heads.push_back(front);
    }
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, head, 140, 168)}};
    if (tracker.Step(f).interested_id && t >= 5.0) interested_s += dt;
  }
  return interested_s;
}

TEST(HeedProfile, CoverGapPerPostureAttendsAPersonWhoSatDown) {
  TrackerParams off = Heed();
  off.cover_gap_per_posture = false;
  const double with = InterestSeated(Heed());
  const double without = InterestSeated(off);
  std::printf("seated from 3.6 s: %.2f s of interest in 5-8 s (off: %.2f s)\n", with, without);
  EXPECT_GE(with, 2.5);
  EXPECT_LE(without, 0.5);
}

// busy_resume: the glass covers the face (no face found from 3.6 to 6 s, so the run of faces
// ends); when it is lowered, the face is back. The drinker, whose interest the busy took, is
// attended again once the busy ends (busy_hold_s after the glass left), without waiting
// interest_face_hold_s for the returning face; without the switch the face must be held first.
// The head reports busy while it is, and not before the hand rises.
TEST(HeedProfile, BusyResumeAttendsTheDrinkerAgainWhenTheFaceReturns) {
  TrackerParams off = Heed();
  off.busy_resume = false;
  const HeldRun with = InterestWithGlassHeld(Heed(), /*face_hidden=*/true);
  const HeldRun without = InterestWithGlassHeld(off, /*face_hidden=*/true);
  std::printf("face covered 3.6-6 s: attended again %.2f s after the glass left (off: %.2f s)\n",
              with.back_after_s, without.back_after_s);
  EXPECT_LE(with.while_held_s, 0.5);
  EXPECT_GE(without.back_after_s, Heed().interest_face_hold_s);
  EXPECT_LE(with.back_after_s, Heed().busy_hold_s + 0.3);
  EXPECT_LE(with.back_after_s, without.back_after_s - 0.2);
  EXPECT_TRUE(with.busy_reported);
  EXPECT_FALSE(with.busy_before);
  TrackerParams no_busy = Heed();
  no_busy.busy_motion = false;
  EXPECT_FALSE(InterestWithGlassHeld(no_busy, true).busy_reported);  // never busy without it
}

TEST(HeedProfile, BusyMotionLastsWhileSomethingIsHeldBeforeTheFace) {
  TrackerParams off = Heed();
  off.busy_motion = false;
  const HeldRun with = InterestWithGlassHeld(Heed());
  const HeldRun without = InterestWithGlassHeld(off);
  std::printf("glass held 3.6-6 s: %.2f s of interest while held, %.2f s after (off: %.2f, %.2f)\n",
              with.while_held_s, with.after_s, without.while_held_s, without.after_s);
  // busy_cover_mm 500: never covered, so busy ends busy_hold_s after the hand stopped.
  TrackerParams no_cover = Heed();
  no_cover.busy_cover_mm = 500;
  const HeldRun uncovered = InterestWithGlassHeld(no_cover);
  std::printf("without the cover test: %.2f s of interest while held\n", uncovered.while_held_s);
  EXPECT_LE(with.while_held_s, 0.5);
  EXPECT_GT(uncovered.while_held_s, with.while_held_s + 0.5);
  EXPECT_GT(without.while_held_s, 1.0);
  EXPECT_GE(with.after_s, 1.0);  // attended again once the glass is gone
}

TEST(HeedProfile, BusyMotionEndsInterestWhenAHandRisesBelowTheFace) {
  TrackerParams two_frames = Heed();  // busy_motion's own rule
  two_frames.busy_front_motion = false;
  TrackerParams off = two_frames;
  off.busy_motion = false;
  const double with = InterestLostAfterHand(two_frames, -200);
  const double without = InterestLostAfterHand(off, -200);
  const double far_behind = InterestLostAfterHand(Heed(), 1200);
  std::printf("hand rising: interest lost %.2f s after it starts (off: %.2f; 1.2 m behind: %.2f)\n",
              with, without, far_behind);
  EXPECT_GE(with, 0.1);  // two frames of motion, not one
  EXPECT_LE(with, 0.5);  // measured 0.40 s: the hand enters the region 0.15 s in
  EXPECT_EQ(without, 99.0);
  EXPECT_EQ(far_behind, 99.0);  // motion at another depth is someone else's
}

// busy_front_motion: the hand of InterestLostAfterHand 250 mm before the face (before the body:
// the synthetic torso is 40 mm behind the head's centre) ends the interest on the first frame its
// motion covers the region; at the body's depth (the hand 0 mm before the head's centre, 40 mm
// before the torso) the switch changes nothing.
TEST(HeedProfile, BusyFrontMotionTellsAHandBeforeTheBodyOnOneFrame) {
  TrackerParams off = Heed();
  off.busy_front_motion = false;
  const double dt = 1 / 15.0;
  const double before = InterestLostAfterHand(Heed(), -250);
  const double before_off = InterestLostAfterHand(off, -250);
  const double at_body = InterestLostAfterHand(Heed(), 0);
  const double at_body_off = InterestLostAfterHand(off, 0);
  std::printf(
      "hand 250 mm before the face: interest lost %.2f s in (off: %.2f); at the body's "
      "depth %.2f s (off: %.2f)\n",
      before, before_off, at_body, at_body_off);
  ASSERT_LT(before_off, 99.0);
  // The hand starts 450 mm under the head's centre: inside this region (2.5 head heights under
  // the chin) from its first frame, below busy_motion's (1.5) until 0.15 s in. Measured: 0.07 s
  // (the frame after it appeared), 0.40 s without the switch.
  EXPECT_LE(before, 2 * dt + 1e-9);
  EXPECT_LE(before, before_off - dt + 1e-9);
  EXPECT_EQ(at_body, at_body_off);
}

// busy_front_motion, one frame of a jump: a grey patch (a pose that changed between two frames
// and stays) appears about 170 mm under the chin at 3 s, so one frame shows motion. At the body's
// depth it is not busy (busy_motion asks two frames); before the body it is, as a hand would be.
bool BusyAfterOneFrameFlash(const TrackerParams& p, double dz_mm) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const double dt = 1 / 15.0;
  bool busy = false;
  for (int i = 0; i * dt < 4.0; ++i) {
    const double t = i * dt;
    testing::Scene scene = StandingPerson(head, false);
    if (t >= 3.0 - dt / 2) {
      testing::SceneHead patch;
      patch.centre_mm = head + Eigen::Vector3d(120, 250, dz_mm);
      patch.semi_x_mm = patch.semi_y_mm = 60;
      patch.bgr = cv::Vec3b(230, 230, 230);
      scene.heads.push_back(patch);
    }
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, head, 140, 168)}};
    for (const HeadReport& h : tracker.Step(f).heads) busy = busy || h.busy;
  }
  return busy;
}

TEST(HeedProfile, BusyFrontMotionIgnoresAOneFrameJumpAtTheBodysDepth) {
  TrackerParams off = Heed();
  off.busy_front_motion = false;
  EXPECT_FALSE(BusyAfterOneFrameFlash(Heed(), 40));   // at the torso
  EXPECT_TRUE(BusyAfterOneFrameFlash(Heed(), -300));  // before it
  EXPECT_FALSE(BusyAfterOneFrameFlash(off, -300));    // busy_motion alone asks two frames
}

// busy_motion at the image's bottom edge: a still person facing the robot whose head sits so
// low in the view that faceRect(T) reaches the bottom row, so the region below it is clipped to
// nothing. An empty region shows no motion: the head is never busy (it was on every still frame)
// and gains the interest status. The head is placed at several heights around that row (T moves
// by a few pixels with the clipped search region); at least one run has faceRect(T) on the edge.
TEST(HeedProfile, BusyMotionAnEmptyRegionBelowTheHeadIsNotBusy) {
  const CameraModel cam;
  const double dt = 1 / 15.0;
  const double z = 1800;
  int at_edge = 0, busy = 0, interested_at_edge = 0;
  // The head's centre row: faceRect(head) 54 px high ends 8 to 1 rows above the bottom edge
  // (lower, the face is not found and nobody is interested anyway).
  for (double v = 205; v <= 212; v += 1.0) {
    Tracker tracker(Heed(), RigGeometry());
    const Eigen::Vector3d head(0, (v - cam.cy_px) * z / cam.fy_px, z);
    const testing::Scene scene = StandingPerson(head, false);
    bool edge = false, interested = false;
    for (int i = 0; i * dt < 2.5; ++i) {
      StereoFrame f = testing::MakeFrame(cam, scene, i * dt, DepthSource::kDepth);
      f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, head, 140, 168)}};
      const TrackerOutput out = tracker.Step(f);
      for (const HeadReport& h : out.heads) {
        const bool on_edge = h.face_rect_px.y + h.face_rect_px.height >= cam.height_px;
        edge = edge || on_edge;
        if (h.busy) ++busy;
      }
      if (i * dt > 2.0 && out.interested_id) interested = true;
    }
    if (edge) ++at_edge;
    if (edge && interested) ++interested_at_edge;
  }
  // Measured: 2 of the 8 heights reach the edge; before the fix both were busy on every frame
  // (72 busy frames) and never interested.
  std::printf("head at the bottom edge: %d of 8 heights reach it, %d interested, %d busy frames\n",
              at_edge, interested_at_edge, busy);
  ASSERT_GE(at_edge, 1);
  EXPECT_EQ(busy, 0);
  EXPECT_EQ(interested_at_edge, at_edge);
}

// A person who has faced the robot from the start: the seed grants interest at the first update
// (f-hat = 1 after one face, V-hat_0 = 0); heed waits for evidence (interest_min_age_s, f-hat
// from 0) and grants it within 1 s.
double InterestOnset(const TrackerParams& p, double dt) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const testing::Scene scene = StandingPerson(head, false);
  double created = -1;
  for (int i = 0; i * dt < 3.0; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * dt, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, head, 140, 168)}};
    const TrackerOutput out = tracker.Step(f);
    if (created < 0 && !out.heads.empty()) created = i * dt;
    if (out.interested_id) return i * dt - created;
  }
  return 99;
}

TEST(HeedProfile, InterestRestsOnAccumulatedEvidence) {
  const double seed = InterestOnset(Seed(), 1 / 15.0);
  const double heed = InterestOnset(Heed(), 1 / 15.0);
  EXPECT_LT(seed, 0.15);
  EXPECT_GE(heed, Heed().interest_min_age_s - 1e-9);
  EXPECT_LE(heed, 1.0);
}

// vhat_after_first_update: a person standing at 1.8 m whose detected face box sits `raise_mm`
// above the head's centre (the cascade's box is not the skin blob: the first update's face
// places T there, the exploration's template match placed it on the blob). Returns |V-hat| after
// the head state's first and second updates and the time from its creation to interest. (90 mm
// gives 75 mm/s without the switch. On `dark_skin` the placements differed by 29 mm in depth,
// 87 mm/s of V-hat_z against eta_front's 20. Here the later face tries still move T by the
// offset, so the onset is the same with and without: the switch only leaves out the first two.)
struct FirstUpdate {
  double v_hat_mm_s = -1.0;         ///< after the first update (a face)
  double v_hat_second_mm_s = -1.0;  ///< after the second (the shape)
  double onset_s = 99.0;
};
FirstUpdate FirstUpdateOfAStandingHead(const TrackerParams& p, double raise_mm) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const double dt = 1 / 15.0;
  const testing::Scene scene = StandingPerson(head, false);
  FirstUpdate r;
  double created = -1;
  for (int i = 0; i * dt < 3.0; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * dt, DepthSource::kDepth);
    f.known_faces =
        std::vector<KnownFace>{{*FaceRect(cam, head + Eigen::Vector3d(0, -raise_mm, 0), 140, 168)}};
    const TrackerOutput out = tracker.Step(f);
    if (out.heads.empty()) continue;
    if (created < 0) {
      created = i * dt;
    } else if (r.v_hat_mm_s < 0) {
      r.v_hat_mm_s = out.heads[0].v_hat_L_mm_s.norm();
    } else if (r.v_hat_second_mm_s < 0) {
      r.v_hat_second_mm_s = out.heads[0].v_hat_L_mm_s.norm();
    }
    if (out.interested_id) {
      r.onset_s = i * dt - created;
      break;
    }
  }
  return r;
}

TEST(HeedProfile, VHatStartsAfterTheFirstUpdate) {
  TrackerParams off = Heed();
  off.vhat_after_first_update = false;
  for (double raise : {0.0, 90.0}) {
    const FirstUpdate with = FirstUpdateOfAStandingHead(Heed(), raise);
    const FirstUpdate without = FirstUpdateOfAStandingHead(off, raise);
    std::printf(
        "face %.0f mm up: |V-hat| after the first update %.1f mm/s (off %.1f), onset %.2f s "
        "(off %.2f s)\n",
        raise, with.v_hat_mm_s, without.v_hat_mm_s, with.onset_s, without.onset_s);
    // Neither the face's placement nor the shape's after it is a velocity sample.
    EXPECT_EQ(with.v_hat_mm_s, 0.0);
    EXPECT_EQ(with.v_hat_second_mm_s, 0.0);
    EXPECT_GE(with.onset_s, Heed().interest_min_age_s - 1e-9);
    EXPECT_LE(with.onset_s, without.onset_s);
    if (raise > 0) {
      EXPECT_GT(without.v_hat_mm_s, Heed().eta_lat_mm_s);  // the relocation taken for motion
    }
  }
}

// A head approaching at `speed` mm/s stops at 1.8 m and faces the robot: the time until it is
// interested. Per-second forgetting gives about the same latency at 15 and 30 Hz; with tau_v_s =
// 0.3 s V-hat alone needs 1.03 s at both, and stop_detector tells the stop from the last second of
// positions. The seed's per-frame alpha_v needs far longer at 15 Hz.
double StopLatency(const TrackerParams& p, double dt, double speed_mm_s = 600) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const double stop_s = 1.5;
  for (int i = 0; i * dt < 6.0; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d head(0, -100, 1800 + speed_mm_s * std::max(0.0, stop_s - t));
    const testing::Scene scene = StandingPerson(head, false);
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, head, 140, 168)}};
    const TrackerOutput out = tracker.Step(f);
    if (t > stop_s && out.interested_id) return t - stop_s;
  }
  return 99;
}

// The stop detector's own timing: interest_stop_hold (tested below) off.
TrackerParams HeedNoStopHold() {
  TrackerParams p = Heed();
  p.interest_stop_hold = false;
  return p;
}

TEST(HeedProfile, ForgettingPerSecondIsTheSameAt15And30Hz) {
  const double heed15 = StopLatency(HeedNoStopHold(), 1 / 15.0);
  const double heed30 = StopLatency(HeedNoStopHold(), 1 / 30.0);
  std::printf("stop to interest: %.2f s at 15 Hz, %.2f s at 30 Hz\n", heed15, heed30);
  EXPECT_LE(heed15, 1.0);
  EXPECT_LE(heed30, 1.0);
  EXPECT_NEAR(heed15, heed30, 0.2);
  const double seed15 = StopLatency(Seed(), 1 / 15.0);
  EXPECT_GT(seed15, heed15);
}

// stop_detector: the stop is told by the recent positions, not by V-hat's forgetting. Without it
// (tau_v_s 0.3 s) V-hat needs over 1 s after a walk at 600 mm/s, and longer after a faster one;
// with it the latency is about the window, whatever the speed before.
TEST(HeedProfile, StopDetectorTellsAStopWithinTheWindow) {
  TrackerParams off = HeedNoStopHold();
  off.stop_detector = false;
  off.interest_fit_front = false;  // V-hat alone
  for (double dt : {1 / 15.0, 1 / 30.0}) {
    const double with = StopLatency(HeedNoStopHold(), dt);
    const double without = StopLatency(off, dt);
    const double fast_with = StopLatency(HeedNoStopHold(), dt, 1200);
    const double fast_without = StopLatency(off, dt, 1200);
    std::printf(
        "dt %.3f: stop to interest %.2f s (off %.2f s); after 1.2 m/s %.2f s (off %.2f s)\n", dt,
        with, without, fast_with, fast_without);
    EXPECT_GT(without, 1.0);
    EXPECT_GT(fast_without, without);
    EXPECT_LE(with, Heed().stop_window_s + 0.2);
    EXPECT_LE(fast_with, Heed().stop_window_s + 0.2);
    EXPECT_GE(with, 0.5 * Heed().stop_window_s);  // the window is waited for
  }
}

// interest_stop_hold: the walker who stops (facing the robot all along) gains interest no sooner
// than interest_face_hold_s after the walk ended as the detector tells it (the middle of its
// window), at 15 and 30 Hz and after either speed; without it, as soon as the detector tells the
// stop. Interest comes once, and stays.
TEST(HeedProfile, StopHoldWaitsTheFaceHoldAfterTheWalk) {
  const TrackerParams p = Heed();
  ASSERT_TRUE(p.interest_stop_hold);
  for (double dt : {1 / 15.0, 1 / 30.0}) {
    for (double speed : {600.0, 1200.0}) {
      const double with = StopLatency(p, dt, speed);
      const double without = StopLatency(HeedNoStopHold(), dt, speed);
      std::printf("dt %.3f, %.0f mm/s: stop to interest %.2f s (off %.2f s)\n", dt, speed, with,
                  without);
      EXPECT_GE(with, without + 0.2);
      EXPECT_GE(with, p.interest_face_hold_s);
      // The detector's moment plus interest_face_hold_s less half the window.
      EXPECT_NEAR(with, without + p.interest_face_hold_s - 0.5 * p.stop_window_s, 1.5 * dt + 1e-9);
      EXPECT_LE(with, 1.3);
    }
  }
}

// A head that keeps walking slowly towards the camera (100 mm/s, five times eta_front) is never
// still in the window, so the detector never lets V-hat re-settle: never interested.
TEST(HeedProfile, StopDetectorDoesNotStopASlowWalker) {
  Tracker tracker(Heed(), RigGeometry());
  const CameraModel cam;
  const double dt = 1 / 15.0;
  int interested = 0;
  for (int i = 0; i * dt < 6.0; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d head(0, -100, 2600 - 100 * t);
    StereoFrame f = testing::MakeFrame(cam, StandingPerson(head, false), t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, head, 140, 168)}};
    if (tracker.Step(f).interested_id) ++interested;
  }
  EXPECT_EQ(interested, 0);
}

// interest_fit_velocity: a person who stands still at 1.8 m, facing the robot, whose measured
// height jumps as at low light (`dim_ambient`: the shape's F_rect between two heights about
// 50 mm apart): here the head itself is drawn `jitter_mm` above or below its place, at random
// per frame (a fixed hash), the face box where it stands. After `walk_s` (if below 6 s) the
// person walks across at `walk_mm_s`. Returns the fraction of frames interested over [2 s,
// walk_s) and, when walking, the time from the walk's start until interest is gone for good.
struct JitterRun {
  double interested_fraction = 0.0;
  int drops = 0;  ///< interest lost while standing (from 2 s)
  double lost_after_walk_s = 99.0;
};
JitterRun RunJitteryStander(TrackerParams p, double jitter_mm, double walk_s = 99.0,
                            double walk_mm_s = 0.0,
                            const Eigen::Vector3d& jitter_axis = Eigen::Vector3d::UnitY(),
                            const Eigen::Vector3d& walk_axis = Eigen::Vector3d::UnitX()) {
  // The drawn person moves from frame to frame, which busy_motion takes for hands at work below
  // the head; at low light the images stand still and only the measurement jumps.
  p.busy_motion = false;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const double dt = 1 / 15.0;
  JitterRun r;
  int frames = 0, interested = 0;
  bool was = false;
  double last_interested = -1.0;
  for (int i = 0; i * dt < 7.0; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d place =
        Eigen::Vector3d(-300, -100, 2500) + walk_mm_s * std::max(0.0, t - walk_s) * walk_axis;
    const double up = (testing::Hash3(i, 0, 11) & 1) ? jitter_mm : -jitter_mm;
    const testing::Scene scene = StandingPerson(place + up * jitter_axis, false);
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{{*FaceRect(cam, place, 140, 168)}};
    const bool now = tracker.Step(f).interested_id.has_value();
    if (now) last_interested = t;
    if (t >= 2.0 && t < walk_s) {
      ++frames;
      if (now) ++interested;
      if (!now && was) ++r.drops;
    }
    was = now;
  }
  r.interested_fraction = frames > 0 ? static_cast<double>(interested) / frames : 0.0;
  if (walk_s < 7.0) r.lost_after_walk_s = last_interested + dt - walk_s;
  return r;
}

TEST(HeedProfile, InterestFitVelocityHoldsAStanderWhoseHeightJitters) {
  TrackerParams off = Heed();
  off.interest_fit_velocity = false;
  const JitterRun with = RunJitteryStander(Heed(), 25.0);
  const JitterRun without = RunJitteryStander(off, 25.0);
  const JitterRun still = RunJitteryStander(Heed(), 0.0);
  std::printf(
      "height +-25 mm per frame: interested %.2f, %d drops (off: %.2f, %d); no jitter %.2f\n",
      with.interested_fraction, with.drops, without.interested_fraction, without.drops,
      still.interested_fraction);
  EXPECT_LT(without.interested_fraction, 0.8);
  EXPECT_GE(with.interested_fraction, 0.95);
  EXPECT_LE(with.drops, 0);
  EXPECT_GE(still.interested_fraction, 0.99);
}

// ... and the same person walking across at 300 mm/s (six times eta_lat) from 3.5 s: without
// jitter the first steps lie off the still window's line by many times its scatter, so V-hat
// alone decides and interest ends when it would without the switch (measured 0.17 s; without the
// step test 0.43 s). Within +-25 mm of jitter the walk is told as T's slope grows (0.43 s against
// 0.17 s by V-hat alone, which drops the standing person's interest six times before).
TEST(HeedProfile, InterestFitVelocityStillEndsInterestWhenThePersonWalksAcross) {
  TrackerParams off = Heed();
  off.interest_fit_velocity = false;
  TrackerParams no_step_test = Heed();
  no_step_test.interest_fit_spread = 1e9;
  for (double jitter : {0.0, 25.0}) {
    const JitterRun with = RunJitteryStander(Heed(), jitter, 3.5, 300.0);
    const JitterRun without = RunJitteryStander(off, jitter, 3.5, 300.0);
    const JitterRun slope_only = RunJitteryStander(no_step_test, jitter, 3.5, 300.0);
    std::printf(
        "jitter %.0f mm, walk across at 300 mm/s: interest gone %.2f s after (off %.2f s, "
        "without the step test %.2f s)\n",
        jitter, with.lost_after_walk_s, without.lost_after_walk_s, slope_only.lost_after_walk_s);
    EXPECT_GE(with.interested_fraction, 0.95);  // interested before the walk
    EXPECT_LE(with.lost_after_walk_s, 0.5);
    if (jitter == 0.0) {
      EXPECT_LE(with.lost_after_walk_s, without.lost_after_walk_s + 1e-9);
      EXPECT_GT(slope_only.lost_after_walk_s, with.lost_after_walk_s + 0.1);
    }
  }
}

// interest_fit_front: the same stander, whose measured depth jumps by +-15 mm from frame to
// frame (the head drawn nearer or further), keeps interest (without the switch V-hat_z swings
// past the bounds: measured 0.09 of the frames interested); and one who walks towards the robot
// at 300 mm/s (fifteen times eta_front) from 3.5 s loses it as soon as without the switch, or
// within 0.5 s through the jitter.
TEST(HeedProfile, InterestFitFrontHoldsAStanderWhoseDepthJitters) {
  TrackerParams off = Heed();
  off.interest_fit_front = false;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const JitterRun with = RunJitteryStander(Heed(), 15.0, 99.0, 0.0, z);
  const JitterRun without = RunJitteryStander(off, 15.0, 99.0, 0.0, z);
  std::printf("depth +-15 mm per frame: interested %.2f, %d drops (off: %.2f, %d)\n",
              with.interested_fraction, with.drops, without.interested_fraction, without.drops);
  EXPECT_LT(without.interested_fraction, 0.5);
  EXPECT_GE(with.interested_fraction, 0.95);
  EXPECT_LE(with.drops, 0);
  for (double jitter : {0.0, 15.0}) {
    const JitterRun walk = RunJitteryStander(Heed(), jitter, 3.5, -300.0, z, z);
    const JitterRun walk_off = RunJitteryStander(off, jitter, 3.5, -300.0, z, z);
    std::printf(
        "depth jitter %.0f mm, walk towards at 300 mm/s: interest gone %.2f s after "
        "(off %.2f s)\n",
        jitter, walk.lost_after_walk_s, walk_off.lost_after_walk_s);
    EXPECT_LE(walk.lost_after_walk_s, 0.5);
    if (jitter == 0.0) {
      EXPECT_LE(walk.lost_after_walk_s, walk_off.lost_after_walk_s + 1e-9);
    }
  }
}

// RecentPositions::FitLine: the least-squares slope over the window, through a position that
// alternates about a steady walk, and the newest position's distance from the line against the
// others' scatter.
TEST(HeedProfile, FitLineIsTheSlopeThroughJitterAndTellsAStep) {
  RecentPositions r;
  const double dt = 1 / 15.0;
  for (int i = 0; i <= 30; ++i) {
    const double jitter = (i % 2 == 0) ? 25.0 : -25.0;
    r.Add(i * dt, Eigen::Vector3d(100.0 * i * dt, jitter, 2000.0), 2.0);
  }
  const auto fit = r.FitLine(30 * dt, 1.0);
  ASSERT_TRUE(fit.has_value());
  const Eigen::Vector3d& v = fit->v_mm_s;
  EXPECT_NEAR(v.x(), 100.0, 1e-6);
  EXPECT_LT(std::abs(v.y()), 15.0);  // the alternation alone: 8.8 mm/s (step: 750 mm/s)
  EXPECT_NEAR(v.z(), 0.0, 1e-6);
  EXPECT_FALSE(r.FitLine(30 * dt, 3.0).has_value());  // less than 0.9 of the window held
  // The newest lies within the others' scatter (about 25 mm); one step 150 mm further across
  // lies off the line by many times it.
  EXPECT_NEAR(fit->spread_mm, 25.0, 5.0);
  EXPECT_LT(fit->newest_off_mm, 1.5 * fit->spread_mm);
  r.Add(31 * dt, Eigen::Vector3d(100.0 * 31 * dt + 150.0, -25.0, 2000.0), 2.0);
  const auto stepped = r.FitLine(31 * dt, 1.0);
  ASSERT_TRUE(stepped.has_value());
  EXPECT_GT(stepped->newest_off_mm, 3.0 * stepped->spread_mm);
  // Along the depth the walk has no scatter, so the step across is none there either.
  EXPECT_NEAR(stepped->front_spread_mm, 0.0, 1e-6);
  EXPECT_NEAR(stepped->newest_front_off_mm, 0.0, 1e-6);
}

// interest_face_hold: a person standing still shows no face for 2 s (turned to someone else),
// then a face from 2 s for `face_s` seconds, then none again: the seconds of interest.
double InterestAfterFaceFor(const TrackerParams& p, double face_s) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const testing::Scene scene = StandingPerson(head, false);
  const double dt = 1 / 15.0;
  double interested_s = 0;
  for (int i = 0; i * dt < 6.0; ++i) {
    const double t = i * dt;
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    if (t >= 2.0 && t < 2.0 + face_s) f.known_faces->push_back({*FaceRect(cam, head, 140, 168)});
    if (tracker.Step(f).interested_id) interested_s += dt;
  }
  return interested_s;
}

TEST(HeedProfile, InterestFaceHoldIgnoresAGlance) {
  TrackerParams no_hold = Heed();
  no_hold.interest_face_hold = false;
  const double glance = InterestAfterFaceFor(Heed(), 0.6);
  const double glance_no_hold = InterestAfterFaceFor(no_hold, 0.6);
  const double look = InterestAfterFaceFor(Heed(), 2.0);
  std::printf("glance 0.6 s: %.2f s of interest (hold off: %.2f s); look 2 s: %.2f s\n", glance,
              glance_no_hold, look);
  EXPECT_EQ(glance, 0.0);
  EXPECT_GT(glance_no_hold, 0.3);
  EXPECT_GT(look, 1.0);
}

// face_size_depth: a head state at 1.8 m whose detected face has the width of a face at 2.8 m
// is re-seated on the face's ray at the depth the face's width gives; the seed keeps its depth.
double DepthAfterSmallFace(const TrackerParams& p) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 1800);
  const testing::Scene scene = StandingPerson(head, false);
  const double dt = 1 / 15.0;
  for (int i = 0; i < 30; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * dt, DepthSource::kDepth);
    cv::Rect box = *FaceRect(cam, head, 140, 168);
    if (i >= 15) {  // from frame 15: a face as wide as the cascade's box of a head at 2.8 m
      const int w = static_cast<int>(std::lround(cam.PixelsAt(140, 2800) * p.face_width_ratio));
      box = cv::Rect(box.x + (box.width - w) / 2, box.y + (box.height - w) / 2, w, w);
    }
    f.known_faces = std::vector<KnownFace>{{box}};
    const TrackerOutput out = tracker.Step(f);
    if (i >= 15 && !out.heads.empty() && out.heads[0].face_found)
      return out.heads[0].p_LoH_L_mm.z();
  }
  return 0;
}

TEST(HeedProfile, FaceSizeDepthReseatsAHeadStateAtTheFacesDepth) {
  EXPECT_NEAR(DepthAfterSmallFace(Heed()), 2800, 150);
  TrackerParams seed_faces = Seed();
  seed_faces.face_min_relative_size = 0.3;  // the seed accepts the face, and keeps its depth
  EXPECT_NEAR(DepthAfterSmallFace(seed_faces), 1800, 100);
}

// reseat_wide_band: a head state created at 0.9 m for a person at 2 m (frames 0-2 give it a
// wrong depth map, as a stereo mismatch does) is re-seated by its face at the depth the face's
// width gives, here 1.62 m (the cascade's box is 20 % wide of the usual). With d = 300 mm the
// next update finds no skin in [1.32, 1.92] m and the state is never measured again; with the
// band widened to 25 % of the depth it is measured at 2 m and followed.
struct ReseatRun {
  int frames_near = 0;  // frames after the re-seat with a head within 150 mm of the true one
};
ReseatRun RunReseat(const TrackerParams& p) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d head(0, -100, 2000);
  const testing::Scene scene = StandingPerson(head, false);
  // The face box of a face at 1.62 m on the head's ray.
  const Eigen::Vector3d at_face_depth = head * (1620.0 / head.z());
  const int w = static_cast<int>(std::lround(cam.PixelsAt(140, 1620) * p.face_width_ratio));
  const cv::Rect b = *FaceRect(cam, at_face_depth, 140, 168);
  const cv::Rect face(b.x + (b.width - w) / 2, b.y + (b.height - w) / 2, w, w);
  ReseatRun r;
  for (int i = 0; i < 30; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 15.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    if (i < 3) {
      // The person's surfaces at 0.45 of their depth: the exploration at 0.9 m (frame 2) finds
      // the head there.
      const cv::Mat near = f.depth_mm < 2100;
      const cv::Mat scaled = f.depth_mm * 0.45;
      scaled.copyTo(f.depth_mm, near);
    } else {
      f.known_faces->push_back({face});
    }
    const TrackerOutput out = tracker.Step(f);
    if (i < 4) continue;
    for (const HeadReport& h : out.heads)
      if ((h.p_LoH_L_mm - head).norm() < 150) {
        ++r.frames_near;
        break;
      }
  }
  return r;
}

TEST(HeedProfile, ReseatWideBandMeasuresAReseatedHeadAgain) {
  TrackerParams narrow = Heed();
  narrow.reseat_wide_band = false;
  const ReseatRun heed = RunReseat(Heed());
  const ReseatRun old = RunReseat(narrow);
  std::printf("re-seated at 1.62 m for a head at 2 m: followed %d of 26 frames (%d without)\n",
              heed.frames_near, old.frames_near);
  EXPECT_GE(heed.frames_near, 24);
  EXPECT_LE(old.frames_near, 2);
}

// reseat_beyond_map: a skin disc at 0.66 m (as a stereo mismatch makes a state before a person)
// and a person at 1.4 m, both made in the first frame. The disc is the nearest, first in the
// order, and the horopter offset following it (44: disparities 44-91) leaves the person's (37
// px) outside the main map. The person's face, shown from the second frame on, re-seats their
// state at the face's depth; without the switch D's wrong match moves it to about 1.05 m.
std::vector<double> PersonDepthsBeyondMap(const TrackerParams& p, int* offset_px) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d person(-240, -60, 1400), disc(70, 0, 660);
  testing::Scene scene;
  scene.background_z_mm = 3500;
  testing::SceneHead h;
  h.centre_mm = person;
  h.body = true;
  scene.heads.push_back(h);
  h.centre_mm = disc;
  h.body = false;
  scene.heads.push_back(h);
  // The face box the cascade gives at the person's depth (face_width_ratio of faceRect).
  const int w = static_cast<int>(std::lround(cam.PixelsAt(140, 1400) * p.face_width_ratio));
  const cv::Rect b = *FaceRect(cam, person, 140, 168);
  const cv::Rect face(b.x + (b.width - w) / 2, b.y + (b.height - w) / 2, w, w);
  std::vector<double> z_mm;  // the person's state's depth after each step (0: none on the ray)
  for (int i = 0; i < 6; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 15.0, DepthSource::kStereo);
    f.known_faces = std::vector<KnownFace>{};
    if (i > 0) f.known_faces->push_back({face});
    const TrackerOutput out = tracker.Step(f);
    if (i == 1) *offset_px = out.horopter_offset_px;
    double z = 0;
    for (const HeadReport& hr : out.heads)  // on the person's ray (within 3 degrees)
      if (std::acos(hr.p_LoH_L_mm.normalized().dot(person.normalized())) < 0.05)
        z = hr.p_LoH_L_mm.z();
    z_mm.push_back(z);
  }
  return z_mm;
}

TEST(HeedProfile, ReseatBeyondMapKeepsAFaceOutsideTheMainMapAtItsDepth) {
  TrackerParams off = Heed();
  off.reseat_beyond_map = false;
  int offset_on = -1, offset_off = -1;
  const std::vector<double> on = PersonDepthsBeyondMap(Heed(), &offset_on);
  const std::vector<double> old = PersonDepthsBeyondMap(off, &offset_off);
  for (std::size_t i = 0; i < on.size(); ++i)
    std::printf("frame %zu: the person's state at %.0f mm (%.0f mm without)\n", i, on[i], old[i]);
  // The person's disparity lies below the offset used in the second frame, in both runs.
  const double d = CameraModel().DisparityPx(1400);
  EXPECT_LT(d, offset_on);
  EXPECT_LT(d, offset_off);
  for (double z : on) EXPECT_NEAR(z, 1400, 60);
  EXPECT_LT(old[1], 1200);  // moved by the wrong match
}

// report_head_centre: the reported head is T moved back along its ray and raised, with the
// whole head's box around it; with the switch off it is T and faceRect(T).
TEST(HeedProfile, ReportHeadCentreReportsTheHeadNotTheFace) {
  const testing::Scene scene = StandingPerson({0, -150, 1800}, false);
  TrackerParams on = TrackerParams::ForProfile(TrackerProfile::kHeed);
  TrackerParams off = on;
  off.report_head_centre = false;
  Tracker a(on, RigGeometry()), b(off, RigGeometry());
  const CameraModel cam;
  TrackerOutput oa, ob;
  for (int i = 0; i < 20; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 15.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    oa = a.Step(f);
    ob = b.Step(f);
  }
  ASSERT_EQ(oa.heads.size(), 1u);
  ASSERT_EQ(ob.heads.size(), 1u);
  const Eigen::Vector3d T = ob.heads[0].p_LoH_L_mm, c = oa.heads[0].p_LoH_L_mm;
  // Undo the raise: what is left lies on T's ray, head_centre_depth_mm beyond T.
  const Eigen::Vector3d back = c + Eigen::Vector3d(0, on.head_centre_raise_mm, 0);
  EXPECT_NEAR(back.norm() - T.norm(), on.head_centre_depth_mm, 1e-6);
  EXPECT_NEAR((back.normalized() - T.normalized()).norm(), 0.0, 1e-9);
  EXPECT_LT(c.y(), T.y() - 20.0);  // raised
  EXPECT_EQ(ob.heads[0].face_rect_px, *FaceRect(cam, T, 140, 168));
  EXPECT_EQ(oa.heads[0].face_rect_px, *FaceRect(cam, c, 154, 228));
  EXPECT_GT(oa.heads[0].face_rect_px.height, ob.heads[0].face_rect_px.height);
}

}  // namespace heed_profile_test
}  // namespace heed

namespace heed {
namespace heed_profile_test {

// skin_exposure_relative: a person rendered at several light levels (the whole image scaled,
// as dimmer light does) and skin tones; the fraction of the face's pixels that C_m accepts.
double SkinFraction(const TrackerParams& p, const cv::Vec3b& tone, double light,
                    cv::Mat* mask_out = nullptr) {
  testing::Scene scene = StandingPerson({0, -100, 1800}, false);
  scene.heads[0].bgr = tone;
  const CameraModel cam;
  StereoFrame f = testing::MakeFrame(cam, scene, 0.0, DepthSource::kDepth);
  f.left_bgr.convertTo(f.left_bgr, CV_8UC3, light);
  f.known_faces = std::vector<KnownFace>{};
  Tracker tracker(p, RigGeometry());
  tracker.Step(f);
  const cv::Mat mask = tracker.LastDebugImages().skin_mask;
  if (mask_out) *mask_out = mask.clone();
  const cv::Rect face = *FaceRect(cam, {0, -100, 1800}, 100, 120);  // inside the head's ellipse
  return cv::countNonZero(mask(face)) / static_cast<double>(face.area());
}

TEST(HeedProfile, SkinExposureRelativeKeepsSkinInDimLight) {
  const cv::Vec3b light_tone{100, 140, 200}, medium{70, 105, 160}, dark{50, 75, 120};
  for (const cv::Vec3b& tone : {light_tone, medium, dark}) {
    for (double light : {1.0, 0.6, 0.3}) {
      const double seed = SkinFraction(Seed(), tone, light);
      const double heed = SkinFraction(Heed(), tone, light);
      std::printf("tone %d,%d,%d light %.1f: skin seed %.2f heed %.2f\n", tone[0], tone[1], tone[2],
                  light, seed, heed);
      EXPECT_GE(heed, seed - 1e-9);
    }
  }
  // 30 % light: the seed's V >= 89 rejects the face, heed's bound follows the exposure.
  EXPECT_LT(SkinFraction(Seed(), light_tone, 0.3), 0.05);
  EXPECT_GT(SkinFraction(Heed(), light_tone, 0.3), 0.8);
  EXPECT_GT(SkinFraction(Heed(), medium, 0.6), 0.8);
  // In full light the bound is the seed's: the masks are identical (nothing more is skin).
  cv::Mat a, b;
  SkinFraction(Seed(), medium, 1.0, &a);
  SkinFraction(Heed(), medium, 1.0, &b);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
}

}  // namespace heed_profile_test
}  // namespace heed
