#pragma once
// Attention over time, following and engagement, from the same AttentionFrame sequence as the
// interest metrics (interest.h). docs/metrics.md defines every key these write to metrics.json.
//
//   first track   how soon each person has a tracker head after entering the view
//   intervals     per intent interval: onset latency, how fast attention switches off after the
//                 intent ends, and the gaps (attention lost while the intent holds)
//   identity      switches of the tracker id that carries attention to one person
//   following     the pan/tilt's angular lag behind the followed person's bearing, and overshoot
//   engagement    the heads' ROS4HRI ENGAGED level scored against intent like interest
//
// Times are frame times; a frame lasts until the next (the last as long as the one before it).

#include <optional>
#include <vector>

#include "heed/scoring/interest.h"

namespace heed::scoring {

/// When a person first had a tracker head.
struct FirstTrack {
  int gt_id = 0;
  double entered_view_s = 0.0;            ///< the first frame in which the person's head counts
  std::optional<double> first_tracked_s;  ///< the first frame a tracker head matched them
  std::optional<double> time_to_first_track_s;  ///< first_tracked_s - entered_view_s
};

/// One intent interval (IntentInterval), and what attention did in and after it.
struct IntervalAttention {
  int gt_id = 0;
  double start_s = 0.0;
  double end_s = 0.0;
  std::optional<double> latency_s;  ///< to the first attended frame (IntentInterval)
  /// From end_s to the first frame after the interval in which the person is not attended: 0
  /// when the last frame of the interval does not attend them; empty when the interval ends
  /// with the run, or attention lasts until the run ends or the person's next interval.
  std::optional<double> off_latency_s;
  /// Gaps: maximal runs of frames after the first attended frame of the interval, inside the
  /// interval, that do not attend the person.
  int gaps = 0;
  double gap_longest_s = 0.0;
  double gap_total_s = 0.0;
  double attended_fraction = 0.0;  ///< attended time / interval time
  /// The same onset and switch-off for the person's ENGAGED level.
  std::optional<double> engaged_latency_s;
  std::optional<double> disengaged_latency_s;
};

struct AttentionMetrics {
  double attending_s = 0.0;             ///< time in which any head is attended (a person or not)
  std::vector<FirstTrack> first_track;  ///< every person whose head counted once, by id
  std::optional<double> time_to_first_track_max_s;  ///< over persons tracked
  int persons_never_tracked = 0;
  std::vector<IntervalAttention> intervals;    ///< as InterestMetrics::intervals
  std::optional<double> off_latency_max_s;     ///< over intervals that have one
  std::optional<double> off_latency_median_s;  ///< Median
  int gaps = 0;
  double gap_longest_s = 0.0;  ///< over all intervals
  double gap_total_s = 0.0;
  /// Changes of attended_tracker_id between consecutive frames attending the same person
  /// (frames attending someone else or nobody in between are skipped).
  int attended_idsw = 0;
};

/// Throws std::invalid_argument on bad frames, as ComputeInterestMetrics does.
AttentionMetrics ComputeAttentionMetrics(const std::vector<AttentionFrame>& frames);

/// The person's per-person attended identity switches (AttentionMetrics::attended_idsw).
int AttendedIdentitySwitches(const std::vector<AttentionFrame>& frames, int gt_id);

/// Frames in which the pan/tilt follows a person whose bearing and the measured angles are
/// known. Lag is |bearing - measured| per axis. Overshoot: over consecutive following frames of
/// the same person, how far the measured angle runs past the bearing in the direction it moves
/// ((measured - bearing) * sign(measured - previous measured), the largest, 0 if never past).
struct FollowingMetrics {
  int frames = 0;
  std::optional<double> pan_lag_peak_deg, pan_lag_median_deg;
  std::optional<double> tilt_lag_peak_deg, tilt_lag_median_deg;
  std::optional<double> pan_overshoot_deg, tilt_overshoot_deg;
};

FollowingMetrics ComputeFollowingMetrics(const std::vector<AttentionFrame>& frames);

/// ENGAGED heads against intent, over (frame, person) pairs: TP a person intends and is
/// engaged; FN intends and is not; FP engaged without intent, and each engaged head that
/// matches nobody. precision, recall, F1 as in InterestMetrics (0 for empty denominators).
struct EngagementMetrics {
  int tp = 0;
  int fp = 0;
  int fn = 0;
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double engaged_without_intent_s = 0.0;
  int intervals_engaged = 0;
  int intervals_never_engaged = 0;
  std::optional<double> median_latency_s;  ///< intent onset to ENGAGED, over intervals
  std::optional<double> max_latency_s;
};

EngagementMetrics ComputeEngagementMetrics(const std::vector<AttentionFrame>& frames);

}  // namespace heed::scoring
