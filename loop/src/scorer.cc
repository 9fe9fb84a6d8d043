#include "heed/loop/scorer.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "heed/io/atomic_file.h"
#include "heed/io/json.h"
#include "heed/scoring/centring.h"
#include "heed/scoring/json.h"
#include "heed/scoring/mot_io.h"
#include "heed/scoring/tracking.h"
#include "heed/tracker/params_fields.h"
#include "heed/view/overlay.h"

namespace heed::loop {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

scoring::Box2d ToBox(const cv::Rect2d& r) { return {r.x, r.y, r.width, r.height}; }
scoring::Box2d ToBox(const cv::Rect& r) {
  return {double(r.x), double(r.y), double(r.width), double(r.height)};
}

std::vector<std::uint8_t> EncodePng(const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", image, bytes);
  return bytes;
}

nlohmann::json OptionalId(const std::optional<int>& id) {
  return id ? nlohmann::json(*id) : nlohmann::json();
}

}  // namespace

struct ScorerSink::Scores {
  scoring::TrackingMetrics tracking, tracking_3d;
  scoring::InterestMetrics interest;
  scoring::CentringMetrics centring;
  std::vector<scoring::ReportSample> samples;
};

void WriteJsonFile(const std::string& path, const nlohmann::json& value) {
  io::WriteFileAtomically(path, value.dump(2) + "\n");  // never half a file (io/atomic_file.h)
}

std::vector<scoring::ExpectationSpec> ExpectationsOf(const scenes::Scenario& s) {
  std::vector<scoring::ExpectationSpec> specs;
  for (const scenes::Expectation& e : s.expectations) {
    specs.push_back(
        {s.path + ":" + std::to_string(e.source_line), e.metric, e.op, e.value, e.known_failure});
  }
  return specs;
}

ScorerSink::ScorerSink(const scenes::Scenario& scenario, const TrackerParams& params,
                       const Eigen::Isometry3d& X_WP, const ScorerOptions& options)
    : scenario_(scenario),
      params_(params),
      policy_(scoring::PolicyFor(params.gamma_face_s)),
      X_WP_(X_WP),
      options_(options) {
  fs::create_directories(options_.out_dir);
  const std::int64_t n = options_.frames_total;
  for (int k = 0; k < options_.key_frames && n > 0; ++k) {
    key_frame_indices_.push_back((n - 1) * (k + 1) / (options_.key_frames + 1));
  }
}

void ScorerSink::OnFrame(const FrameEvent& event) {
  if (event.truth == nullptr) {
    throw std::invalid_argument("scorer: frame " + std::to_string(event.index + 1) +
                                " has no ground truth");
  }
  const io::FrameTruth& truth = *event.truth;
  const TrackerOutput& output = event.output;
  const std::int64_t i = frames();
  FrameRecord rec;
  rec.t_s = truth.t_s;
  rec.interested_id = output.interested_id;
  rec.tracked_id = output.tracked_id;
  rec.tracked_reason = output.tracked_reason;
  rec.pantilt = truth.pantilt_true;
  for (const HeadReport& h : output.heads) rec.head_ids.push_back(h.id);
  std::vector<scoring::HeadObservation> gt_heads, tracker_heads;
  for (const io::PersonTruth& p : truth.people) {
    if (p.intent) rec.intent_gt_ids.push_back(p.id);
    if (!scoring::GroundTruthHeadCounts(policy_, p.in_front, p.visible_fraction)) continue;
    gt_heads.push_back({p.id, ToBox(p.head_box_px), p.p_WoH_W_mm, 1.0});
    if (p.face_box_px.area() > 0) {
      rec.faces.push_back({p.id, p.face_box_px.x + p.face_box_px.width / 2,
                           p.face_box_px.y + p.face_box_px.height / 2});
    }
  }
  for (const HeadReport& h : output.heads) {
    if (!scoring::CountsAsPerson(policy_, h.since_face_s)) continue;
    tracker_heads.push_back({h.id, ToBox(h.face_rect_px), X_WP_ * h.p_PoH_P_mm, 1.0});
  }
  gt_seq_.frames.push_back(std::move(gt_heads));
  tracker_seq_.frames.push_back(std::move(tracker_heads));
  records_.push_back(std::move(rec));
  AddKeyFrameAndVideo(i, event);
}

void ScorerSink::AddKeyFrameAndVideo(std::int64_t i, const FrameEvent& event) {
  const bool key = std::find(key_frame_indices_.begin(), key_frame_indices_.end(), i) !=
                   key_frame_indices_.end();
  if (!key && !options_.video) return;
  // The tracker's state, the ground truth's heads and a legend: a key frame reads on its own.
  cv::Mat view = view::DrawTrackerOverlay(event.frame.left_bgr, event.output);
  std::vector<view::TruthHead> truth_heads;
  for (const io::PersonTruth& p : event.truth->people) {
    if (p.in_front) truth_heads.push_back({p.id, p.head_box_px, p.intent});
  }
  view::DrawTruthHeads(truth_heads, 2, &view);
  view = view::WithLegend(view, /*with_truth=*/true);
  if (key) {
    const double t_s = event.truth->t_s;
    std::ostringstream caption;
    caption << "frame " << i + 1 << ", t = " << scoring::FormatFixed(t_s, 2) << " s";
    key_frames_.push_back({caption.str(), t_s, EncodePng(view)});
  }
  if (options_.video) {
    if (!video_.isOpened()) {
      const fs::path mp4 = fs::path(options_.out_dir) / "run.mp4";
      // H.264, which browsers play in the report; FFmpeg's MPEG-4 Part 2 where the FFmpeg
      // build has no H.264 encoder (said on stderr, as browsers will not play it).
      video_.open(mp4.string(), cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                  scenario_.frame_rate_hz, view.size());
      if (!video_.isOpened()) {
        std::fprintf(stderr,
                     "heed: %s: no H.264 encoder in this FFmpeg; writing MPEG-4 Part 2, which "
                     "browsers do not play\n",
                     mp4.string().c_str());
        video_.open(mp4.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                    scenario_.frame_rate_hz, view.size());
      }
      if (!video_.isOpened()) throw std::runtime_error(mp4.string() + ": cannot write video");
    }
    video_.write(view);
  }
}

void ScorerSink::OnEnd(const Result&) {
  if (video_.isOpened()) video_.release();
}

// Scoring (scoring/ knows neither the simulator nor the tracker). Interest and attention name
// a person through the 3D matches (head centres within 300 mm): they judge whom the tracker
// attends, not how well its box fits the head's silhouette.
ScorerSink::Scores ScorerSink::Score() const {
  Scores s;
  std::vector<scoring::FrameMatches> matches;
  s.tracking = scoring::EvaluateBoxTracking(gt_seq_, tracker_seq_, {});
  s.tracking_3d = scoring::EvaluateCentreTracking(gt_seq_, tracker_seq_, {}, &matches);
  std::vector<scoring::AttentionFrame> attention;
  for (std::size_t i = 0; i < records_.size(); ++i) {
    const FrameRecord& r = records_[i];
    scoring::AttentionFrame a;
    a.time_s = r.t_s;
    a.intent_gt_ids = r.intent_gt_ids;
    a.attending = r.interested_id.has_value();
    if (a.attending) a.attended_gt_id = scoring::GtIdOfTracker(matches[i], *r.interested_id);
    a.face_centres_px = r.faces;
    attention.push_back(a);

    scoring::ReportSample sample;
    sample.time_s = r.t_s;
    sample.intent_gt_ids = r.intent_gt_ids;
    sample.interested_gt_id = a.attended_gt_id;
    sample.interest_unmatched = a.attending && !a.attended_gt_id;
    if (r.tracked_id) {
      sample.attended_gt_id = scoring::GtIdOfTracker(matches[i], *r.tracked_id);
      sample.attending_unmatched = !sample.attended_gt_id;
    }
    for (const scoring::Match& m : matches[i]) sample.tracked_gt_ids.push_back(m.gt_id);
    sample.pan_deg = r.pantilt.pan_rad * 180.0 / kPi;
    sample.tilt_deg = r.pantilt.tilt_rad * 180.0 / kPi;
    s.samples.push_back(sample);
  }
  s.interest = scoring::ComputeInterestMetrics(attention);
  scoring::CentringParams centring;
  centring.image_width_px = scenario_.rig.camera.width_px;
  centring.image_height_px = scenario_.rig.camera.height_px;
  centring.cx_px = scenario_.rig.camera.cx_px;
  centring.cy_px = scenario_.rig.camera.cy_px;
  centring.band_fraction = params_.centre_band_fraction;
  s.centring = scoring::ComputeCentringMetrics(attention, centring);
  return s;
}

// The layout of metrics.json (README.md lists the sections).
nlohmann::json ScorerSink::MetricsJson(const Scores& scores, const Timing& timing) const {
  const scenes::Scenario& s = scenario_;
  const auto frames = static_cast<std::int64_t>(records_.size());
  const double dt_s = 1.0 / s.frame_rate_hz;
  nlohmann::json metrics;
  metrics["scenario"] = s.name;
  metrics["file"] = s.path;
  metrics["seed"] = s.seed;
  metrics["mode"] = s.mode;
  metrics["tracker"] = io::ToJson(params_);
  metrics["frames"] = frames;
  metrics["duration_s"] = static_cast<double>(frames) * dt_s;
  metrics["tracking"] = scores.tracking;
  metrics["tracking_3d"] = scores.tracking_3d;
  metrics["interest"] = scores.interest;
  metrics["centring"] = scores.centring;
  metrics["timing"] = {{"sim_ms_per_frame", scoring::UpperMedian(timing.source_ms)},
                       {"tracker_ms_per_frame", scoring::UpperMedian(timing.tracker_ms)},
                       {"wall_s", timing.wall_s},
                       {"realtime_factor", timing.wall_s > 0 ? frames * dt_s / timing.wall_s : 0.0},
                       {"paced", timing.paced},
                       {"late_frames", timing.late_frames}};
  return metrics;
}

void ScorerSink::WriteTimeline(const Scores& scores) const {
  const fs::path path = fs::path(options_.out_dir) / "timeline.jsonl";
  std::ofstream f(path);
  for (std::size_t i = 0; i < records_.size(); ++i) {
    const FrameRecord& r = records_[i];
    nlohmann::json intent = nlohmann::json::object();
    for (const scenes::PersonSpec& p : scenario_.people) {
      intent[std::to_string(p.id)] = p.IntendsAt(r.t_s);
    }
    f << nlohmann::json{{"frame", i + 1},
                        {"t_s", r.t_s},
                        {"intent", intent},
                        {"interested_id", OptionalId(r.interested_id)},
                        {"interested_gt_id", OptionalId(scores.samples[i].interested_gt_id)},
                        {"tracked_id", OptionalId(r.tracked_id)},
                        {"tracked_reason", ToString(r.tracked_reason)},
                        {"head_ids", r.head_ids},
                        {"pan_rad", r.pantilt.pan_rad},
                        {"tilt_rad", r.pantilt.tilt_rad}}
             .dump()
      << "\n";
  }
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

void ScorerSink::WriteReport(const Scores& scores, const nlohmann::json& metrics,
                             const std::vector<scoring::Expectation>& checked, bool pass) {
  const scenes::Scenario& s = scenario_;
  scoring::ReportInput report;
  report.title = s.name;
  report.summary = {
      {"file", s.path},
      {"seed", std::to_string(s.seed)},
      {"mode", s.mode},
      {"tracker profile", ToString(params_.profile)},
      {"frames", std::to_string(records_.size())},
      {"result", pass ? "PASS" : "FAIL"},
      {"realtime factor", scoring::FormatFixed(metrics["timing"]["realtime_factor"], 2)}};
  if (!s.description.empty()) {
    report.summary.insert(report.summary.begin() + 1, {"about", s.description});
  }
  report.expectations = checked;
  report.tables = {
      scoring::TrackingSummaryTable("Tracking (head boxes, IoU 0.5)", scores.tracking),
      scoring::TrackingPerPersonTable("Tracking per person", scores.tracking),
      scoring::TrackingSummaryTable("Tracking (head centres, 300 mm)", scores.tracking_3d),
      scoring::InterestSummaryTable("Interest", scores.interest),
      scoring::InterestPerPersonTable("Interest per person", scores.interest),
      scoring::IntentIntervalTable("Intent intervals", scores.interest),
      scoring::CentringSummaryTable("Pan/tilt centring", scores.centring)};
  for (const scenes::PersonSpec& p : s.people) {
    report.persons.push_back({p.id, "person " + std::to_string(p.id)});
  }
  report.samples = scores.samples;
  report.key_frames = std::move(key_frames_);
  scoring::WriteHtmlReport(report, fs::path(options_.out_dir) / "report.html");
}

RunResult ScorerSink::Finish(const Timing& timing) {
  if (video_.isOpened()) video_.release();
  const fs::path out(options_.out_dir);
  const Scores scores = Score();
  nlohmann::json metrics = MetricsJson(scores, timing);
  RunResult result;
  result.frames = frames();
  const std::vector<scoring::Expectation> checked =
      scoring::CheckExpectations(ExpectationsOf(scenario_), &metrics, &result.expectations_failed);
  result.expectations_hold = result.expectations_failed == 0;
  WriteJsonFile((out / "metrics.json").string(), metrics);
  scoring::WriteMotFile(out / "gt.txt", scoring::ToMotRecords(gt_seq_));
  scoring::WriteMotFile(out / "tracks.txt", scoring::ToMotRecords(tracker_seq_));
  WriteTimeline(scores);
  WriteReport(scores, metrics, checked, result.expectations_hold);
  result.metrics = std::move(metrics);
  return result;
}

RunResult WriteOverSeeds(const scenes::Scenario& s, const std::vector<SeedRun>& seed_runs,
                         const std::string& out_dir) {
  if (seed_runs.empty()) throw std::invalid_argument("WriteOverSeeds: no runs");
  const fs::path out(out_dir);
  std::vector<nlohmann::json> runs;
  RunResult result;
  scoring::ReportTable table;
  table.title = "Per seed (each seed's own report has the timeline and key frames)";
  table.header = {"seed", "alone"};
  for (const scenes::Expectation& e : s.expectations) table.header.push_back(e.metric);
  table.header.push_back("report");
  for (const SeedRun& r : seed_runs) {
    runs.push_back(r.result.metrics);
    result.frames += r.result.frames;
    result.stopped = result.stopped || r.result.stopped;
    std::vector<std::string> row = {std::to_string(r.seed),
                                    r.result.expectations_hold ? "pass" : "fail"};
    for (const scenes::Expectation& e : s.expectations) {
      const std::optional<double> v = scoring::MetricAt(r.result.metrics, e.metric);
      row.push_back(v ? scoring::FormatFixed(*v, 3) : "-");
    }
    row.push_back(r.name + "/report.html");
    table.rows.push_back(row);
  }

  nlohmann::json metrics = scoring::MedianOfRuns(runs);
  metrics.erase("seed");
  metrics["seeds"] = nlohmann::json::array();
  for (const SeedRun& r : seed_runs) metrics["seeds"].push_back(r.seed);
  metrics["aggregate"] = "median over seeds";
  metrics["per_seed"] = runs;
  for (nlohmann::json& r : metrics["per_seed"]) r.erase("expectations");
  const std::vector<scoring::Expectation> checked =
      scoring::CheckExpectations(ExpectationsOf(s), &metrics, &result.expectations_failed);
  result.expectations_hold = result.expectations_failed == 0;
  WriteJsonFile((out / "metrics.json").string(), metrics);

  scoring::ReportInput report;
  report.title = s.name + " (median over " + std::to_string(runs.size()) + " seeds)";
  report.summary = {{"file", s.path},
                    {"mode", s.mode},
                    {"result", result.expectations_hold ? "PASS" : "FAIL"},
                    {"expectations", "checked on the median of each metric over the seeds"}};
  report.expectations = checked;
  std::vector<std::string> median_row = {"median", result.expectations_hold ? "pass" : "fail"};
  for (const scoring::Expectation& e : checked) {
    median_row.push_back(e.value ? scoring::FormatFixed(*e.value, 3) : "-");
  }
  table.rows.push_back(median_row);
  report.tables = {table};
  scoring::WriteHtmlReport(report, out / "report.html");
  result.metrics = std::move(metrics);
  return result;
}

}  // namespace heed::loop
