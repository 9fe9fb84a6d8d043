// CLEAR, identity and HOTA metrics on tiny sequences whose values are worked out by hand from
// TrackEval's definitions (clear.py, identity.py, hota.py); the arithmetic is in the comments.

#include "heed/scoring/tracking.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::scoring {
namespace tracking_test {

using ::testing::HasSubstr;
using Frame = std::vector<HeadObservation>;

// A 10x10 px head box at (left, top).
HeadObservation Box(int id, double left, double top = 0.0) {
  HeadObservation h;
  h.id = id;
  h.box_px = Box2d{left, top, 10.0, 10.0};
  return h;
}

// Person A's box sits at x = 0, person B's at x = 100 (IoU 0 with A).
constexpr double kA = 0.0;
constexpr double kB = 100.0;
constexpr double kFar = 500.0;  // a tracker box overlapping nobody

TrackingMetrics Evaluate(const std::vector<Frame>& gt, const std::vector<Frame>& tr,
                         std::vector<FrameMatches>* matches = nullptr) {
  return EvaluateBoxTracking(HeadSequence{gt}, HeadSequence{tr}, {}, matches);
}

TEST(BoxIouTest, TrackEvalConvention) {
  // Shifted by 2 px: intersection 8 * 10 = 80, union 100 + 100 - 80 = 120.
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 10, 10}, {2, 0, 10, 10}), 80.0 / 120.0);
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 10, 10}, {10, 0, 10, 10}), 0.0);  // touching edges
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 0, 10}, {0, 0, 10, 10}), 0.0);    // zero area
}

TEST(ClearTest, PerfectTrack) {
  // One person, 4 frames, tracker id 7 exactly on it.
  std::vector<Frame> gt(4, Frame{Box(1, kA)});
  std::vector<Frame> tr(4, Frame{Box(7, kA)});
  const TrackingMetrics m = Evaluate(gt, tr);
  EXPECT_EQ(m.clear.tp, 4);
  EXPECT_EQ(m.clear.fn, 0);
  EXPECT_EQ(m.clear.fp, 0);
  EXPECT_EQ(m.clear.idsw, 0);
  EXPECT_EQ(m.clear.frag, 0);
  EXPECT_EQ(m.clear.mt, 1);
  EXPECT_EQ(m.clear.frames, 4);
  EXPECT_DOUBLE_EQ(m.clear.mota, 1.0);
  EXPECT_DOUBLE_EQ(m.clear.motp, 1.0);
  EXPECT_EQ(m.identity.idtp, 4);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 1.0);
  ASSERT_EQ(m.identity.per_gt.size(), 1u);
  EXPECT_EQ(m.identity.per_gt[0].tracker_id, 7);
  // HOTA: every alpha has TP 4; AssA = 4 * 4 / (4 + 4 - 4) / 4 = 1.
  EXPECT_DOUBLE_EQ(m.hota.hota_mean, 1.0);
  EXPECT_DOUBLE_EQ(m.hota.det_a_mean, 1.0);
  EXPECT_DOUBLE_EQ(m.hota.ass_a_mean, 1.0);
  EXPECT_DOUBLE_EQ(m.hota.loc_a_mean, 1.0);
  ASSERT_EQ(m.hota.alphas.size(), 19u);
  EXPECT_DOUBLE_EQ(m.hota.alphas.front(), 0.05);
  EXPECT_NEAR(m.hota.alphas.back(), 0.95, 1e-12);
}

TEST(ClearTest, IdSwitch) {
  // Tracker id 1 covers frames 1-3, id 2 frame 4 (same box).
  std::vector<Frame> gt(4, Frame{Box(1, kA)});
  std::vector<Frame> tr = {{Box(1, kA)}, {Box(1, kA)}, {Box(1, kA)}, {Box(2, kA)}};
  const TrackingMetrics m = Evaluate(gt, tr);
  // Frame 4 matches id 2 while the person's last id was 1: one IDSW, no gap so no Frag.
  EXPECT_EQ(m.clear.tp, 4);
  EXPECT_EQ(m.clear.idsw, 1);
  EXPECT_EQ(m.clear.frag, 0);
  EXPECT_DOUBLE_EQ(m.clear.mota, (4.0 - 0.0 - 1.0) / 4.0);  // 0.75
  EXPECT_EQ(m.clear.per_gt[0].idsw, 1);
  // MOTAL = (TP - FP - log10(IDSW)) / (TP + FN) = (4 - 0 - 0) / 4.
  EXPECT_DOUBLE_EQ(m.clear.motal, 1.0);
  // IDF1: gt 1 -> tracker 1 (3 common frames). IDTP 3, IDFN 1, IDFP 1 (id 2's frame):
  // 3 / (3 + 0.5 + 0.5) = 0.75.
  EXPECT_EQ(m.identity.idtp, 3);
  EXPECT_EQ(m.identity.idfn, 1);
  EXPECT_EQ(m.identity.idfp, 1);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.75);
  EXPECT_EQ(m.identity.per_gt[0].tracker_id, 1);
  EXPECT_EQ(m.identity.per_gt[0].idtp, 3);
  // HOTA: DetA = 1. Matches (1,1) x3, (1,2) x1; gt count 4, tracker counts 3 and 1.
  // AssA = (3 * 3 / (4 + 3 - 3) + 1 * 1 / (4 + 1 - 1)) / 4 = (2.25 + 0.25) / 4 = 0.625.
  EXPECT_DOUBLE_EQ(m.hota.det_a_mean, 1.0);
  EXPECT_NEAR(m.hota.ass_a_mean, 0.625, 1e-12);
  EXPECT_NEAR(m.hota.hota_mean, std::sqrt(0.625), 1e-12);  // 0.790569
  // AssRe = (9/4 + 1/4) / 4 = 0.625; AssPr = (9/3 + 1/1) / 4 = 1.
  EXPECT_NEAR(m.hota.ass_re_mean, 0.625, 1e-12);
  EXPECT_NEAR(m.hota.ass_pr_mean, 1.0, 1e-12);
}

TEST(ClearTest, FragmentationAfterAFrameWithOnlyAFalsePositive) {
  // 5 frames; in frame 3 the tracker reports only a box far from the person.
  std::vector<Frame> gt(5, Frame{Box(1, kA)});
  std::vector<Frame> tr = {{Box(1, kA)}, {Box(1, kA)}, {Box(9, kFar)}, {Box(1, kA)}, {Box(1, kA)}};
  const TrackingMetrics m = Evaluate(gt, tr);
  // Frame 3 is processed (both sides non-empty) and leaves the person untracked, so frame 4
  // starts a second track: frag count 2 -> Frag = 2 - 1 = 1. Same id again: no IDSW.
  EXPECT_EQ(m.clear.tp, 4);
  EXPECT_EQ(m.clear.fn, 1);
  EXPECT_EQ(m.clear.fp, 1);
  EXPECT_EQ(m.clear.idsw, 0);
  EXPECT_EQ(m.clear.frag, 1);
  EXPECT_DOUBLE_EQ(m.clear.mota, (4.0 - 1.0) / 5.0);  // 0.6
  // Tracked ratio 4 / 5 = 0.8 is not > 0.8: partially tracked.
  EXPECT_EQ(m.clear.mt, 0);
  EXPECT_EQ(m.clear.pt, 1);
  EXPECT_EQ(m.clear.per_gt[0].status, TrackedStatus::kPartiallyTracked);
  // IDF1 = 4 / (4 + 0.5 * 1 + 0.5 * 1) = 0.8.
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.8);
  // HOTA: DetA = 4 / (4 + 1 + 1); AssA = 4 * 4 / (5 + 4 - 4) / 4 = 0.8.
  EXPECT_NEAR(m.hota.det_a_mean, 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(m.hota.ass_a_mean, 0.8, 1e-12);
  EXPECT_NEAR(m.hota.hota_mean, std::sqrt(4.0 / 6.0 * 0.8), 1e-12);  // 0.730297
}

TEST(ClearTest, MissedFrameWithNoTrackerOutput) {
  // Frame 3 has no tracker output at all. TrackEval skips such a frame without resetting the
  // previous-frame matches, so frame 4 continues the track: Frag stays 0.
  std::vector<Frame> gt(5, Frame{Box(1, kA)});
  std::vector<Frame> tr = {{Box(1, kA)}, {Box(1, kA)}, {}, {Box(1, kA)}, {Box(1, kA)}};
  const TrackingMetrics m = Evaluate(gt, tr);
  EXPECT_EQ(m.clear.tp, 4);
  EXPECT_EQ(m.clear.fn, 1);
  EXPECT_EQ(m.clear.fp, 0);
  EXPECT_EQ(m.clear.frag, 0);
  EXPECT_DOUBLE_EQ(m.clear.mota, 0.8);  // (4 - 0 - 0) / 5
  EXPECT_DOUBLE_EQ(m.clear.recall, 0.8);
  EXPECT_DOUBLE_EQ(m.clear.precision, 1.0);
  // IDF1 = 4 / (4 + 0 + 0.5) = 8 / 9.
  EXPECT_DOUBLE_EQ(m.identity.idf1, 8.0 / 9.0);
  // HOTA: DetA = 4 / 5, AssA = 16 / (5 + 4 - 4) / 4 = 0.8, HOTA = 0.8.
  EXPECT_NEAR(m.hota.hota_mean, 0.8, 1e-12);
}

TEST(ClearTest, MissedFrameWithPoorLocalisation) {
  // Frame 2's tracker box is shifted 5 px: IoU 50 / 150 = 1/3 < 0.5, so FN + FP, and the
  // person is untracked in a processed frame: frame 3 restarts, Frag 1.
  std::vector<Frame> gt(3, Frame{Box(1, kA)});
  std::vector<Frame> tr = {{Box(1, kA)}, {Box(1, kA + 5)}, {Box(1, kA)}};
  const TrackingMetrics m = Evaluate(gt, tr);
  EXPECT_EQ(m.clear.tp, 2);
  EXPECT_EQ(m.clear.fn, 1);
  EXPECT_EQ(m.clear.fp, 1);
  EXPECT_EQ(m.clear.frag, 1);
  EXPECT_DOUBLE_EQ(m.clear.mota, 1.0 / 3.0);
  // IDF1: the pair reaches IoU 0.5 in 2 frames: IDTP 2, IDFN 1, IDFP 1 -> 2 / 3.
  EXPECT_DOUBLE_EQ(m.identity.idf1, 2.0 / 3.0);
}

TEST(ClearTest, FalsePositives) {
  // The person is tracked perfectly; id 2 adds a stray box in frames 2 and 3.
  std::vector<Frame> gt(3, Frame{Box(1, kA)});
  std::vector<Frame> tr = {{Box(1, kA)}, {Box(1, kA), Box(2, kFar)}, {Box(1, kA), Box(2, kFar)}};
  const TrackingMetrics m = Evaluate(gt, tr);
  EXPECT_EQ(m.clear.tp, 3);
  EXPECT_EQ(m.clear.fp, 2);
  EXPECT_EQ(m.clear.fn, 0);
  EXPECT_DOUBLE_EQ(m.clear.mota, 1.0 / 3.0);  // (3 - 2 - 0) / 3
  EXPECT_DOUBLE_EQ(m.clear.precision, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.clear.fp_per_frame, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.clear.f1, 3.0 / (3.0 + 0.0 + 1.0));  // TP / (TP + FN/2 + FP/2)
  // IDF1 = 3 / (3 + 0.5 * 2) = 0.75.
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.75);
  EXPECT_EQ(m.identity.idfp, 2);
  // HOTA: DetA = 3 / (3 + 0 + 2) = 0.6, AssA = 1: HOTA = sqrt(0.6).
  EXPECT_NEAR(m.hota.det_a_mean, 0.6, 1e-12);
  EXPECT_NEAR(m.hota.ass_a_mean, 1.0, 1e-12);
  EXPECT_NEAR(m.hota.hota_mean, std::sqrt(0.6), 1e-12);  // 0.774597
}

TEST(ClearTest, TwoPeopleSwapIdsMidSequence) {
  // Frames 1-2: id 10 on A, id 20 on B; frames 3-4: id 20 on A, id 10 on B.
  std::vector<Frame> gt(4, Frame{Box(1, kA), Box(2, kB)});
  std::vector<Frame> tr = {{Box(10, kA), Box(20, kB)},
                           {Box(10, kA), Box(20, kB)},
                           {Box(20, kA), Box(10, kB)},
                           {Box(20, kA), Box(10, kB)}};
  std::vector<FrameMatches> matches;
  const TrackingMetrics m = Evaluate(gt, tr, &matches);
  // The continuation bonus applies only to pairs with IoU >= 0.5, so frame 3 matches A-20 and
  // B-10: two IDSW; frame 4 continues. MOTA = (8 - 0 - 2) / 8.
  EXPECT_EQ(m.clear.tp, 8);
  EXPECT_EQ(m.clear.idsw, 2);
  EXPECT_EQ(m.clear.frag, 0);
  EXPECT_EQ(m.clear.mt, 2);
  EXPECT_DOUBLE_EQ(m.clear.mota, 0.75);
  ASSERT_EQ(matches.size(), 4u);
  ASSERT_EQ(matches[2].size(), 2u);
  EXPECT_EQ(matches[2][0].gt_id, 1);
  EXPECT_EQ(matches[2][0].tracker_id, 20);
  EXPECT_EQ(matches[2][1].gt_id, 2);
  EXPECT_EQ(matches[2][1].tracker_id, 10);
  // IDF1: every id pair shares 2 frames; the best global assignment keeps 4 of 8:
  // 4 / (4 + 0.5 * 4 + 0.5 * 4) = 0.5.
  EXPECT_EQ(m.identity.idtp, 4);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.5);
  // HOTA: DetA = 1; each of the 4 pairs has 2 matches out of 4 + 4 frames:
  // AssA = 4 * (2 * 2 / (4 + 4 - 2)) / 8 = 1/3; HOTA = sqrt(1/3).
  EXPECT_NEAR(m.hota.ass_a_mean, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.hota.hota_mean, std::sqrt(1.0 / 3.0), 1e-12);  // 0.57735
}

TEST(ClearTest, IdSwitchCountsAgainstTheLastIdAcrossGaps) {
  // Frame 1 id 1; frame 2 only a stray box; frame 3 id 2 on the person. IDSW compares with the
  // last id ever matched (1), not just the previous frame: IDSW 1, and Frag 1 for the gap.
  std::vector<Frame> gt(3, Frame{Box(1, kA)});
  std::vector<Frame> tr = {{Box(1, kA)}, {Box(5, kFar)}, {Box(2, kA)}};
  const ClearResult c = Evaluate(gt, tr).clear;
  EXPECT_EQ(c.idsw, 1);
  EXPECT_EQ(c.frag, 1);
  EXPECT_DOUBLE_EQ(c.mota, (2.0 - 1.0 - 1.0) / 3.0);  // 0
}

// Frame 1: tracker 1 exactly on A. Frame 2: tracker 1 shifted 2 px (IoU 2/3), tracker 2
// exactly on A (IoU 1).
std::vector<Frame> ContinuationGt() { return std::vector<Frame>(2, Frame{Box(1, kA)}); }
std::vector<Frame> ContinuationTracker() { return {{Box(1, kA)}, {Box(1, kA + 2), Box(2, kA)}}; }

TEST(ClearTest, PrefersLastFramesMatchOverBetterOverlap) {
  // Score 1000 + 2/3 for the continuing pair beats 1 for the better box: no IDSW, FP 1.
  const ClearResult c = Evaluate(ContinuationGt(), ContinuationTracker()).clear;
  EXPECT_EQ(c.tp, 2);
  EXPECT_EQ(c.fp, 1);
  EXPECT_EQ(c.idsw, 0);
  EXPECT_NEAR(c.motp, (1.0 + 2.0 / 3.0) / 2.0, 1e-12);  // 0.8333
  EXPECT_NEAR(c.smota, (1.0 + 2.0 / 3.0 - 1.0 - 0.0) / 2.0, 1e-12);
}

TEST(HotaTest, TinyCaseByHand) {
  const HotaResult h = Evaluate(ContinuationGt(), ContinuationTracker()).hota;
  // Pass 1, per-frame normalised similarity s / (col sum + row sum - s):
  //   frame 1 (A,1): 1 / (1 + 1 - 1) = 1.
  //   frame 2 row sum 5/3; (A,1): (2/3) / (2/3 + 5/3 - 2/3) = 0.4; (A,2): 1 / (1 + 5/3 - 1) = 0.6.
  // Sums: (A,1) 1.4, (A,2) 0.6; counts gt 2, tracker 1: 2, tracker 2: 1.
  // Alignment (A,1) = 1.4 / (2 + 2 - 1.4) = 0.538, (A,2) = 0.6 / (2 + 1 - 0.6) = 0.25.
  // Frame 2 scores: 0.538 * 2/3 = 0.359 > 0.25 * 1: A matches tracker 1 at IoU 2/3.
  // alpha 0.05 ... 0.65 (13 values): TP 2, FN 0, FP 1; DetA 2/3, AssA 2*2/(2+2-2)/2 = 1,
  //   LocA (1 + 2/3) / 2.
  // alpha 0.70 ... 0.95 (6 values): frame 2 fails: TP 1, FN 1, FP 2; DetA 1/4,
  //   AssA 1*1/(2+2-1)/1 = 1/3, LocA 1.
  for (int a = 0; a < 19; ++a) {
    const bool low = a < 13;
    EXPECT_EQ(h.tp[a], low ? 2 : 1) << "alpha " << h.alphas[a];
    EXPECT_EQ(h.fn[a], low ? 0 : 1);
    EXPECT_EQ(h.fp[a], low ? 1 : 2);
    EXPECT_NEAR(h.det_a[a], low ? 2.0 / 3.0 : 0.25, 1e-12);
    EXPECT_NEAR(h.ass_a[a], low ? 1.0 : 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(h.loc_a[a], low ? 5.0 / 6.0 : 1.0, 1e-12);
    EXPECT_NEAR(h.hota[a], low ? std::sqrt(2.0 / 3.0) : std::sqrt(1.0 / 12.0), 1e-12);
  }
  // Means over the 19 alphas: HOTA (13 * 0.8165 + 6 * 0.2887) / 19 = 0.649816.
  EXPECT_NEAR(h.hota_mean, (13 * std::sqrt(2.0 / 3.0) + 6 * std::sqrt(1.0 / 12.0)) / 19, 1e-12);
  EXPECT_NEAR(h.det_a_mean, (13 * 2.0 / 3.0 + 6 * 0.25) / 19, 1e-12);  // 0.535088
  EXPECT_NEAR(h.ass_a_mean, 15.0 / 19.0, 1e-12);                       // (13 + 6 / 3) / 19
  EXPECT_NEAR(h.loc_a_mean, (13 * 5.0 / 6.0 + 6.0) / 19, 1e-12);       // 0.885965
  EXPECT_NEAR(h.hota0, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(h.loc_a0, 5.0 / 6.0, 1e-12);
}

TEST(TrackingTest, EmptyTrackerOutputFollowsTrackEvalEarlyReturn) {
  std::vector<Frame> gt(3, Frame{Box(1, kA)});
  std::vector<Frame> tr(3);
  const TrackingMetrics m = Evaluate(gt, tr);
  EXPECT_EQ(m.clear.fn, 3);
  EXPECT_EQ(m.clear.ml, 1);
  EXPECT_DOUBLE_EQ(m.clear.mlr, 1.0);
  EXPECT_DOUBLE_EQ(m.clear.mota, 0.0);
  EXPECT_EQ(m.identity.idfn, 3);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.0);
  EXPECT_EQ(m.hota.fn[0], 3);
  EXPECT_DOUBLE_EQ(m.hota.hota_mean, 0.0);
  EXPECT_DOUBLE_EQ(m.hota.loc_a_mean, 1.0);
}

TEST(TrackingTest, EmptyGroundTruthCountsFalsePositives) {
  std::vector<Frame> gt(2);
  std::vector<Frame> tr(2, Frame{Box(4, kA)});
  const TrackingMetrics m = Evaluate(gt, tr);
  EXPECT_EQ(m.clear.fp, 2);
  EXPECT_EQ(m.clear.tp, 0);
  EXPECT_EQ(m.identity.idfp, 2);
  EXPECT_EQ(m.hota.fp[18], 2);
}

TEST(TrackingTest, CentreVariantUsesDistanceThreshold) {
  // Tracker centre 0, 200 and 400 mm from the person: similarity 1 - d / 300 = 1, 1/3, 0.
  HeadSequence gt;
  HeadSequence tr;
  const double offsets_mm[] = {0.0, 200.0, 400.0};
  for (double d : offsets_mm) {
    HeadObservation g;
    g.id = 1;
    g.p_WoH_W_mm = Eigen::Vector3d(0.0, 0.0, 2000.0);
    HeadObservation k = g;
    k.id = 3;
    k.p_WoH_W_mm.x() = d;
    gt.frames.push_back({g});
    tr.frames.push_back({k});
  }
  const TrackingMetrics m = EvaluateCentreTracking(gt, tr);
  // d < 300 matches (frames 1, 2); frame 3 is FN + FP and leaves the track: no Frag (no
  // later frame). MOTP = (1 + 1/3) / 2; MOTA = (2 - 1) / 3.
  EXPECT_EQ(m.clear.tp, 2);
  EXPECT_EQ(m.clear.fn, 1);
  EXPECT_EQ(m.clear.fp, 1);
  EXPECT_NEAR(m.clear.motp, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.clear.mota, 1.0 / 3.0, 1e-12);
  // IDF1 = 2 / (2 + 0.5 + 0.5).
  EXPECT_NEAR(m.identity.idf1, 2.0 / 3.0, 1e-12);
  // A 150 mm threshold rejects the 200 mm frame too.
  const TrackingMetrics tight = EvaluateCentreTracking(gt, tr, CentreTrackingParams{150.0});
  EXPECT_EQ(tight.clear.tp, 1);
}

TEST(TrackingTest, RejectsBadInput) {
  std::vector<Frame> gt(2, Frame{Box(1, kA)});
  std::vector<Frame> tr(3, Frame{Box(1, kA)});
  EXPECT_THROW(
      {
        try {
          Evaluate(gt, tr);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(),
                      HasSubstr("ground truth has 2 frames but the tracker output has 3"));
          throw;
        }
      },
      std::invalid_argument);
  std::vector<Frame> dup = {{Box(1, kA)}, {Box(1, kA), Box(1, kB)}};
  try {
    Evaluate(dup, dup);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ground truth has id 1 more than once in frame 2"));
  }
  std::vector<Frame> neg = {{Box(1, kA)}, {Box(1, kA)}};
  neg[1][0].box_px.width_px = -1.0;
  try {
    Evaluate(gt, neg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("tracker output frame 2 id 1: box must be finite"));
  }
  try {
    EvaluateBoxTracking(HeadSequence{gt}, HeadSequence{gt}, BoxTrackingParams{0.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("BoxTrackingParams.iou_threshold = 0.0"));
  }
  try {
    EvaluateCentreTracking(HeadSequence{gt}, HeadSequence{gt}, CentreTrackingParams{-5.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("CentreTrackingParams.distance_threshold_mm = -5.0"));
  }
}

TEST(TrackingTest, RejectsBadSimilarityInput) {
  SimilaritySequence s;
  s.frames.push_back(SimilarityFrame{{1}, {2, 3}, Eigen::MatrixXd::Constant(1, 1, 0.5)});
  try {
    ComputeClear(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 1: similarity is 1x1, expected 1x2"));
  }
  s.frames[0].similarity = Eigen::MatrixXd::Constant(1, 2, 1.5);
  try {
    ComputeHota(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected a value in [0, 1]"));
  }
}

}  // namespace tracking_test
}  // namespace heed::scoring
