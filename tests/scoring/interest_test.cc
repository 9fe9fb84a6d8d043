// Interest and centring metrics on a hand-made 12-frame timeline (frames every 0.25 s).

#include "heed/scoring/interest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/scoring/centring.h"

namespace heed::scoring {
namespace interest_test {

using ::testing::HasSubstr;

constexpr double kDt = 0.25;  // exact in binary, so times and durations compare exactly

AttentionFrame F(int i, std::vector<int> intent, bool attending, std::optional<int> gt,
                 std::vector<FaceCentre> faces = {}) {
  return AttentionFrame{i * kDt, std::move(intent), attending, gt, std::move(faces)};
}

// frame | intent | attended | class
//   0   |  -     |  -       | TN
//   1   |  1     |  -       | FN
//   2   |  1     |  2       | FP + FN (wrong person)
//   3   |  1     |  1       | TP
//   4   |  1     |  1       | TP
//   5   |  -     |  1       | FP (attention without intent)
//   6   |  -     |  ?       | FP (attending a head that matches no person)
//   7   |  -     |  -       | TN
//   8   |  2     |  -       | FN
//   9   |  2     |  2       | TP
//  10   |  1, 2  |  2       | TP
//  11   |  1, 2  |  2       | TP
// Face centres (320x240, centre 160,120, band +-32 x +-24) of the attended person:
//   2: (250,120) no; 3: (200,120) no; 4: (180,130) yes; 5: (160,120) yes; 9: none listed;
//   10: (192,144) yes (on the band edge); 11: (100,120) no.
std::vector<AttentionFrame> Timeline() {
  return {
      F(0, {}, false, {}),
      F(1, {1}, false, {}),
      F(2, {1}, true, 2, {{2, 250, 120}, {1, 50, 100}}),
      F(3, {1}, true, 1, {{1, 200, 120}}),
      F(4, {1}, true, 1, {{1, 180, 130}}),
      F(5, {}, true, 1, {{1, 160, 120}}),
      F(6, {}, true, {}),
      F(7, {}, false, {}),
      F(8, {2}, false, {}),
      F(9, {2}, true, 2),
      F(10, {1, 2}, true, 2, {{2, 192, 144}}),
      F(11, {2, 1}, true, 2, {{2, 100, 120}}),
  };
}

TEST(InterestTest, FrameClassesAndScores) {
  const InterestMetrics m = ComputeInterestMetrics(Timeline());
  EXPECT_EQ(m.frames, 12);
  EXPECT_EQ(m.tp, 5);  // 3, 4, 9, 10, 11
  EXPECT_EQ(m.fp, 3);  // 2, 5, 6
  EXPECT_EQ(m.fn, 3);  // 1, 2, 8
  EXPECT_EQ(m.tn, 2);  // 0, 7
  EXPECT_DOUBLE_EQ(m.precision, 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(m.recall, 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(m.f1, 10.0 / 16.0);  // 2 TP / (2 TP + FP + FN)
}

TEST(InterestTest, IntervalsAndOnsetLatency) {
  const InterestMetrics m = ComputeInterestMetrics(Timeline());
  // Person 1: frames 1-4 (0.25 - 1.25 s), attended first at frame 3: latency 0.5 s.
  // Person 2: frames 8-11 (2.0 - 3.0 s), attended at frame 9: latency 0.25 s.
  // Person 1 again: frames 10-11 (2.5 - 3.0 s), never attended.
  ASSERT_EQ(m.intervals.size(), 3u);
  EXPECT_EQ(m.intervals[0].gt_id, 1);
  EXPECT_EQ(m.intervals[0].first_frame, 1);
  EXPECT_EQ(m.intervals[0].last_frame, 4);
  EXPECT_DOUBLE_EQ(m.intervals[0].start_s, 0.25);
  EXPECT_DOUBLE_EQ(m.intervals[0].end_s, 1.25);
  EXPECT_EQ(m.intervals[0].latency_s, 0.5);
  EXPECT_EQ(m.intervals[1].gt_id, 2);
  EXPECT_DOUBLE_EQ(m.intervals[1].start_s, 2.0);
  EXPECT_DOUBLE_EQ(m.intervals[1].end_s, 3.0);  // last frame lasts as long as the one before
  EXPECT_EQ(m.intervals[1].latency_s, 0.25);
  EXPECT_EQ(m.intervals[2].gt_id, 1);
  EXPECT_EQ(m.intervals[2].first_frame, 10);
  EXPECT_FALSE(m.intervals[2].latency_s.has_value());
  EXPECT_EQ(m.intervals_attended, 2);
  EXPECT_EQ(m.intervals_never_attended, 1);
  EXPECT_EQ(m.mean_latency_s, 0.375);    // (0.5 + 0.25) / 2
  EXPECT_EQ(m.median_latency_s, 0.375);  // mean of the two middle values
  EXPECT_EQ(m.max_latency_s, 0.5);
}

TEST(InterestTest, AttentionTimeAndSwitches) {
  const InterestMetrics m = ComputeInterestMetrics(Timeline());
  // Without intent: frame 2 (person 2) + frame 5 (person 1) = 2 * 0.25 s. No person: frame 6.
  EXPECT_DOUBLE_EQ(m.attention_without_intent_s, 0.5);
  EXPECT_DOUBLE_EQ(m.attention_unmatched_s, 0.25);
  // Attended ids over frames that have one: 2 1 1 1 (6 skipped) 2 2 2 -> 2 switches.
  EXPECT_EQ(m.attention_switches, 2);
  ASSERT_EQ(m.per_person.size(), 2u);
  const InterestPerPerson& p1 = m.per_person[0];
  EXPECT_EQ(p1.gt_id, 1);
  EXPECT_EQ(p1.intent_frames, 6);  // 1-4, 10, 11
  EXPECT_DOUBLE_EQ(p1.intent_s, 1.5);
  EXPECT_EQ(p1.attended_frames, 3);  // 3, 4, 5
  EXPECT_DOUBLE_EQ(p1.attended_s, 0.75);
  EXPECT_EQ(p1.attended_with_intent_frames, 2);
  EXPECT_DOUBLE_EQ(p1.attended_without_intent_s, 0.25);
  EXPECT_EQ(p1.intervals, 2);
  EXPECT_EQ(p1.intervals_attended, 1);
  EXPECT_EQ(p1.mean_latency_s, 0.5);
  const InterestPerPerson& p2 = m.per_person[1];
  EXPECT_EQ(p2.attended_frames, 4);  // 2, 9, 10, 11
  EXPECT_EQ(p2.attended_with_intent_frames, 3);
  EXPECT_DOUBLE_EQ(p2.attended_without_intent_s, 0.25);
  EXPECT_EQ(p2.mean_latency_s, 0.25);
}

TEST(InterestTest, EmptyAndQuietSequences) {
  const InterestMetrics none = ComputeInterestMetrics({});
  EXPECT_EQ(none.frames, 0);
  EXPECT_DOUBLE_EQ(none.f1, 0.0);
  EXPECT_FALSE(none.mean_latency_s.has_value());
  // Nobody intends, nobody attended: all TN, scores 0 by the max(1, .) convention.
  const InterestMetrics quiet = ComputeInterestMetrics({F(0, {}, false, {}), F(1, {}, false, {})});
  EXPECT_EQ(quiet.tn, 2);
  EXPECT_DOUBLE_EQ(quiet.precision, 0.0);
}

TEST(InterestTest, MapsTrackerIdsThroughMatches) {
  const FrameMatches matches = {{1, 10, 0.9}, {2, 20, 0.7}};
  EXPECT_EQ(GtIdOfTracker(matches, 20), 2);
  EXPECT_FALSE(GtIdOfTracker(matches, 30).has_value());
}

TEST(InterestTest, RejectsBadFrames) {
  try {
    ComputeInterestMetrics({F(0, {}, false, {}), F(0, {}, false, {})});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("attention frame 1: time_s = 0.000000 is not after"));
  }
  try {
    ComputeInterestMetrics({F(0, {3, 3}, false, {})});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("intent_gt_ids lists 3 twice"));
  }
  try {
    ComputeInterestMetrics({F(0, {}, false, 4)});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("attended_gt_id is set but attending is false"));
  }
}

TEST(CentringTest, CentredFractionAndAcquisition) {
  const CentringMetrics m = ComputeCentringMetrics(Timeline());
  // Attended persons in frames 2, 3, 4, 5, 9, 10, 11; centred in 4, 5, 10; no face in 9.
  EXPECT_EQ(m.attended_frames, 7);
  EXPECT_EQ(m.centred_frames, 3);
  EXPECT_EQ(m.no_face_frames, 1);
  EXPECT_DOUBLE_EQ(m.centred_fraction, 3.0 / 7.0);
  // |du| = 90, 40, 20, 0, 32, 60 px over 6 frames with a face; |dv| = 0, 0, 10, 0, 24, 0.
  EXPECT_NEAR(m.mean_abs_du_fraction, 242.0 / 320.0 / 6.0, 1e-12);
  EXPECT_NEAR(m.mean_abs_dv_fraction, 34.0 / 240.0 / 6.0, 1e-12);
  // First intent at frame 1 (0.25 s); person 1 intends and is centred at frame 4 (1.0 s).
  EXPECT_EQ(m.first_intent_s, 0.25);
  EXPECT_EQ(m.acquired_s, 1.0);
  EXPECT_EQ(m.time_to_acquire_s, 0.75);
  EXPECT_EQ(m.acquired_gt_id, 1);
  ASSERT_EQ(m.per_person.size(), 2u);
  EXPECT_EQ(m.per_person[0].gt_id, 1);
  EXPECT_DOUBLE_EQ(m.per_person[0].centred_fraction, 2.0 / 3.0);  // frames 4, 5 of 3, 4, 5
  EXPECT_DOUBLE_EQ(m.per_person[1].centred_fraction, 1.0 / 4.0);  // frame 10 of 2, 9, 10, 11
}

TEST(CentringTest, NarrowerBandAndOffCentrePrincipalPoint) {
  CentringParams p;
  p.band_fraction = 0.05;  // +-16 x +-12 px: only frame 5 (exactly centred) remains
  EXPECT_EQ(ComputeCentringMetrics(Timeline(), p).centred_frames, 1);
  p.band_fraction = 0.1;
  p.cx_px = 200.0;  // now frame 3 (u = 200) is centred and frame 4 (u = 180) still is
  const CentringMetrics m = ComputeCentringMetrics(Timeline(), p);
  EXPECT_EQ(m.acquired_s, 0.75);
}

TEST(CentringTest, NeverAcquired) {
  const CentringMetrics m =
      ComputeCentringMetrics({F(0, {1}, true, 1, {{1, 0, 0}}), F(1, {1}, false, {})});
  EXPECT_EQ(m.first_intent_s, 0.0);
  EXPECT_FALSE(m.acquired_s.has_value());
  EXPECT_FALSE(m.time_to_acquire_s.has_value());
}

TEST(CentringTest, RejectsBadParamsAndFaces) {
  CentringParams p;
  p.band_fraction = 0.0;
  try {
    ComputeCentringMetrics({}, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("CentringParams.band_fraction = 0.000000"));
  }
  p = CentringParams{};
  p.cx_px = 400.0;
  try {
    ComputeCentringMetrics({}, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("CentringParams.cx_px = 400.000000"));
  }
  try {
    ComputeCentringMetrics({F(0, {}, true, 1, {{1, 1, 1}, {1, 2, 2}})});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("attention frame 0: face centre of 1 is listed twice"));
  }
}

}  // namespace interest_test
}  // namespace heed::scoring
