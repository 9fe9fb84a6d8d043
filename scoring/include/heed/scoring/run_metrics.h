#pragma once
// Every score of one run (or one time window of it) in one struct, the sections of metrics.json
// they become, and the metric paths an expectation may name (docs/metrics.md defines each).
//
//   metrics.json section   from
//   tracking               2D head boxes, IoU 0.5 (TrackingMetrics)
//   tracking_3d            3D head centres, 300 mm
//   interest               InterestMetrics
//   centring               CentringMetrics
//   attention              AttentionMetrics (first track, intervals, gaps, attended switches)
//   following              FollowingMetrics (pan/tilt lag and overshoot)
//   engagement             EngagementMetrics
//   persons.<id>           PersonScores, what `person: <id>` expectations address
//   pictures               PictureScores (how long the scene's pictures were in view)

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "heed/scoring/attention.h"
#include "heed/scoring/centring.h"
#include "heed/scoring/interest.h"
#include "heed/scoring/tracking.h"

namespace heed::scoring {

/// One person's scores, gathered from the sections (the section named after each group).
struct PersonScores {
  int gt_id = 0;
  // attention.first_track
  std::optional<double> entered_view_s, first_tracked_s, time_to_first_track_s;
  /// Seconds of the frames in which the person's head counts (0 if never): unlike
  /// entered_view_s never null, so the median over seeds of a person never seen stays 0.
  double in_view_s = 0.0;
  // tracking_3d.clear.per_gt
  double tracked_ratio = 0.0;
  int idsw = 0;
  // interest.per_person
  double intent_s = 0.0;
  double attended_s = 0.0;
  double attended_without_intent_s = 0.0;
  double recall = 0.0;  ///< attended-with-intent frames / intent frames (0 without intent)
  int intervals = 0;
  int intervals_attended = 0;
  std::optional<double> mean_latency_s;
  /// The first attended frame's time, and that minus the scored frames' first time (the
  /// window's start with during_s).
  std::optional<double> first_attended_s, attended_after_s;
  // attention.intervals of this person
  std::optional<double> off_latency_max_s;
  int gaps = 0;
  double gap_longest_s = 0.0;
  double gap_total_s = 0.0;
  int attended_idsw = 0;
  // centring.per_person
  double centred_fraction = 0.0;
  // engagement
  double engaged_s = 0.0;
  double engagement_recall = 0.0;  ///< engaged-with-intent frames / intent frames
};

/// The scene's pictures (posters, painted faces): whether the camera looked at them at all, so
/// that "no attention on a picture" is known to have been tested.
struct PictureScores {
  int count = 0;  ///< the most pictures listed in any frame's ground truth
  /// Seconds of the frames in which at least one picture is wholly in view (visible, none of
  /// its pixels on the image's border); 0 if never.
  double in_view_s = 0.0;
};

struct RunScores {
  TrackingMetrics tracking, tracking_3d;
  InterestMetrics interest;
  CentringMetrics centring;
  AttentionMetrics attention;
  FollowingMetrics following;
  EngagementMetrics engagement;
  std::vector<PersonScores> persons;  ///< by id
  PictureScores pictures;
};

/// The attention-frame scores of a run: interest, centring, attention, following, engagement,
/// and persons (for `person_ids`, with the 3D tracking's per-person numbers of `tracking_3d`).
/// Tracking is left to the caller (EvaluateBoxTracking, EvaluateCentreTracking). An
/// AttentionStream run over the frames.
void ScoreAttention(const std::vector<AttentionFrame>& frames, const CentringParams& centring,
                    const std::vector<int>& person_ids, RunScores* scores);

/// ScoreAttention's figures reduced from the frames as they arrive (the batch functions of
/// interest.h, centring.h and attention.h are this stream over a sequence): each frame when the
/// next gives its duration, the last in Result. It keeps per person and per intent interval; the
/// one pan and one tilt lag per frame that follows a person (the following's exact medians) go
/// to two spill files SPILL_STEM-pan-lag.spill and -tilt-lag.spill (spill.h: created on the
/// first lag, removed with the stream; in memory without a stem). Add throws only what its
/// spill throws (std::runtime_error naming the file); Result throws what ScoreAttention would.
class AttentionStream {
 public:
  AttentionStream(const CentringParams& centring, std::vector<int> person_ids,
                  const std::string& spill_stem = "");
  ~AttentionStream();
  AttentionStream(AttentionStream&&) noexcept;
  AttentionStream& operator=(AttentionStream&&) noexcept;
  void Add(AttentionFrame frame);
  /// Fills the attention-frame sections of `scores` (once, after the last frame). Throws
  /// std::invalid_argument on bad params or frames, as ScoreAttention does.
  void Result(RunScores* scores);
  std::size_t frames() const;
  /// Elements held in memory (for tests).
  std::size_t retained() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

void to_json(nlohmann::json& j, const FirstTrack& v);
void to_json(nlohmann::json& j, const IntervalAttention& v);
void to_json(nlohmann::json& j, const AttentionMetrics& v);
void to_json(nlohmann::json& j, const FollowingMetrics& v);
void to_json(nlohmann::json& j, const EngagementMetrics& v);
void to_json(nlohmann::json& j, const PersonScores& v);
void to_json(nlohmann::json& j, const PictureScores& v);
/// The sections above; persons as an object keyed by the id ("persons": {"2": {...}}).
void to_json(nlohmann::json& j, const RunScores& v);

/// What an expectation's metric is a path in.
enum class MetricScope {
  kRun,       ///< metrics.json
  kPerson,    ///< persons.<id>
  kInterval,  ///< one of attention.intervals
};

/// Every metric path valid in the scope (numbers and nulls of the layout; arrays are not
/// entered). kRun also lists metrics.json's run keys (frames, duration_s, timing.*, pass).
const std::vector<std::string>& MetricPaths(MetricScope scope);

/// The valid paths nearest to `path` (the last component's edit distance first, then the whole
/// path's), at most `count`.
std::vector<std::string> NearestMetricPaths(const std::string& path, MetricScope scope,
                                            int count = 3);

}  // namespace heed::scoring
