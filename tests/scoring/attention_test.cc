// Attention over time, following, engagement and per-person scores on hand-made timelines whose
// answers are worked out in the comments (frames every 0.25 s, exact in binary).
#include "heed/scoring/attention.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/scoring/centring.h"
#include "heed/scoring/json.h"
#include "heed/scoring/run_metrics.h"

namespace heed::scoring {
namespace attention_test {

using ::testing::Contains;
using ::testing::ElementsAre;

constexpr double kDt = 0.25;
constexpr double kRad = 3.14159265358979323846 / 180.0;

AttentionFrame At(int i) {
  AttentionFrame f;
  f.time_s = i * kDt;
  return f;
}

// frame:     0  1  2  3  4  5  6
// visible:   -  1  12 12 12 12 123
// tracked:   -  -  -  1  1  1  1
std::vector<AttentionFrame> EnteringTheView() {
  std::vector<AttentionFrame> frames;
  const std::vector<std::vector<int>> visible = {{},     {1},    {1, 2},   {1, 2},
                                                 {1, 2}, {1, 2}, {1, 2, 3}};
  for (int i = 0; i < 7; ++i) {
    AttentionFrame f = At(i);
    f.visible_gt_ids = visible[i];
    if (i >= 3) f.tracked_gt_ids = {1};
    frames.push_back(f);
  }
  return frames;
}

// Person 1 enters at 0.25 and is tracked at 0.75 (0.5 s); 2 enters at 0.5, 3 at 1.5, never
// tracked.
TEST(AttentionTest, TimeToFirstTrackFromEnteringTheView) {
  const std::vector<AttentionFrame> frames = EnteringTheView();
  const AttentionMetrics m = ComputeAttentionMetrics(frames);
  ASSERT_EQ(m.first_track.size(), 3u);
  EXPECT_EQ(m.first_track[0].entered_view_s, 0.25);
  EXPECT_EQ(m.first_track[0].first_tracked_s, 0.75);
  EXPECT_EQ(m.first_track[0].time_to_first_track_s, 0.5);
  EXPECT_EQ(m.first_track[1].entered_view_s, 0.5);
  EXPECT_FALSE(m.first_track[1].time_to_first_track_s.has_value());
  EXPECT_EQ(m.first_track[2].entered_view_s, 1.5);
  EXPECT_EQ(m.time_to_first_track_max_s, 0.5);
  EXPECT_EQ(m.persons_never_tracked, 2);
}

// frame:      0  1  2  3  4  5  6  7  8  9  10
// intent:     -  1  1  1  1  1  1  -  2  2  -
// attended:   -  -  1  -  -  1  1  1  1  -  -     (tracker ids 10, 11, 11, 10, 10)
// Person 1's interval is frames 1..6, [0.25, 1.75): first attended at 0.5 (latency 0.25), then
// lost in frames 3 and 4 (one gap of 0.5 s), attended 3 of 6 frames (0.5). Attention stays
// through frames 7 and 8 and is off at frame 9 (2.25): off latency 2.25 - 1.75 = 0.5.
// Person 2's interval, frames 8..9, is never attended; its last frame does not attend person 2:
// off latency 0. Switches of the tracker id on person 1: 10 -> 11 -> 10, two.
std::vector<AttentionFrame> Intervals() {
  const std::vector<std::vector<int>> intent = {{}, {1}, {1}, {1}, {1}, {1}, {1}, {}, {2}, {2}, {}};
  const std::vector<std::optional<int>> attended = {{}, {}, 1, {}, {}, 1, 1, 1, 1, {}, {}};
  const std::vector<std::optional<int>> tracker = {{}, {}, 10, {}, {}, 11, 11, 10, 10, {}, {}};
  std::vector<AttentionFrame> frames;
  for (int i = 0; i < 11; ++i) {
    AttentionFrame f = At(i);
    f.intent_gt_ids = intent[i];
    f.attending = attended[i].has_value();
    f.attended_gt_id = attended[i];
    f.attended_tracker_id = tracker[i];
    frames.push_back(f);
  }
  return frames;
}

TEST(AttentionTest, IntervalsOnsetGapsAndSwitchOff) {
  const AttentionMetrics m = ComputeAttentionMetrics(Intervals());
  ASSERT_EQ(m.intervals.size(), 2u);
  const IntervalAttention& a = m.intervals[0];
  EXPECT_EQ(a.gt_id, 1);
  EXPECT_EQ(a.start_s, 0.25);
  EXPECT_EQ(a.end_s, 1.75);
  EXPECT_EQ(a.latency_s, 0.25);
  EXPECT_EQ(a.gaps, 1);
  EXPECT_EQ(a.gap_longest_s, 0.5);
  EXPECT_EQ(a.gap_total_s, 0.5);
  EXPECT_EQ(a.attended_fraction, 0.5);
  EXPECT_EQ(a.off_latency_s, 0.5);
  const IntervalAttention& b = m.intervals[1];
  EXPECT_EQ(b.gt_id, 2);
  EXPECT_FALSE(b.latency_s.has_value());
  EXPECT_EQ(b.gaps, 0);
  EXPECT_EQ(b.off_latency_s, 0.0);
  EXPECT_EQ(m.off_latency_max_s, 0.5);
  EXPECT_EQ(m.off_latency_median_s, 0.25);
  EXPECT_EQ(m.gaps, 1);
  EXPECT_EQ(m.gap_longest_s, 0.5);
  EXPECT_EQ(m.attending_s, 1.25);  // frames 2, 5, 6, 7, 8
  EXPECT_EQ(m.attended_idsw, 2);
  EXPECT_EQ(AttendedIdentitySwitches(Intervals(), 1), 2);
  EXPECT_EQ(AttendedIdentitySwitches(Intervals(), 2), 0);
}

// A gap that lasts to the interval's end counts; attention that lasts to the run's end has no
// switch-off time. Intent frames 0..3, attended 0, 1 and from 3 on to the last frame 5:
// gap frame 2 (0.25 s); off latency empty.
TEST(AttentionTest, GapToTheEndAndAttentionThatNeverSwitchesOff) {
  std::vector<AttentionFrame> frames;
  for (int i = 0; i < 6; ++i) {
    AttentionFrame f = At(i);
    if (i <= 3) f.intent_gt_ids = {1};
    f.attending = i != 2;
    if (f.attending) f.attended_gt_id = 1;
    frames.push_back(f);
  }
  AttentionMetrics m = ComputeAttentionMetrics(frames);
  ASSERT_EQ(m.intervals.size(), 1u);
  EXPECT_EQ(m.intervals[0].gap_total_s, 0.25);
  EXPECT_FALSE(m.intervals[0].off_latency_s.has_value());
  EXPECT_FALSE(m.off_latency_max_s.has_value());
  // Lost in frames 2 and 3, to the interval's end: a 0.5 s gap.
  frames[3].attending = false;
  frames[3].attended_gt_id.reset();
  m = ComputeAttentionMetrics(frames);
  EXPECT_EQ(m.intervals[0].gaps, 1);
  EXPECT_EQ(m.intervals[0].gap_longest_s, 0.5);
  EXPECT_EQ(m.intervals[0].off_latency_s, 0.0);
}

// Pan bearing 0, 10, 20, 20, -, 20 deg; measured 0, 4, 16, 24, -, 30; tilt 5 throughout.
// Lag 0, 6, 4, 4, 10: peak 10, median 4. Moving right each frame; ahead of the bearing only at
// frame 3 (24 - 20 = 4): overshoot 4. Frame 5 follows a frame that did not, so its 10 is lag,
// not overshoot. Tilt never moves: no overshoot, no lag.
TEST(FollowingTest, LagAndOvershootOfThePanTilt) {
  const std::vector<double> bearing = {0, 10, 20, 20, 0, 20};
  const std::vector<double> pan = {0, 4, 16, 24, 0, 30};
  std::vector<AttentionFrame> frames;
  for (int i = 0; i < 6; ++i) {
    AttentionFrame f = At(i);
    f.pan_rad = pan[i] * kRad;
    f.tilt_rad = 5 * kRad;
    if (i != 4) {
      f.followed_gt_id = 1;
      f.bearings = {{1, bearing[i] * kRad, 5 * kRad}, {2, -40 * kRad, 0.0}};
    }
    frames.push_back(f);
  }
  const FollowingMetrics m = ComputeFollowingMetrics(frames);
  EXPECT_EQ(m.frames, 5);
  EXPECT_NEAR(*m.pan_lag_peak_deg, 10.0, 1e-9);
  EXPECT_NEAR(*m.pan_lag_median_deg, 4.0, 1e-9);
  EXPECT_NEAR(*m.pan_overshoot_deg, 4.0, 1e-9);
  EXPECT_NEAR(*m.tilt_lag_peak_deg, 0.0, 1e-9);
  EXPECT_EQ(*m.tilt_overshoot_deg, 0.0);
  // Nobody followed: nothing measured.
  EXPECT_FALSE(ComputeFollowingMetrics({At(0), At(1)}).pan_lag_peak_deg.has_value());
}

// frame:     0  1  2  3  4    5      6
// intent:    -  1  1  1  1    -      -
// engaged:   -  -  1  1  1,2  1,(?)  -      (? an engaged head matching nobody)
// TP 3 (frames 2-4), FN 1 (frame 1), FP 3 (2 at frame 4, 1 and ? at frame 5).
// precision 3/6, recall 3/4, F1 6/10; engaged without intent 0.5 s; onset 0.25 s; the
// interval ends at 1.25 and engagement is gone at frame 6 (1.5): 0.25 s to disengage.
TEST(EngagementTest, EngagedHeadsAgainstIntent) {
  const std::vector<std::vector<int>> engaged = {{}, {}, {1}, {1}, {1, 2}, {1}, {}};
  std::vector<AttentionFrame> frames;
  for (int i = 0; i < 7; ++i) {
    AttentionFrame f = At(i);
    if (i >= 1 && i <= 4) f.intent_gt_ids = {1};
    f.engaged_gt_ids = engaged[i];
    f.engaged_unmatched = i == 5 ? 1 : 0;
    frames.push_back(f);
  }
  const EngagementMetrics m = ComputeEngagementMetrics(frames);
  EXPECT_EQ(m.tp, 3);
  EXPECT_EQ(m.fn, 1);
  EXPECT_EQ(m.fp, 3);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.recall, 0.75);
  EXPECT_DOUBLE_EQ(m.f1, 0.6);
  EXPECT_EQ(m.engaged_without_intent_s, 0.5);
  EXPECT_EQ(m.intervals_engaged, 1);
  EXPECT_EQ(m.median_latency_s, 0.25);
  const AttentionMetrics a = ComputeAttentionMetrics(frames);
  ASSERT_EQ(a.intervals.size(), 1u);
  EXPECT_EQ(a.intervals[0].engaged_latency_s, 0.25);
  EXPECT_EQ(a.intervals[0].disengaged_latency_s, 0.25);
}

// Followed person 1: face centred (160,120), off-centre (250,120), no face; frame 3 follows
// nobody. 3 followed frames, 1 centred, 1 without a face.
TEST(CentringTest, CentringOverEveryFollowedFrame) {
  std::vector<AttentionFrame> frames = {At(0), At(1), At(2), At(3)};
  frames[0].face_centres_px = {{1, 160, 120}};
  frames[1].face_centres_px = {{1, 250, 120}};
  for (int i = 0; i < 3; ++i) frames[i].followed_gt_id = 1;
  frames[3].face_centres_px = {{1, 160, 120}};
  const CentringMetrics m = ComputeCentringMetrics(frames);
  EXPECT_EQ(m.followed_frames, 3);
  EXPECT_EQ(m.followed_centred_frames, 1);
  EXPECT_EQ(m.followed_no_face_frames, 1);
  EXPECT_DOUBLE_EQ(m.followed_centred_fraction, 1.0 / 3.0);
  EXPECT_EQ(m.attended_frames, 0);  // nobody deemed interested
}

// A group framed (320x240, margin 0.1: u in [32, 288], v in [24, 216]): frame 0 both tracked
// faces inside; frame 1 person 2's face at u = 300, past the margin; frame 2 nobody tracked;
// frame 3 person 2 tracked without a face in the image; frame 4 follows person 1, no group.
// 4 group frames, 1 framed; without group frames the fraction is empty.
TEST(CentringTest, AGroupIsFramedWhenEveryTrackedFaceIsInsideTheMargin) {
  std::vector<AttentionFrame> frames = {At(0), At(1), At(2), At(3), At(4)};
  frames[0].face_centres_px = {{1, 100, 120}, {2, 280, 200}};
  frames[1].face_centres_px = {{1, 100, 120}, {2, 300, 120}};
  frames[2].face_centres_px = {{1, 100, 120}};
  frames[3].face_centres_px = {{1, 100, 120}};
  for (int i = 0; i < 4; ++i) frames[i].framing_group = true;
  for (int i : {0, 1, 3}) frames[i].tracked_gt_ids = {1, 2};
  frames[4].followed_gt_id = 1;
  frames[4].face_centres_px = {{1, 160, 120}};
  frames[4].tracked_gt_ids = {1};
  CentringMetrics m = ComputeCentringMetrics(frames);
  EXPECT_EQ(m.group_frames, 4);
  EXPECT_EQ(m.group_framed_frames, 1);
  ASSERT_TRUE(m.group_framed_fraction.has_value());
  EXPECT_DOUBLE_EQ(*m.group_framed_fraction, 0.25);
  EXPECT_EQ(m.followed_frames, 1);

  CentringParams wide;
  wide.group_margin_fraction = 0.0;  // u = 300 is inside the image: frames 0 and 1 framed
  m = ComputeCentringMetrics(frames, wide);
  EXPECT_EQ(m.group_framed_frames, 2);

  frames.pop_back();
  for (AttentionFrame& f : frames) f.framing_group = false;
  m = ComputeCentringMetrics(frames);
  EXPECT_EQ(m.group_frames, 0);
  EXPECT_FALSE(m.group_framed_fraction.has_value());
  const nlohmann::json j = m;
  EXPECT_TRUE(j["group_framed_fraction"].is_null());

  wide.group_margin_fraction = 0.5;
  EXPECT_THROW(ComputeCentringMetrics(frames, wide), std::invalid_argument);
}

// The per-person scores of Intervals(), scored from frame 4 on (a window from t = 1.0): person
// 1's intent frames 4..6 (0.75 s), attended 5 and 6 with intent (recall 2/3); first attended at
// 1.25, 0.25 s after the window's start.
TEST(PersonScoresTest, GatheredPerPersonAndRelativeToTheWindow) {
  const std::vector<AttentionFrame> all = Intervals();
  const std::vector<AttentionFrame> window(all.begin() + 4, all.end());
  RunScores s;
  ScoreAttention(window, {}, {1, 2}, &s);
  ASSERT_EQ(s.persons.size(), 2u);
  const PersonScores& p = s.persons[0];
  EXPECT_EQ(p.gt_id, 1);
  EXPECT_EQ(p.intent_s, 0.75);
  EXPECT_DOUBLE_EQ(p.recall, 2.0 / 3.0);
  EXPECT_EQ(p.first_attended_s, 1.25);
  EXPECT_EQ(p.attended_after_s, 0.25);
  EXPECT_EQ(p.attended_idsw, 1);  // 11 -> 10
  EXPECT_EQ(p.off_latency_max_s, 0.5);
  EXPECT_FALSE(s.persons[1].first_attended_s.has_value());
  const nlohmann::json j = s;
  EXPECT_EQ(j["persons"]["1"]["attended_after_s"], 0.25);
}

// Pictures: frames 0-6, 0.25 s each, one picture listed from frame 1, wholly in view in frames
// 2, 3 and 5: 0.75 s; the count is the most listed in a frame.
TEST(PictureScoresTest, InViewSecondsCountFramesWithAPictureWhollyInView) {
  std::vector<AttentionFrame> frames = EnteringTheView();
  for (std::size_t i = 1; i < frames.size(); ++i) frames[i].pictures = 1;
  frames[4].pictures = 2;
  for (int i : {2, 3, 5}) frames[i].pictures_in_view = 1;
  RunScores s;
  ScoreAttention(frames, {}, {}, &s);
  EXPECT_EQ(s.pictures.count, 2);
  EXPECT_EQ(s.pictures.in_view_s, 0.75);
  const nlohmann::json j = s;
  EXPECT_EQ(j["pictures"]["in_view_s"], 0.75);
  ScoreAttention(EnteringTheView(), {}, {}, &s);  // no pictures: 0, not the last run's
  EXPECT_EQ(s.pictures.count, 0);
  EXPECT_EQ(s.pictures.in_view_s, 0.0);
}

// EnteringTheView, 0.25 s a frame: person 1 counts in frames 1-6 (1.5 s), 2 in 2-6 (1.25 s), 3 in
// frame 6 (0.25 s); person 4 never, so 0 s, where entered_view_s is null.
TEST(PersonScoresTest, InViewSecondsCountTheFramesWhereTheHeadCounts) {
  RunScores s;
  ScoreAttention(EnteringTheView(), {}, {1, 2, 3, 4}, &s);
  ASSERT_EQ(s.persons.size(), 4u);
  EXPECT_EQ(s.persons[0].in_view_s, 1.5);
  EXPECT_EQ(s.persons[1].in_view_s, 1.25);
  EXPECT_EQ(s.persons[2].in_view_s, 0.25);
  EXPECT_EQ(s.persons[3].in_view_s, 0.0);
  EXPECT_FALSE(s.persons[3].entered_view_s.has_value());
  const nlohmann::json j = s;
  EXPECT_EQ(j["persons"]["4"]["in_view_s"], 0.0);
  EXPECT_TRUE(j["persons"]["4"]["entered_view_s"].is_null());
}

TEST(MetricPathsTest, EveryScopeListsItsKeysAndSuggestsTheNearest) {
  const std::vector<std::string>& run = MetricPaths(MetricScope::kRun);
  EXPECT_THAT(run, Contains("tracking.clear.mota"));
  EXPECT_THAT(run, Contains("tracking_3d.identity.idf1"));
  EXPECT_THAT(run, Contains("attention.gap_longest_s"));
  EXPECT_THAT(run, Contains("following.pan_lag_peak_deg"));
  EXPECT_THAT(run, Contains("engagement.f1"));
  EXPECT_THAT(run, Contains("centring.followed_centred_fraction"));
  EXPECT_THAT(run, Contains("timing.realtime_factor"));
  EXPECT_THAT(run, ::testing::Not(Contains("tracking.mota")));
  EXPECT_THAT(MetricPaths(MetricScope::kPerson), Contains("time_to_first_track_s"));
  EXPECT_THAT(MetricPaths(MetricScope::kInterval), Contains("off_latency_s"));
  EXPECT_THAT(NearestMetricPaths("tracking.motaa", MetricScope::kRun),
              ElementsAre("tracking.clear.mota", "tracking.clear.motal", "tracking_3d.clear.mota"));
  EXPECT_EQ(NearestMetricPaths("tracking.mota", MetricScope::kRun, 1)[0], "tracking.clear.mota");
  EXPECT_EQ(NearestMetricPaths("recal", MetricScope::kPerson, 1)[0], "recall");
}

}  // namespace attention_test
}  // namespace heed::scoring
