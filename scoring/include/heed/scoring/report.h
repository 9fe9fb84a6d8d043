#pragma once
// A self-contained offline HTML report of one scenario run: expectations with pass/fail, an
// intent/attention timeline and a pan/tilt plot as inline SVG, metrics tables and key frames as
// base64 data URIs. No JavaScript, no network; the same input gives the same bytes.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "heed/common/html.h"  // EscapeHtml, for the pages built on these reports
#include "heed/scoring/centring.h"
#include "heed/scoring/interest.h"
#include "heed/scoring/spill.h"
#include "heed/scoring/tracking.h"

namespace heed::scoring {

/// One checked expectation of a scenario, e.g. {"visitor is tracked", "clear.mota", ">=", 0.8}.
struct Expectation {
  std::string name;
  std::string metric;
  std::string comparison;  ///< one of ">=", ">", "<=", "<", "=="
  double threshold = 0.0;
  std::optional<double> value;  ///< empty if the run did not produce the metric
  bool pass = false;
  std::string scope = {};          ///< "person 2, 0-4.5 s"; empty: the whole run
  std::string known_failure = {};  ///< non-empty: a known gap, its failure does not fail the run
  bool report_only = false;        ///< measured and shown, never failing
  /// Over seeds: how many seeds had the value, of how many (-1: one run).
  int present = -1, runs = -1;
  /// What the row says: PASS, FAIL, KNOWN FAILURE (failed, known), FIXED? (a known failure
  /// that holds), REPORT (report-only).
  std::string Outcome() const;
  /// Counts against the run: fails and is neither a known failure nor report-only.
  bool Fails() const { return !pass && known_failure.empty() && !report_only; }
};

/// Fills pass = value compares with threshold (false if value is empty). Throws
/// std::invalid_argument naming the expectation if the comparison is not one of the five.
Expectation MakeExpectation(std::string name, std::string metric, std::string comparison,
                            double threshold, std::optional<double> value);

/// A table of text cells (already formatted); rows shorter than the header are padded.
struct ReportTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int link_column = -1;   ///< cells of this column are relative links, shown as links
  std::string note = {};  ///< a line under the title (what the table measures)
  /// Optional, shaped as rows: a CSS class per cell ("better", "worse", "differs" for a
  /// comparison, "pass", "fail", "known" for a result); "" or absent: none.
  std::vector<std::vector<std::string>> cell_classes = {};
};

/// One number of the headline: what it is, in which terms, and one line on what it measures.
struct HeadlineFigure {
  std::string group;    ///< "3D head centres", "2D head boxes", "interest", "pan/tilt"
  std::string label;    ///< "IDF1"
  std::string value;    ///< formatted, e.g. "0.93" or "0.93 (0.90-0.95 over 5 seeds)"
  std::string meaning;  ///< one line
};

/// A timeline lane label for a ground-truth person.
struct ReportPerson {
  int gt_id = 0;
  std::string label;  ///< e.g. "visitor (1)"
};

/// One frame of the time series. Ids are ground-truth person ids (tracker heads mapped through
/// the frame's matches).
struct ReportSample {
  double time_s = 0.0;                  ///< strictly increasing
  std::vector<int> intent_gt_ids;       ///< persons whose ground-truth intent is 1
  std::optional<int> interested_gt_id;  ///< the tracker's detected interest
  bool interest_unmatched = false;      ///< detected interest on a head matching nobody
  std::optional<int> attended_gt_id;    ///< the head the pan/tilt follows
  bool attending_unmatched = false;     ///< following a head that matches nobody
  std::vector<int> tracked_gt_ids;      ///< persons with a tracker head matched this frame
  std::optional<double> pan_deg;
  std::optional<double> tilt_deg;
  /// The followed person's head bearing (what pan and tilt should be), when one is followed.
  std::optional<double> bearing_pan_deg = std::nullopt;
  std::optional<double> bearing_tilt_deg = std::nullopt;
  /// The angles the tracker last commanded (held until its next command), when it has commanded.
  std::optional<double> commanded_pan_deg = std::nullopt;
  std::optional<double> commanded_tilt_deg = std::nullopt;
};

/// A run's samples spilled to a compact binary file as they arrive (a run of any length holds
/// none of them), read back in order by the plots, as often as they need. The file (in the run's
/// folder) is created on the first sample and removed with the last owner; an empty path keeps
/// the bytes in memory.
class SampleSpill {
 public:
  explicit SampleSpill(std::string path);
  /// Throws std::runtime_error naming the file when it cannot be written, std::invalid_argument
  /// for more than 65,535 ids in one of the sample's lists.
  void Add(const ReportSample& sample);
  std::size_t size() const { return n_; }
  const std::string& path() const { return file_.path(); }
  /// Calls `f` on each sample, in the order added; throws std::runtime_error naming the file
  /// when it cannot be read back.
  void ForEach(const std::function<void(const ReportSample&)>& f) const;

 private:
  mutable SpillFile file_;
  std::size_t n_ = 0;
  std::vector<char> buffer_;
};

/// Another run's timeline and pan/tilt plot (a multi-seed report shows one per seed).
struct ReportRunPlot {
  std::string title;
  std::string href;  ///< that run's own report, relative
  std::vector<ReportSample> samples;
  /// Set: the samples are read from this spill instead (`samples` is then empty).
  std::shared_ptr<const SampleSpill> sample_spill = nullptr;
};

struct KeyFrame {
  std::string caption;
  std::optional<double> time_s;
  std::vector<std::uint8_t> png;  ///< PNG file bytes
};

struct ReportInput {
  std::string title;
  std::vector<std::pair<std::string, std::string>> summary;  ///< key/value lines under the title
  /// The numbers shown first, grouped, each with its meaning; the 3D and interest groups first.
  std::vector<HeadlineFigure> headline;
  std::vector<Expectation> expectations;
  /// Runs whose timelines are shown below this run's (or instead: a report without samples).
  std::vector<ReportRunPlot> run_plots;
  std::vector<ReportTable> tables;
  /// Timeline lanes, in this order; if empty, one lane per id seen in samples, by id.
  std::vector<ReportPerson> persons;
  std::vector<ReportSample> samples;
  /// Set: the samples are read from this spill instead (`samples` is then empty); the page's
  /// bytes are the same.
  std::shared_ptr<const SampleSpill> sample_spill = nullptr;
  std::vector<KeyFrame> key_frames;
  /// The scenario's plan view (PNG file bytes; heed check draws it); empty: no such section.
  std::vector<std::uint8_t> plan_view_png = {};
};

/// A page about several runs (a batch's summary, a comparison of two runs or batches): the
/// verdict given, a summary, tables, and the runs' timelines; no expectations or key frames.
struct SummaryPageInput {
  std::string title;
  std::string verdict_css = "none";  ///< "pass", "fail", "known", "none" (as Verdict::css)
  std::string verdict_text;
  std::vector<std::pair<std::string, std::string>> summary;
  std::vector<ReportTable> tables;
  std::string plots_title = "Intent and attention, pan and tilt, per run";
  std::string plots_note;  ///< a line under the plots' title
  std::vector<ReportPerson> persons;
  std::vector<ReportRunPlot> run_plots;
};
/// The HTML page (same style as BuildHtmlReport); throws as BuildHtmlReport for bad samples.
std::string BuildSummaryPage(const SummaryPageInput& input);
/// Writes BuildSummaryPage(input); throws std::runtime_error naming the file on failure.
void WriteSummaryPage(const SummaryPageInput& input, const std::filesystem::path& path);

/// The HTML page. Throws std::invalid_argument if sample times are not finite and strictly
/// increasing, an angle is not finite, or a key frame is not PNG data (naming the item).
std::string BuildHtmlReport(const ReportInput& input);

/// Writes BuildHtmlReport(input); throws std::runtime_error naming the file on failure.
void WriteHtmlReport(const ReportInput& input, const std::filesystem::path& path);

/// Standard base64 (RFC 4648) with '=' padding.
std::string Base64Encode(const std::vector<std::uint8_t>& bytes);

/// Fixed-point decimal, independent of the C++ and C locales ("-0.000" prints as "0.000").
std::string FormatFixed(double value, int decimals);

/// What the expectations come to, as the badge and the summary both say it.
struct Verdict {
  int passed = 0, failed = 0, known_failures = 0, fixed = 0, report_only = 0;
  /// "pass" (nothing fails, no known failure), "known" (nothing fails but a known failure or a
  /// fixed known failure is open), "fail", "none" (no expectation checked).
  std::string css;
  std::string text;  ///< e.g. "PASS: 4 of 4 expectations met", "PASS with 1 known failure: ..."
};
Verdict VerdictOf(const std::vector<Expectation>& expectations);

// Tables of the scoring results, ready for ReportInput::tables.
ReportTable TrackingSummaryTable(const std::string& title, const TrackingMetrics& m);
ReportTable TrackingPerPersonTable(const std::string& title, const TrackingMetrics& m);
ReportTable InterestSummaryTable(const std::string& title, const InterestMetrics& m);
ReportTable InterestPerPersonTable(const std::string& title, const InterestMetrics& m);
ReportTable IntentIntervalTable(const std::string& title, const InterestMetrics& m);
ReportTable CentringSummaryTable(const std::string& title, const CentringMetrics& m);

}  // namespace heed::scoring
