#include "heed/scoring/run_metrics.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "attention_frames.h"
#include "heed/scoring/json.h"
#include "heed/scoring/policy.h"

namespace heed::scoring {
namespace {

template <typename T>
nlohmann::json Opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string LastComponent(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

}  // namespace

void ScoreAttention(const std::vector<AttentionFrame>& frames, const CentringParams& centring,
                    const std::vector<int>& person_ids, RunScores* s) {
  AttentionStream stream(centring, person_ids);
  for (const AttentionFrame& f : frames) stream.Add(f);
  stream.Result(s);
}

void to_json(nlohmann::json& j, const FirstTrack& v) {
  j = {{"gt_id", v.gt_id},
       {"entered_view_s", v.entered_view_s},
       {"first_tracked_s", Opt(v.first_tracked_s)},
       {"time_to_first_track_s", Opt(v.time_to_first_track_s)}};
}

void to_json(nlohmann::json& j, const IntervalAttention& v) {
  j = {{"gt_id", v.gt_id},
       {"start_s", v.start_s},
       {"end_s", v.end_s},
       {"latency_s", Opt(v.latency_s)},
       {"off_latency_s", Opt(v.off_latency_s)},
       {"gaps", v.gaps},
       {"gap_longest_s", v.gap_longest_s},
       {"gap_total_s", v.gap_total_s},
       {"attended_fraction", v.attended_fraction},
       {"engaged_latency_s", Opt(v.engaged_latency_s)},
       {"disengaged_latency_s", Opt(v.disengaged_latency_s)}};
}

void to_json(nlohmann::json& j, const AttentionMetrics& v) {
  j = {{"attending_s", v.attending_s},
       {"time_to_first_track_max_s", Opt(v.time_to_first_track_max_s)},
       {"persons_never_tracked", v.persons_never_tracked},
       {"off_latency_max_s", Opt(v.off_latency_max_s)},
       {"off_latency_median_s", Opt(v.off_latency_median_s)},
       {"gaps", v.gaps},
       {"gap_longest_s", v.gap_longest_s},
       {"gap_total_s", v.gap_total_s},
       {"attended_idsw", v.attended_idsw},
       {"first_track", v.first_track},
       {"intervals", v.intervals}};
}

void to_json(nlohmann::json& j, const FollowingMetrics& v) {
  j = {{"frames", v.frames},
       {"pan_lag_peak_deg", Opt(v.pan_lag_peak_deg)},
       {"pan_lag_median_deg", Opt(v.pan_lag_median_deg)},
       {"tilt_lag_peak_deg", Opt(v.tilt_lag_peak_deg)},
       {"tilt_lag_median_deg", Opt(v.tilt_lag_median_deg)},
       {"pan_overshoot_deg", Opt(v.pan_overshoot_deg)},
       {"tilt_overshoot_deg", Opt(v.tilt_overshoot_deg)}};
}

void to_json(nlohmann::json& j, const EngagementMetrics& v) {
  j = {{"tp", v.tp},
       {"fp", v.fp},
       {"fn", v.fn},
       {"precision", v.precision},
       {"recall", v.recall},
       {"f1", v.f1},
       {"engaged_without_intent_s", v.engaged_without_intent_s},
       {"intervals_engaged", v.intervals_engaged},
       {"intervals_never_engaged", v.intervals_never_engaged},
       {"median_latency_s", Opt(v.median_latency_s)},
       {"max_latency_s", Opt(v.max_latency_s)}};
}

void to_json(nlohmann::json& j, const PersonScores& v) {
  j = {{"entered_view_s", Opt(v.entered_view_s)},
       {"first_tracked_s", Opt(v.first_tracked_s)},
       {"time_to_first_track_s", Opt(v.time_to_first_track_s)},
       {"in_view_s", v.in_view_s},
       {"tracked_ratio", v.tracked_ratio},
       {"idsw", v.idsw},
       {"intent_s", v.intent_s},
       {"attended_s", v.attended_s},
       {"attended_without_intent_s", v.attended_without_intent_s},
       {"recall", v.recall},
       {"intervals", v.intervals},
       {"intervals_attended", v.intervals_attended},
       {"mean_latency_s", Opt(v.mean_latency_s)},
       {"first_attended_s", Opt(v.first_attended_s)},
       {"attended_after_s", Opt(v.attended_after_s)},
       {"off_latency_max_s", Opt(v.off_latency_max_s)},
       {"gaps", v.gaps},
       {"gap_longest_s", v.gap_longest_s},
       {"gap_total_s", v.gap_total_s},
       {"attended_idsw", v.attended_idsw},
       {"centred_fraction", v.centred_fraction},
       {"engaged_s", v.engaged_s},
       {"engagement_recall", v.engagement_recall}};
}

void to_json(nlohmann::json& j, const PictureScores& v) {
  j = {{"count", v.count}, {"in_view_s", v.in_view_s}};
}

void to_json(nlohmann::json& j, const RunScores& v) {
  nlohmann::json persons = nlohmann::json::object();
  for (const PersonScores& p : v.persons) persons[std::to_string(p.gt_id)] = p;
  j = {{"tracking", v.tracking},     {"tracking_3d", v.tracking_3d}, {"interest", v.interest},
       {"centring", v.centring},     {"attention", v.attention},     {"following", v.following},
       {"engagement", v.engagement}, {"persons", persons},           {"pictures", v.pictures}};
}

const std::vector<std::string>& MetricPaths(MetricScope scope) {
  static const std::vector<std::string> run = [] {
    std::vector<std::string> paths = {"frames", "duration_s", "seed", "pass"};
    // The timing section is written by the runner (loop/scorer.cc), beside these sections.
    for (const char* t :
         {"sim_ms_per_frame", "tracker_ms_per_frame", "wall_s", "realtime_factor", "late_frames"}) {
      paths.push_back(std::string("timing.") + t);
    }
    for (const std::string& p : NumericPaths(nlohmann::json(RunScores{}))) paths.push_back(p);
    return paths;
  }();
  static const std::vector<std::string> person = NumericPaths(nlohmann::json(PersonScores{}));
  static const std::vector<std::string> interval =
      NumericPaths(nlohmann::json(IntervalAttention{}));
  switch (scope) {
    case MetricScope::kPerson:
      return person;
    case MetricScope::kInterval:
      return interval;
    case MetricScope::kRun:
      break;
  }
  return run;
}

std::vector<std::string> NearestMetricPaths(const std::string& path, MetricScope scope, int count) {
  struct Ranked {
    int last, whole;
    std::string path;
  };
  std::vector<Ranked> ranked;
  const std::string last = LastComponent(path);
  for (const std::string& p : MetricPaths(scope)) {
    ranked.push_back({EditDistance(last, LastComponent(p)), EditDistance(path, p), p});
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    return a.last != b.last ? a.last < b.last : a.whole < b.whole;
  });
  std::vector<std::string> out;
  for (const Ranked& r : ranked) {
    if (static_cast<int>(out.size()) >= count) break;
    out.push_back(r.path);
  }
  return out;
}

}  // namespace heed::scoring
