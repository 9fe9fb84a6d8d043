// The engagement state machine (engagement.h): its transition table, exhaustively, the evidence
// drawn from interest and its hysteresis, and a person's levels over a run.
#include "heed/tracker/engagement.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed {
namespace engagement_test {

using L = EngagementLevel;
using E = InterestEvidence;

constexpr L kLevels[] = {L::kUnknown, L::kDisengaged, L::kEngaging, L::kEngaged, L::kDisengaging};
constexpr E kEvidence[] = {E::kAbsent,           E::kNone, E::kNear,
                           E::kHeldByHysteresis, E::kHeld, E::kBusy};

TEST(Engagement, NamesAreRos4HriLevelsWithTheirNumbers) {
  EXPECT_STREQ(ToString(L::kUnknown), "UNKNOWN");
  EXPECT_STREQ(ToString(L::kDisengaged), "DISENGAGED");
  EXPECT_STREQ(ToString(L::kEngaging), "ENGAGING");
  EXPECT_STREQ(ToString(L::kEngaged), "ENGAGED");
  EXPECT_STREQ(ToString(L::kDisengaging), "DISENGAGING");
  // hri_msgs/EngagementLevel: UNKNOWN 0, DISENGAGED 1, ENGAGING 2, ENGAGED 3, DISENGAGING 4.
  EXPECT_EQ(static_cast<int>(L::kUnknown), 0);
  EXPECT_EQ(static_cast<int>(L::kDisengaging), 4);
}

// Every (from, to) pair, against the table written out by hand (rows: from, columns: to, in the
// order UNKNOWN, DISENGAGED, ENGAGING, ENGAGED, DISENGAGING).
TEST(Engagement, LegalTransitionTableIsExactlyTheDocumentedOne) {
  const bool legal[5][5] = {
      {1, 1, 0, 0, 0},  // UNKNOWN -> DISENGAGED
      {1, 1, 1, 0, 0},  // DISENGAGED -> ENGAGING
      {1, 1, 1, 1, 0},  // ENGAGING -> ENGAGED | DISENGAGED
      {1, 0, 0, 1, 1},  // ENGAGED -> DISENGAGING
      {1, 1, 0, 1, 1},  // DISENGAGING -> ENGAGED | DISENGAGED
  };
  for (int from = 0; from < kEngagementLevelCount; ++from) {
    for (int to = 0; to < kEngagementLevelCount; ++to) {
      EXPECT_EQ(IsLegalTransition(kLevels[from], kLevels[to]), legal[from][to])
          << ToString(kLevels[from]) << " -> " << ToString(kLevels[to]);
    }
  }
}

// Every (level, evidence) pair: the documented next level, and it is always a legal step.
TEST(Engagement, NextLevelTableIsExactlyTheDocumentedOneAndAlwaysLegal) {
  // Rows: current level; columns: absent, none, near, held by hysteresis, held, busy.
  const L next[5][6] = {
      {L::kUnknown, L::kDisengaged, L::kDisengaged, L::kDisengaged, L::kDisengaged, L::kDisengaged},
      {L::kUnknown, L::kDisengaged, L::kEngaging, L::kEngaging, L::kEngaging, L::kDisengaged},
      {L::kUnknown, L::kDisengaged, L::kEngaging, L::kEngaged, L::kEngaged, L::kDisengaged},
      {L::kUnknown, L::kDisengaging, L::kDisengaging, L::kDisengaging, L::kEngaged,
       L::kDisengaging},
      {L::kUnknown, L::kDisengaged, L::kDisengaged, L::kDisengaging, L::kEngaged, L::kDisengaged},
  };
  for (int l = 0; l < kEngagementLevelCount; ++l) {
    for (int e = 0; e < kInterestEvidenceCount; ++e) {
      const L got = NextEngagement(kLevels[l], kEvidence[e]);
      EXPECT_EQ(got, next[l][e]) << ToString(kLevels[l]) << " + " << ToString(kEvidence[e]);
      EXPECT_TRUE(IsLegalTransition(kLevels[l], got))
          << ToString(kLevels[l]) << " + " << ToString(kEvidence[e]) << " -> " << ToString(got);
    }
  }
}

// Held evidence, kept long enough, reaches ENGAGED from anywhere; none reaches DISENGAGED.
TEST(Engagement, SteadyEvidenceSettles) {
  for (L start : kLevels) {
    L l = start;
    for (int i = 0; i < 4; ++i) l = NextEngagement(l, E::kHeld);
    EXPECT_EQ(l, L::kEngaged) << ToString(start);
    for (int i = 0; i < 4; ++i) l = NextEngagement(l, E::kNone);
    EXPECT_EQ(l, L::kDisengaged) << ToString(start);
  }
}

HeadReport Head(int id, double v_lat_mm_s, double f_hat, double age_s = 10.0) {
  HeadReport h;
  h.id = id;
  h.age_s = age_s;
  h.v_hat_L_mm_s = Eigen::Vector3d(v_lat_mm_s, 0.0, 0.0);
  h.f_hat = f_hat;
  return h;
}

// Defaults: eta_lat 50 mm/s, theta_face 0.5, hysteresis 2 (relaxed: 100 mm/s, 0.25).
TEST(Engagement, EvidenceFollowsTheInterestCriterionAndItsHysteresis) {
  const TrackerParams p;
  EXPECT_EQ(EvidenceFor(Head(1, 10.0, 0.9), 1, p), E::kHeld);
  EXPECT_EQ(EvidenceFor(Head(1, 70.0, 0.9), 1, p), E::kHeldByHysteresis);  // in the band
  EXPECT_EQ(EvidenceFor(Head(1, 10.0, 0.3), 1, p), E::kHeldByHysteresis);  // f-hat in the band
  EXPECT_EQ(EvidenceFor(Head(1, 10.0, 0.9), 2, p), E::kNear);              // strict, another holds
  EXPECT_EQ(EvidenceFor(Head(1, 70.0, 0.9), std::nullopt, p), E::kNear);
  EXPECT_EQ(EvidenceFor(Head(1, 150.0, 0.9), std::nullopt, p), E::kNone);
  EXPECT_EQ(EvidenceFor(Head(1, 10.0, 0.1), std::nullopt, p), E::kNone);
  // The heed profile's interest_evidence: a head younger than interest_min_age_s never meets
  // the strict criterion, so holding the status it is only held by the hysteresis.
  EXPECT_EQ(EvidenceFor(Head(1, 10.0, 0.9, 0.1), 1, p), E::kHeldByHysteresis);
  EXPECT_EQ(
      EvidenceFor(Head(1, 10.0, 0.9, 0.1), 1, TrackerParams::ForProfile(TrackerProfile::kSeed)),
      E::kHeld);
}

// busy_motion's busy head: present but occupied. It is kBusy unless it holds the status (which
// the tracker never grants a busy head), whatever its V-hat and f-hat say.
TEST(Engagement, BusyHeadIsBusyEvidence) {
  const TrackerParams p;
  HeadReport h = Head(1, 10.0, 0.9);
  h.busy = true;
  EXPECT_EQ(EvidenceFor(h, std::nullopt, p), E::kBusy);
  EXPECT_EQ(EvidenceFor(h, 2, p), E::kBusy);
  EXPECT_EQ(EvidenceFor(h, 1, p), E::kHeld);
  h.busy = false;
  EXPECT_EQ(EvidenceFor(h, std::nullopt, p), E::kNear);
  EXPECT_STREQ(ToString(E::kBusy), "busy");
}

TrackerOutput Output(std::vector<HeadReport> heads, std::optional<int> interested) {
  TrackerOutput o;
  o.heads = std::move(heads);
  o.interested_id = interested;
  return o;
}

TEST(Engagement, TrackerFollowsAPersonThroughARunAndForgetsTheLost) {
  EngagementTracker tracker{TrackerParams{}};
  auto step = [&](std::vector<HeadReport> heads, std::optional<int> interested) {
    return tracker.Update(Output(std::move(heads), interested));
  };
  // Appears walking, slows, gets interest, keeps it on hysteresis, loses it, is lost.
  auto r = step({Head(3, 300.0, 0.0)}, std::nullopt);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].id, 3);
  EXPECT_EQ(r[0].level, L::kDisengaged);
  EXPECT_TRUE(r[0].changed);
  EXPECT_EQ(step({Head(3, 300.0, 0.0)}, std::nullopt)[0].changed, false);
  EXPECT_EQ(step({Head(3, 70.0, 0.6)}, std::nullopt)[0].level, L::kEngaging);
  EXPECT_EQ(step({Head(3, 10.0, 0.9)}, 3)[0].level, L::kEngaged);
  EXPECT_EQ(step({Head(3, 70.0, 0.9)}, 3)[0].level, L::kDisengaging);
  EXPECT_EQ(step({Head(3, 10.0, 0.9)}, 3)[0].level, L::kEngaged);
  EXPECT_EQ(step({Head(3, 300.0, 0.9)}, std::nullopt)[0].level, L::kDisengaging);
  EXPECT_EQ(step({Head(3, 300.0, 0.9)}, std::nullopt)[0].level, L::kDisengaged);
  // A second head appears while the first is lost: the lost one is reported UNKNOWN once.
  r = step({Head(5, 300.0, 0.0)}, std::nullopt);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, 3);
  EXPECT_EQ(r[0].level, L::kUnknown);
  EXPECT_TRUE(r[0].changed);
  EXPECT_EQ(r[1].id, 5);
  EXPECT_EQ(r[1].level, L::kDisengaged);
  r = step({Head(5, 300.0, 0.0)}, std::nullopt);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].id, 5);
}

// A person who starts to drink: the interest status goes (busy_motion), the level falls from
// ENGAGED through DISENGAGING to DISENGAGED, and every step of it reports the person busy; when
// the drink ends the level climbs back through ENGAGING, as for any returning interest.
TEST(Engagement, TrackerReportsABusyPersonAndLetsTheLevelFall) {
  EngagementTracker tracker{TrackerParams{}};
  auto step = [&](bool busy, std::optional<int> interested) {
    HeadReport h = Head(4, 10.0, 0.9);
    h.busy = busy;
    const auto r = tracker.Update(Output({h}, interested));
    EXPECT_EQ(r.size(), 1u);
    return r.empty() ? PersonEngagement{} : r[0];
  };
  step(false, 4);
  step(false, 4);
  EXPECT_EQ(step(false, 4).level, L::kEngaged);
  PersonEngagement e = step(true, std::nullopt);
  EXPECT_EQ(e.level, L::kDisengaging);
  EXPECT_TRUE(e.busy);
  e = step(true, std::nullopt);
  EXPECT_EQ(e.level, L::kDisengaged);
  EXPECT_TRUE(e.busy);
  // Without busy the same head (strict criterion met, another's status or none) is near:
  // ENGAGING.
  e = step(false, std::nullopt);
  EXPECT_EQ(e.level, L::kEngaging);
  EXPECT_FALSE(e.busy);
  EXPECT_EQ(step(false, 4).level, L::kEngaged);
}

}  // namespace engagement_test
}  // namespace heed
