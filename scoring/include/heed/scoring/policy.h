#pragma once
// What heed scores, as parameters rather than constants scattered through the callers:
//
//   - a ground-truth head counts (is expected to be tracked) when it is in front of the camera
//     and at least min_visible_fraction of it is visible in the left image;
//   - a tracker head counts as a person once a face has been seen on it within gamma_face_s
//     (the tracker's gamma_face, the seed's first ordering criterion, 2.2.4), or when the
//     tracker reports that it showed itself a person's head otherwise within that time
//     (`since_person_s`: heed's body_silhouette, a head standing free above a body in depth,
//     so a person seen from behind counts), so head states on skin-coloured furniture or the
//     far wall that never showed either are not scored as tracks.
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

/// `since_face_s`: seconds since a face was last seen on the head (the tracker's report);
/// `since_person_s`: seconds since the tracker last showed the head to be a person's by any
/// evidence (a face, or its shape in depth above a body: the tracker's body_silhouette), when it
/// reports that. Either within gamma_face_s counts.
inline bool CountsAsPerson(const ScoringPolicy& p, double since_face_s,
                           std::optional<double> since_person_s = std::nullopt) {
  return since_face_s < p.gamma_face_s || (since_person_s && *since_person_s < p.gamma_face_s);
}

/// The upper median (element n/2 in sorted order) of the values; 0 for none.
double UpperMedian(std::vector<double> values);

/// The median: the middle value, or the mean of the two middle values for an even count;
/// empty for none.
std::optional<double> Median(std::vector<double> values);

/// Looks up a dotted path ("interest.f1", "tracking.clear.mota") in a JSON object; booleans
/// read as 0 or 1; empty when absent or not a number.
std::optional<double> MetricAt(const nlohmann::json& metrics, const std::string& dotted_path);

/// MetricAt as fixed-point text with `decimals` (FormatFixed, report.h), or "-" when absent: a
/// table's cell.
std::string MetricCell(const nlohmann::json& metrics, const std::string& dotted_path, int decimals);

/// The median over runs of every number in their metrics objects, key by key (arrays element
/// by element when all runs have the same length). A number is the Median of the runs that have
/// it (a null, or a key a run lacks, is left out); null when no run has it. Strings, booleans
/// and arrays of different lengths are the first run's. Throws std::invalid_argument for no runs.
nlohmann::json MedianOfRuns(const std::vector<nlohmann::json>& runs);

/// One number over runs: the Median of the runs that have it, how many have it, and its range.
struct OverRuns {
  std::optional<double> median, min, max;
  int present = 0;  ///< runs with a number there
  int runs = 0;
};
OverRuns Summarise(const std::vector<std::optional<double>>& values);
void to_json(nlohmann::json& j, const OverRuns& v);

/// Every dotted path to a number or null in `metrics` (objects only; arrays are not entered),
/// in the object's key order.
std::vector<std::string> NumericPaths(const nlohmann::json& metrics);

/// For each NumericPaths of the first run: Summarise over the runs, keyed by the dotted path.
nlohmann::json SpreadOfRuns(const std::vector<nlohmann::json>& runs);

/// An expectation as a scenario states it.
struct ExpectationSpec {
  std::string where;  ///< "FILE:LINE", shown in the report
  std::string metric;
  std::string comparison;
  double threshold = 0.0;
  std::string known_failure;  ///< non-empty: reported, but its failure does not fail the run
  bool report_only = false;   ///< `check: report`: measured and shown, never failing
  std::optional<int> person =
      std::nullopt;  ///< the metric of this ground-truth person (persons.<id>.metric)
  std::optional<int> interval =
      std::nullopt;  ///< of this intent interval (1-based; the person's if given)
  std::optional<std::pair<double, double>> during_s =
      std::nullopt;  ///< scored over frames in [from, to)
  /// "person 2, interval 1, 0-4.5 s": the scope in words, empty for the whole run.
  std::string Scope() const;
};

/// What one expectation measured: a run's value, or over seeds the median of the seeds that
/// have it with their count.
using Measured = OverRuns;

/// Checks each expectation against its measured value and stores them, with pass/fail, known
/// failures, report-only checks and the count of runs that had the value, in
/// metrics["expectations"] and metrics["pass"]. Returns the checked expectations (for the
/// report) and sets `*failed` to how many failed that count. `measured` has one entry per
/// expectation (std::invalid_argument otherwise).
std::vector<Expectation> CheckExpectations(const std::vector<ExpectationSpec>& expectations,
                                           const std::vector<Measured>& measured,
                                           nlohmann::json* metrics, int* failed);

/// The same with each value looked up in `metrics` (MetricAt, unscoped; one run).
std::vector<Expectation> CheckExpectations(const std::vector<ExpectationSpec>& expectations,
                                           nlohmann::json* metrics, int* failed);

}  // namespace heed::scoring
