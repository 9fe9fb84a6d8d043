// The interest criterion with hysteresis, the fallback criterion, the tracked head (seed 2.2.4),
// and the horopter offset choice (2.1.3).
#include <gtest/gtest.h>

#include "heed/tracker/control.h"

namespace heed {
namespace {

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

}  // namespace
}  // namespace heed
