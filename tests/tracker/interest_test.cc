// The interest criterion with hysteresis, the fallback criterion, the tracked head (seed 2.2.4),
// and the horopter offset choice (2.1.3).
#include <gtest/gtest.h>

#include "heed/tracker/control.h"

namespace heed {
namespace interest_test {

HeadState Head(int id, Eigen::Vector3d v_hat, double f_hat, double m_hat = 0.0) {
  HeadState h;
  h.id = id;
  h.T_mm = Eigen::Vector3d(0, 0, 2000);
  h.V_hat_mm_s.Add(v_hat, 0.05);
  h.f_hat.Add(f_hat, 0.3);
  h.m_hat.Add(m_hat, 0.03);
  return h;
}

// The seed's criteria (the seed profile: heed's interest_evidence also asks for a minimum age).
const TrackerParams kSeed = TrackerParams::ForProfile(TrackerProfile::kSeed);

TEST(Interest, StrictAndRelaxedCriteria) {
  const TrackerParams p = kSeed;
  EXPECT_TRUE(MeetsInterest(Head(1, {30, 30, 10}, 0.6), p, false));   // lateral 42 < 50
  EXPECT_FALSE(MeetsInterest(Head(1, {40, 40, 10}, 0.6), p, false));  // lateral 56.6
  EXPECT_TRUE(MeetsInterest(Head(1, {40, 40, 10}, 0.6), p, true));    // < 100 relaxed
  EXPECT_FALSE(MeetsInterest(Head(1, {0, 0, 25}, 0.6), p, false));    // front 25 > 20
  EXPECT_TRUE(MeetsInterest(Head(1, {0, 0, 25}, 0.6), p, true));      // < 40 relaxed
  EXPECT_FALSE(MeetsInterest(Head(1, {0, 0, 0}, 0.5), p, false));     // f-hat must exceed 0.5
  EXPECT_TRUE(MeetsInterest(Head(1, {0, 0, 0}, 0.3), p, true));       // > 0.25 relaxed
  EXPECT_FALSE(MeetsInterest(Head(1, {0, 0, 0}, 0.2), p, true));
  // Approaching fast: not interested under |V-hat_z|; the literal signed reading accepts it.
  EXPECT_FALSE(MeetsInterest(Head(1, {0, 0, -300}, 0.9), p, false));
  TrackerParams literal = p;
  literal.interest_front_abs = false;
  EXPECT_TRUE(MeetsInterest(Head(1, {0, 0, -300}, 0.9), literal, false));
  // Fallback: m-hat > 0.5 and f-hat > 0.1.
  EXPECT_TRUE(MeetsFallback(Head(1, {500, 0, 0}, 0.2, 0.6), p));
  EXPECT_FALSE(MeetsFallback(Head(1, {0, 0, 0}, 0.05, 0.9), p));
  EXPECT_FALSE(MeetsFallback(Head(1, {0, 0, 0}, 0.9, 0.5), p));
}

TEST(Interest, GainedKeptUnderRelaxedBoundsAndLost) {
  const TrackerParams p = kSeed;
  HeadState a = Head(1, {0, 0, 0}, 0.6);
  HeadState b = Head(2, {0, 0, 0}, 0.7);
  // Both qualify: the first in the order gets the status.
  Selection s = SelectHeads({&a, &b}, std::nullopt, p);
  ASSERT_TRUE(s.interested_id);
  EXPECT_EQ(*s.interested_id, 1);
  EXPECT_EQ(s.tracked_id, s.interested_id);
  EXPECT_EQ(s.reason, TrackReason::kInterested);
  // The holder drops below the strict criterion but meets the relaxed one: it keeps the status,
  // even though b, first in the order now, meets the strict one.
  a.f_hat.value = 0.3;
  a.V_hat_mm_s.value = Eigen::Vector3d(70, 0, 30);
  s = SelectHeads({&b, &a}, 1, p);
  EXPECT_EQ(*s.interested_id, 1);
  // The holder fails the relaxed criterion: the first qualifying head gets it.
  a.f_hat.value = 0.2;
  s = SelectHeads({&b, &a}, 1, p);
  EXPECT_EQ(*s.interested_id, 2);
  // Nobody meets the strict criterion and there is no holder: no interest; fallback tracks the
  // first head meeting m-hat > 0.5, f-hat > 0.1.
  b.f_hat.value = 0.4;  // would keep the status under relaxed bounds, but b holds none
  HeadState c = Head(3, {300, 0, 0}, 0.15, 0.8);
  HeadState d = Head(4, {300, 0, 0}, 0.15, 0.9);
  s = SelectHeads({&a, &b, &c, &d}, std::nullopt, p);
  EXPECT_FALSE(s.interested_id);
  ASSERT_TRUE(s.tracked_id);
  EXPECT_EQ(*s.tracked_id, 3);
  EXPECT_EQ(s.reason, TrackReason::kFallback);
  // A holder that is no longer in the list loses the status.
  s = SelectHeads({&c}, 1, p);
  EXPECT_FALSE(s.interested_id);
  EXPECT_EQ(*s.tracked_id, 3);
  s = SelectHeads({}, 1, p);
  EXPECT_FALSE(s.tracked_id);
  EXPECT_EQ(s.reason, TrackReason::kNone);
}

// follow_hold: with nobody interested, the head followed before stays followed while it meets
// the fallback criterion, whatever the order says this frame; the seed's rule takes the first.
TEST(Interest, FollowHoldKeepsTheFollowedHead) {
  TrackerParams heed;
  ASSERT_FALSE(heed.follow_hold);  // off by default (tracker/README.md)
  ASSERT_FALSE(kSeed.follow_hold);
  heed.follow_hold = true;
  HeadState a = Head(1, {300, 0, 0}, 0.15, 0.8);
  HeadState b = Head(2, {300, 0, 0}, 0.15, 0.9);
  // The order now puts b first; a was followed.
  Selection s = SelectHeads({&b, &a}, std::nullopt, heed, 1);
  EXPECT_EQ(s.tracked_id, 1);
  EXPECT_EQ(s.reason, TrackReason::kFallback);
  EXPECT_EQ(SelectHeads({&b, &a}, std::nullopt, kSeed, 1).tracked_id, 2);
  // Nothing followed before: the first in the order, as in the seed.
  EXPECT_EQ(SelectHeads({&b, &a}, std::nullopt, heed).tracked_id, 2);
  // The followed head no longer meets the criterion (or is gone): the first that does.
  a.m_hat.value = 0.4;
  EXPECT_EQ(SelectHeads({&b, &a}, std::nullopt, heed, 1).tracked_id, 2);
  EXPECT_EQ(SelectHeads({&b}, std::nullopt, heed, 1).tracked_id, 2);
  // An interested head is followed whatever was followed before.
  a.m_hat.value = 0.8;
  HeadState c = Head(3, {0, 0, 0}, 0.9);
  s = SelectHeads({&b, &a, &c}, 3, heed, 1);  // c holds the status
  EXPECT_EQ(s.interested_id, 3);
  EXPECT_EQ(s.tracked_id, 3);
  EXPECT_EQ(s.reason, TrackReason::kInterested);
}

TEST(Interest, HeedAsksForAMinimumAgeToGainButNotToKeep) {
  const TrackerParams p;  // heed
  HeadState h = Head(1, {0, 0, 0}, 0.9);
  h.age_s = p.interest_min_age_s - 0.01;
  EXPECT_FALSE(MeetsInterest(h, p, false));
  EXPECT_TRUE(MeetsInterest(h, p, true));  // a holder keeps it (the relaxed test)
  EXPECT_TRUE(MeetsInterest(h, kSeed, false));
  h.age_s = p.interest_min_age_s;
  EXPECT_TRUE(MeetsInterest(h, p, false));
}

// interest_face_current and interest_face_hold: gaining the status needs a face at the last try
// and a run of faces interest_face_hold_s long; keeping it does not.
TEST(Interest, GainingNeedsAFaceNowAndHeld) {
  const TrackerParams p;  // heed
  ASSERT_TRUE(p.interest_face_current && p.interest_face_hold);
  HeadState h = Head(1, {0, 0, 0}, 0.9);
  h.age_s = 5.0;
  h.frontal_at_last_try = true;
  h.face_run_s = p.interest_face_hold_s;
  EXPECT_TRUE(MayGainInterest(h, p));
  EXPECT_EQ(SelectHeads({&h}, std::nullopt, p).interested_id, 1);
  // f-hat still remembers faces, but the last try found none (the face turned away).
  HeadState away = h;
  away.frontal_at_last_try = false;
  EXPECT_FALSE(MayGainInterest(away, p));
  EXPECT_FALSE(SelectHeads({&away}, std::nullopt, p).interested_id.has_value());
  EXPECT_EQ(SelectHeads({&away}, 1, p).interested_id, 1);  // the holder keeps it
  // A glance: faces for less than interest_face_hold_s.
  HeadState glance = h;
  glance.face_run_s = p.interest_face_hold_s - 0.3;
  EXPECT_FALSE(MayGainInterest(glance, p));
  EXPECT_FALSE(SelectHeads({&glance}, std::nullopt, p).interested_id.has_value());
  // Each switch alone, and the seed profile without either.
  TrackerParams no_hold = p;
  no_hold.interest_face_hold = false;
  EXPECT_TRUE(MayGainInterest(glance, no_hold));
  EXPECT_FALSE(MayGainInterest(away, no_hold));
  TrackerParams no_current = p;
  no_current.interest_face_current = false;
  EXPECT_TRUE(MayGainInterest(away, no_current));
  EXPECT_TRUE(MayGainInterest(away, kSeed) && MayGainInterest(glance, kSeed));
}

// interest_stop_hold: a walker who stopped gains the status only interest_face_hold_s after
// the walk ended (since_stop_s), facing the robot all along; the holder keeps it meanwhile.
TEST(Interest, AStoppedWalkerWaitsTheFaceHold) {
  const TrackerParams p;  // heed
  ASSERT_TRUE(p.interest_stop_hold);
  HeadState h = Head(1, {0, 0, 0}, 0.9);
  h.age_s = 5.0;
  h.frontal_at_last_try = true;
  h.face_run_s = 5.0;                  // faced the robot since it was found (walking up)
  EXPECT_TRUE(MayGainInterest(h, p));  // never stopped (kNever)
  h.since_stop_s = p.interest_face_hold_s - 0.1;
  EXPECT_FALSE(MayGainInterest(h, p));
  EXPECT_FALSE(SelectHeads({&h}, std::nullopt, p).interested_id.has_value());
  EXPECT_EQ(SelectHeads({&h}, 1, p).interested_id, 1);  // the holder keeps it
  h.since_stop_s = p.interest_face_hold_s;
  EXPECT_TRUE(MayGainInterest(h, p));
  TrackerParams off = p;
  off.interest_stop_hold = false;
  h.since_stop_s = 0.0;
  EXPECT_TRUE(MayGainInterest(h, off));
  EXPECT_TRUE(MayGainInterest(h, kSeed));
}

// busy_resume: a face that returns on a head whose interest the busy took needs no hold when its
// run began no later than busy_hold_s after the last busy moment; a face that returns later, or
// on a head that was not attended when it turned busy, is held as any new face.
TEST(Interest, AFaceBackFromBusyNeedsNoHold) {
  const TrackerParams p;  // heed
  ASSERT_TRUE(p.busy_resume && p.interest_face_hold);
  HeadState h = Head(1, {0, 0, 0}, 0.9);
  h.age_s = 10.0;
  h.frontal_at_last_try = true;
  h.face_run_s = 0.2;    // the face back for 0.2 s
  h.since_busy_s = 0.6;  // the last busy moment 0.6 s ago: the run began 0.4 s after it
  EXPECT_FALSE(MayGainInterest(h, p));  // not taken by the busy: held as any new face
  h.interest_taken_by_busy = true;
  EXPECT_TRUE(MayGainInterest(h, p));
  EXPECT_EQ(SelectHeads({&h}, std::nullopt, p).interested_id, 1);
  h.since_busy_s = 0.2 + p.busy_hold_s + 0.1;  // the face came back too late after the busy
  EXPECT_FALSE(MayGainInterest(h, p));
  h.since_busy_s = 0.3;  // still busy: MeetsInterest refuses, whatever the face
  EXPECT_TRUE(MayGainInterest(h, p));
  EXPECT_FALSE(MeetsInterest(h, p, false));
  TrackerParams off = p;
  off.busy_resume = false;
  h.since_busy_s = 0.6;
  EXPECT_FALSE(MayGainInterest(h, off));
}

// stop_detector: the robust velocity of the recent positions, and V-hat re-settling to it.
// `walk_frames` frames at v_walk, then `still_frames` at v_after, at 15 Hz unless dt says.
RecentPositions Track(const Eigen::Vector3d& v_walk, int walk_frames,
                      const Eigen::Vector3d& v_after, int still_frames, double window_s,
                      double dt = 1 / 15.0) {
  RecentPositions r;
  Eigen::Vector3d T(0, -100, 1800);
  for (int i = 0; i < walk_frames + still_frames; ++i) {
    if (i > 0) T += dt * (i <= walk_frames ? v_walk : v_after);
    r.Add(i * dt, T, 2 * window_s);
  }
  return r;
}

TEST(StopDetector, RobustVelocityOfTheRecentPositions) {
  const Eigen::Vector3d walk(0, 0, -600), still(0, 0, 0);
  // Walking at 600 mm/s towards the camera: the window's velocity is the walk's.
  const RecentPositions w = Track(walk, 40, still, 0, 1.0);
  EXPECT_NEAR(w.samples.back().t_s - w.samples.front().t_s, 2.0, 1e-9);
  const double end = w.samples.back().t_s;
  const auto v = w.RobustVelocity(end, 1.0);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->z(), -600, 1e-6);
  EXPECT_NEAR(v->x(), 0, 1e-9);
  // Too little history for the window: no velocity.
  const RecentPositions shortr = Track(still, 0, still, 5, 1.0);
  EXPECT_FALSE(shortr.RobustVelocity(shortr.samples.back().t_s, 1.0).has_value());
  // Walked, then still for 1 s: the last window is still, the one before it moving.
  const RecentPositions stop = Track(walk, 20, still, 16, 1.0);
  const double t = stop.samples.back().t_s;
  EXPECT_LT(stop.RobustVelocity(t, 1.0)->norm(), 1e-9);
  EXPECT_LT(stop.RobustVelocity(t - 1.0, 1.0)->z(), -300);
  EXPECT_LT(stop.VelocitySinceOldest(t, 1.0)->z(), -200);  // came from 600 mm further
  EXPECT_FALSE(shortr.VelocitySinceOldest(shortr.samples.back().t_s, 1.0).has_value());
  // Still, with one position thrown 80 mm up (a face relocation) in the later half: the medians
  // ignore it.
  RecentPositions jump = Track(still, 0, still, 31, 1.0);
  jump.samples[jump.samples.size() - 2].T_mm.y() -= 80;
  EXPECT_LT(jump.RobustVelocity(jump.samples.back().t_s, 1.0)->norm(), 1e-9);
  // The same at 30 Hz: the window is in seconds.
  const RecentPositions w30 = Track(walk, 80, still, 0, 1.0, 1 / 30.0);
  EXPECT_NEAR(w30.RobustVelocity(w30.samples.back().t_s, 1.0)->z(), -600, 1e-6);
}

TEST(StopDetector, VHatResettlesOnlyAfterAWalkThenStill) {
  const TrackerParams p;  // heed: stop_detector on
  ASSERT_TRUE(p.stop_detector);
  const double w = p.stop_window_s;
  const int n = static_cast<int>(w * 15) + 2;  // frames at 15 Hz over one window
  const Eigen::Vector3d walk(0, 0, -600), still(0, 0, 0);
  // V-hat still remembers a walk at 300 mm/s; walked, then still for a window: re-settled.
  HeadState h = Head(1, {0, 0, -300}, 0.9);
  h.recent = Track(walk, n, still, n, w);
  EXPECT_TRUE(ResettleIfStopped(&h, p));
  EXPECT_LT(h.VHat().norm(), 1e-9);
  // Still slowly moving (30 mm/s towards the camera, over eta_front): V-hat is kept.
  HeadState m = Head(2, {0, 0, -300}, 0.9);
  m.recent = Track(walk, n, {0, 0, -30}, n, w);
  EXPECT_FALSE(ResettleIfStopped(&m, p));
  EXPECT_NEAR(m.VHat().z(), -300, 1e-9);
  // Sideways at 60 mm/s after the walk (over eta_lat): kept.
  HeadState l = Head(3, {0, 0, -300}, 0.9);
  l.recent = Track(walk, n, {60, 0, 0}, n, w);
  EXPECT_FALSE(ResettleIfStopped(&l, p));
  // No walk before (a head that stood and swayed: V-hat high from the sway): kept.
  HeadState s = Head(4, {0, 0, -300}, 0.9);
  s.recent = Track(still, n, still, n, w);
  EXPECT_FALSE(ResettleIfStopped(&s, p));
  // A V-hat already within the bounds is left as it is (its own average, not the window's).
  HeadState q = Head(5, {0, 0, 5}, 0.9);
  q.recent = Track(walk, n, {0, 0, 10}, n, w);
  EXPECT_FALSE(ResettleIfStopped(&q, p));
  EXPECT_NEAR(q.VHat().z(), 5, 1e-9);
  // Stopped for less than the window: kept.
  HeadState y = Head(6, {0, 0, -300}, 0.9);
  y.recent = Track(walk, n, still, n / 2, w);
  EXPECT_FALSE(ResettleIfStopped(&y, p));
}

TEST(Horopter, OffsetKeepsTheTargetInsideWithMargin) {
  const TrackerParams p;  // margin 8, 48 disparities
  // No target: the default offset.
  EXPECT_EQ(ChooseHoropterOffset(std::nullopt, {}, 17, 48, p), 0);
  // A far head (13 px): offset 0 keeps it inside [8, 40].
  EXPECT_EQ(ChooseHoropterOffset(13.0, {}, 0, 48, p), 0);
  // Very far (3 px): offset cannot go below 0.
  EXPECT_EQ(ChooseHoropterOffset(3.0, {}, 20, 48, p), 0);
  // A near head at 577 * 90 / 500 = 103.9 px: offset in [64, 95]; from 0 the nearest is 64.
  const int o = ChooseHoropterOffset(103.9, {}, 0, 48, p);
  EXPECT_EQ(o, 64);
  EXPECT_GE(103.9, o + 8);
  EXPECT_LE(103.9, o + 48 - 8);
  // Continuity: a current offset that still keeps the head inside is kept.
  EXPECT_EQ(ChooseHoropterOffset(103.9, {}, 80, 48, p), 80);
  // Among feasible offsets, the one that covers another head wins.
  EXPECT_EQ(ChooseHoropterOffset(103.9, {60.0}, 90, 48, p), 90);  // 60 cannot be covered
  EXPECT_EQ(ChooseHoropterOffset(103.9, {70.0}, 90, 48, p), 70);
  EXPECT_EQ(ChooseHoropterOffset(103.9, {120.0}, 64, 48, p), 73);
}

}  // namespace interest_test
}  // namespace heed

namespace heed {
namespace interest_test {

// profile_faces: a head state on a person's body (under their head, at their depth) gets no
// profile try; a head beside them, behind them, above them or under a head without a face does.
TEST(ProfileFaces, UnderAPersonsHeadIsTheirBody) {
  const TrackerParams p;
  HeadState person;
  person.id = 1;
  person.T_mm = Eigen::Vector3d(0, -100, 2200);  // y down: the head
  person.since_face_s = 0.5;
  HeadState chest;
  chest.id = 2;
  chest.T_mm = Eigen::Vector3d(130, 440, 2230);  // 540 mm lower, 130 mm across: the shirt
  const std::vector<HeadState> heads = {person, chest};
  EXPECT_TRUE(UnderAPersonsHead(chest, heads, p));
  EXPECT_FALSE(UnderAPersonsHead(person, heads, p));  // above, not under
  HeadState beside = chest;
  beside.T_mm.x() = 1100;  // a second person next to them
  EXPECT_FALSE(UnderAPersonsHead(beside, {person, beside}, p));
  HeadState behind = chest;
  behind.T_mm.z() = 3000;  // further back: someone else
  EXPECT_FALSE(UnderAPersonsHead(behind, {person, behind}, p));
  HeadState level = chest;
  level.T_mm.y() = -100 + 0.5 * p.head_height_mm;  // less than a head height lower
  EXPECT_FALSE(UnderAPersonsHead(level, {person, level}, p));
  HeadState faceless = person;
  faceless.since_face_s = kNever;  // the state above never showed a face: not a person
  EXPECT_FALSE(UnderAPersonsHead(chest, {faceless, chest}, p));
}

// centre_lead_adapt: the lead shortens while the unit, turning, has run ahead of the head along
// its motion, grows back (never over centre_lead_s) while it lags, holds while the unit is still
// or the head crosses the view slowly, and starts again when the head stands still.
TEST(CentreLead, AdaptsToTheHeadsOffsetAlongItsMotion) {
  const TrackerParams p = TrackerParams::ForProfile(TrackerProfile::kHeed);
  const CameraModel cam;
  HeadState h = Head(1, {1400, 0, 0}, 0.6);  // walking right at 2 m: 0.7 rad/s across the view
  const double behind_u = -20;               // px left of the centre: behind the motion
  h.T_mm = Eigen::Vector3d(behind_u / cam.fx_px * 2000, 0, 2000);
  const double shorter = AdaptLead(p.centre_lead_s, h, cam, p, /*unit_moving=*/true);
  EXPECT_NEAR(shorter, p.centre_lead_s + p.centre_lead_gain * std::atan(behind_u / cam.fx_px) / 0.7,
              1e-3);
  EXPECT_LT(shorter, p.centre_lead_s);
  EXPECT_EQ(AdaptLead(0.1, h, cam, p, /*unit_moving=*/false), 0.1);  // the unit is still
  h.T_mm.x() = 40 / cam.fx_px * 2000;                                // ahead: the unit lags
  const double longer = AdaptLead(0.1, h, cam, p, true);
  EXPECT_GT(longer, 0.1);
  EXPECT_LE(AdaptLead(p.centre_lead_s, h, cam, p, true), p.centre_lead_s);
  h.T_mm.x() = -200 / cam.fx_px * 2000;  // far behind: the lead at 0, not negative
  EXPECT_EQ(AdaptLead(0.1, h, cam, p, true), 0.0);
  // AimPoint uses the lead given.
  EXPECT_NEAR((AimPoint(h, p, 0.1) - h.T_mm).x(), 140, 1e-6);
  EXPECT_NEAR((AimPoint(h, p) - h.T_mm).x(), 1400 * p.centre_lead_s, 1e-6);
  HeadState slow = Head(1, {300, 0, 0}, 0.6);  // 0.15 rad/s: under the adapting rate
  slow.T_mm = h.T_mm;
  EXPECT_EQ(AdaptLead(0.1, slow, cam, p, true), 0.1);
  const HeadState still = Head(1, {10, 0, 0}, 0.6);
  EXPECT_EQ(AdaptLead(0.1, still, cam, p, true), p.centre_lead_s);
  TrackerParams seed = TrackerParams::ForProfile(TrackerProfile::kSeed);
  EXPECT_FALSE(seed.centre_lead_adapt);
  EXPECT_EQ(AdaptLead(0.1, h, cam, seed, true), seed.centre_lead_s);
}

// group_view: two or three people who count (a face within gamma_face_s) and fit in the view
// with the margin are framed at the middle of their bearings; too wide a group, one person, or
// a head state that never showed a face (not a person) gives no group.
TEST(Interest, GroupAimPointFramesAGroupThatFits) {
  const TrackerParams heed;
  ASSERT_TRUE(heed.group_view);
  ASSERT_FALSE(kSeed.group_view);
  const CameraModel camera;  // 320 px at f = 577: 31 degrees across
  std::vector<HeadState> heads;
  auto person = [&heads](int id, double x, double z) {
    heads.emplace_back();
    heads.back().id = id;
    heads.back().T_mm = Eigen::Vector3d(x, -100, z);
    heads.back().since_face_s = 0.5;
  };
  // Three people 1.1 m across at 3 m (group_face_turn): 20.8 degrees, within 0.8 of 31.
  person(1, 550, 3000);
  person(2, -550, 3000);
  person(3, 450, 3450);
  auto aim = GroupAimPoint(heads, camera, heed);
  ASSERT_TRUE(aim);
  EXPECT_NEAR(std::atan2(aim->x(), aim->z()), 0.0, 1e-9);  // the middle of +-10.4 degrees
  EXPECT_NEAR(aim->z(), (3000 + 3000 + 3450) / 3.0, 1e-9);
  EXPECT_NEAR(aim->y() / aim->z(),
              std::tan(0.5 * (std::atan2(-100.0, 3000.0) + std::atan2(-100.0, 3450.0))), 1e-9);
  // A head state that never showed a face does not widen the group.
  person(4, -2500, 3000);
  heads.back().since_face_s = kNever;
  EXPECT_TRUE(GroupAimPoint(heads, camera, heed));
  // Someone 1.6 m to the side: 38 degrees across, no group.
  heads.back().since_face_s = 0.1;
  EXPECT_FALSE(GroupAimPoint(heads, camera, heed));
  // The margin: 20.8 degrees fit within 1 - 2 x 0.1 of the view, not within 1 - 2 x 0.2.
  heads.resize(2);
  EXPECT_TRUE(GroupAimPoint(heads, camera, heed));
  TrackerParams wide = heed;
  wide.group_view_margin_fraction = 0.2;
  EXPECT_FALSE(GroupAimPoint(heads, camera, wide));
  // One person is not a group.
  heads.resize(1);
  EXPECT_FALSE(GroupAimPoint(heads, camera, heed));
}

}  // namespace interest_test
}  // namespace heed
