#pragma once
// What heed scores, as parameters rather than constants scattered through the callers:
//
//   - a ground-truth head counts (is expected to be tracked) when it is in front of the camera
//     and at least min_visible_fraction of it is visible in the left image;
//   - a tracker head counts as a person once a face has been seen on it within gamma_face_s
//     (the tracker's gamma_face, the seed's first ordering criterion, 2.2.4), so head states on
//     skin-coloured furniture that never showed a face are not scored as tracks.
//
// Also the policy of a scenario played over several seeds: the median of every metric
// (MedianOfRuns), on which the expectations are checked (CheckExpectations).
// Plain data only: scoring/ knows neither the simulator nor the tracker.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "heed/scoring/report.h"

namespace heed::scoring {

struct ScoringPolicy {
  double min_visible_fraction = 0.25;
  double gamma_face_s = 20.0;  ///< set from the tracker's parameters (PolicyFor)
};

/// The default policy with the tracker's gamma_face.
inline ScoringPolicy PolicyFor(double gamma_face_s) {
  ScoringPolicy p;
  p.gamma_face_s = gamma_face_s;
  return p;
}

inline bool GroundTruthHeadCounts(const ScoringPolicy& p, bool in_front, double visible_fraction) {
  return in_front && visible_fraction >= p.min_visible_fraction;
}

/// `since_face_s`: seconds since a face was last seen on the head (the tracker's report).
inline bool CountsAsPerson(const ScoringPolicy& p, double since_face_s) {
  return since_face_s < p.gamma_face_s;
}

/// The upper median (element n/2 in sorted order) of the values; 0 for none.
double UpperMedian(std::vector<double> values);

/// Looks up a dotted path ("interest.f1", "tracking.clear.mota") in a JSON object; booleans
/// read as 0 or 1; empty when absent or not a number.
std::optional<double> MetricAt(const nlohmann::json& metrics, const std::string& dotted_path);

/// The median over runs of every number in their metrics objects, key by key (arrays element
/// by element when all runs have the same length, UpperMedian); strings, booleans and anything
/// the runs do not share are taken from the first run. Throws std::invalid_argument for no runs.
nlohmann::json MedianOfRuns(const std::vector<nlohmann::json>& runs);

/// An expectation as a scenario states it.
struct ExpectationSpec {
  std::string where;  ///< "FILE:LINE", shown in the report
  std::string metric;
  std::string comparison;
  double threshold = 0.0;
  std::string known_failure;  ///< non-empty: reported, but its failure does not fail the run
};

/// Checks the expectations against `metrics` (MetricAt paths) and stores them, with pass/fail
/// and known failures, in metrics["expectations"] and metrics["pass"]. Returns the checked
/// expectations (for the report) and sets `*failed` to how many failed that count.
std::vector<Expectation> CheckExpectations(const std::vector<ExpectationSpec>& expectations,
                                           nlohmann::json* metrics, int* failed);

}  // namespace heed::scoring
