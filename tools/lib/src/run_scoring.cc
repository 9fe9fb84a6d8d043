#include "heed/cli/run_scoring.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "heed/cli/stats.h"
#include "heed/cli/track.h"
#include "heed/io/json.h"
#include "heed/scoring/centring.h"
#include "heed/scoring/json.h"
#include "heed/scoring/mot_io.h"
#include "heed/scoring/tracking.h"
#include "heed/view/overlay.h"

namespace heed::cli {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
/// A ground-truth head counts as present for the tracking metrics when at least this fraction
/// of it is visible in the left image.
constexpr double kMinVisibleFraction = 0.25;

nlohmann::json BoxJson(const cv::Rect2d& r) { return {r.x, r.y, r.width, r.height}; }
cv::Rect2d BoxFromJson(const nlohmann::json& j, const char* key, const std::string& where) {
  const std::vector<double> v = io::RequireNumbers(j, key, 4, where);
  return {v[0], v[1], v[2], v[3]};
}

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

nlohmann::json ToJson(const FrameTruth& truth) {
  nlohmann::json people = nlohmann::json::array();
  for (const PersonTruth& p : truth.people) {
    people.push_back({{"id", p.id},
                      {"intent", p.intent},
                      {"in_front", p.in_front},
                      {"visible_fraction", p.visible_fraction},
                      {"head_box_px", BoxJson(p.head_box_px)},
                      {"face_box_px", BoxJson(p.face_box_px)},
                      {"p_WoH_W_mm", {p.p_WoH_W_mm.x(), p.p_WoH_W_mm.y(), p.p_WoH_W_mm.z()}}});
  }
  return {{"t_s", truth.t_s},
          {"pan_true_rad", truth.pantilt_true.pan_rad},
          {"tilt_true_rad", truth.pantilt_true.tilt_rad},
          {"moving_true", truth.pantilt_true.moving},
          {"people", people}};
}

FrameTruth FrameTruthFromJson(const nlohmann::json& j, const std::string& where) {
  FrameTruth truth;
  truth.t_s = io::Require<double>(j, "t_s", where);
  truth.pantilt_true.pan_rad = io::Require<double>(j, "pan_true_rad", where);
  truth.pantilt_true.tilt_rad = io::Require<double>(j, "tilt_true_rad", where);
  truth.pantilt_true.moving = io::Require<bool>(j, "moving_true", where);
  if (!j.contains("people") || !j["people"].is_array()) {
    throw std::invalid_argument(where + ".people: expected an array of people");
  }
  for (std::size_t i = 0; i < j["people"].size(); ++i) {
    const nlohmann::json& pj = j["people"][i];
    const std::string at = where + ".people[" + std::to_string(i) + "]";
    PersonTruth p;
    p.id = io::Require<int>(pj, "id", at);
    p.intent = io::Require<bool>(pj, "intent", at);
    p.in_front = io::Require<bool>(pj, "in_front", at);
    p.visible_fraction = io::Require<double>(pj, "visible_fraction", at);
    p.head_box_px = BoxFromJson(pj, "head_box_px", at);
    p.face_box_px = BoxFromJson(pj, "face_box_px", at);
    const std::vector<double> c = io::RequireNumbers(pj, "p_WoH_W_mm", 3, at);
    p.p_WoH_W_mm = {c[0], c[1], c[2]};
    truth.people.push_back(p);
  }
  return truth;
}

std::vector<scoring::Expectation> CheckExpectations(const scenes::Scenario& s,
                                                    nlohmann::json* metrics, int* failed) {
  *failed = 0;
  std::vector<scoring::Expectation> checked;
  nlohmann::json expectations = nlohmann::json::array();
  for (const scenes::Expectation& e : s.expectations) {
    const std::optional<double> value = MetricAt(*metrics, e.metric);
    const std::string where = s.path + ":" + std::to_string(e.source_line);
    scoring::Expectation x = scoring::MakeExpectation(
        e.known_failure.empty() ? where : where + " (known failure: " + e.known_failure + ")",
        e.metric, e.op, e.value, value);
    if (!x.pass && e.known_failure.empty()) ++*failed;
    checked.push_back(x);
    nlohmann::json j = x;
    j["known_failure"] = e.known_failure;
    expectations.push_back(j);
  }
  (*metrics)["expectations"] = expectations;
  (*metrics)["pass"] = *failed == 0;
  return checked;
}

void WriteJsonFile(const std::string& path, const nlohmann::json& value) {
  std::ofstream f(path);
  f << value.dump(2) << "\n";
  if (!f) throw std::runtime_error(path + ": cannot write");
}

namespace {
nlohmann::json MedianAt(const std::vector<const nlohmann::json*>& nodes) {
  const nlohmann::json& first = *nodes.front();
  if (first.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : first.items()) {
      std::vector<const nlohmann::json*> children;
      for (const nlohmann::json* n : nodes) {
        if (n->is_object() && n->contains(key)) children.push_back(&(*n)[key]);
      }
      out[key] = children.size() == nodes.size() ? MedianAt(children) : value;
    }
    return out;
  }
  if (first.is_array()) {
    for (const nlohmann::json* n : nodes) {
      if (!n->is_array() || n->size() != first.size()) return first;
    }
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < first.size(); ++i) {
      std::vector<const nlohmann::json*> children;
      for (const nlohmann::json* n : nodes) children.push_back(&(*n)[i]);
      out.push_back(MedianAt(children));
    }
    return out;
  }
  if (first.is_number()) {
    std::vector<double> values;
    for (const nlohmann::json* n : nodes) {
      if (!n->is_number()) return first;
      values.push_back(n->get<double>());
    }
    return Median(values);
  }
  return first;
}
}  // namespace

nlohmann::json MedianOfRuns(const std::vector<nlohmann::json>& runs) {
  if (runs.empty()) throw std::invalid_argument("MedianOfRuns: no runs");
  std::vector<const nlohmann::json*> nodes;
  for (const nlohmann::json& r : runs) nodes.push_back(&r);
  return MedianAt(nodes);
}

RunScorer::RunScorer(const scenes::Scenario& scenario, const TrackerParams& params,
                     const Eigen::Isometry3d& X_WP, const ScorerOptions& options)
    : scenario_(scenario), params_(params), X_WP_(X_WP), options_(options) {
  const fs::path out(options_.out_dir);
  fs::create_directories(out);
  outputs_.open(out / "outputs.jsonl");
  if (!outputs_) throw std::runtime_error((out / "outputs.jsonl").string() + ": cannot write");
  outputs_ << OutputsHeaderLine(params_) << "\n";
  const std::int64_t n = options_.frames_total;
  for (int k = 0; k < options_.key_frames && n > 0; ++k) {
    key_frame_indices_.push_back((n - 1) * (k + 1) / (options_.key_frames + 1));
  }
}

void RunScorer::Add(const cv::Mat& left_bgr, const TrackerOutput& output, const FrameTruth& truth) {
  const std::int64_t i = frames();
  outputs_ << io::ToJson(output).dump() << "\n";

  FrameRecord rec;
  rec.t_s = truth.t_s;
  rec.interested_id = output.interested_id;
  rec.tracked_id = output.tracked_id;
  rec.tracked_reason = output.tracked_reason;
  rec.pantilt = truth.pantilt_true;
  for (const HeadReport& h : output.heads) rec.head_ids.push_back(h.id);
  std::vector<scoring::HeadObservation> gt_heads, tracker_heads;
  for (const PersonTruth& p : truth.people) {
    if (p.intent) rec.intent_gt_ids.push_back(p.id);
    if (!p.in_front || p.visible_fraction < kMinVisibleFraction) continue;
    gt_heads.push_back({p.id, ToBox(p.head_box_px), p.p_WoH_W_mm, 1.0});
    if (p.face_box_px.area() > 0) {
      rec.faces.push_back({p.id, p.face_box_px.x + p.face_box_px.width / 2,
                           p.face_box_px.y + p.face_box_px.height / 2});
    }
  }
  for (const HeadReport& h : output.heads) {
    if (!CountsAsPerson(h, params_)) continue;
    tracker_heads.push_back({h.id, ToBox(h.face_rect_px), X_WP_ * h.p_PoH_P_mm, 1.0});
  }
  gt_seq_.frames.push_back(std::move(gt_heads));
  tracker_seq_.frames.push_back(std::move(tracker_heads));
  records_.push_back(std::move(rec));

  const bool key = std::find(key_frame_indices_.begin(), key_frame_indices_.end(), i) !=
                   key_frame_indices_.end();
  if (!key && !options_.video) return;
  const cv::Mat view = view::DrawTrackerOverlay(left_bgr, output);
  if (key) {
    std::ostringstream caption;
    caption << "frame " << i + 1 << ", t = " << scoring::FormatFixed(truth.t_s, 2) << " s";
    key_frames_.push_back({caption.str(), truth.t_s, EncodePng(view)});
  }
  if (options_.video) {
    if (!video_.isOpened()) {
      const fs::path mp4 = fs::path(options_.out_dir) / "run.mp4";
      video_.open(mp4.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                  scenario_.frame_rate_hz, view.size());
      if (!video_.isOpened()) throw std::runtime_error(mp4.string() + ": cannot write video");
    }
    video_.write(view);
  }
}

RunResult RunScorer::Finish(const RunTiming& timing) {
  const scenes::Scenario& s = scenario_;
  const fs::path out(options_.out_dir);
  outputs_.flush();
  if (!outputs_) throw std::runtime_error((out / "outputs.jsonl").string() + ": cannot write");
  if (video_.isOpened()) video_.release();
  const auto frames = static_cast<std::int64_t>(records_.size());
  const double dt_s = 1.0 / s.frame_rate_hz;

  // --- Scoring (scoring/ knows neither the simulator nor the tracker) ---
  // Interest and attention name a person through the 3D matches (head centres within 300 mm):
  // they judge whom the tracker attends, not how well its box fits the head's silhouette.
  std::vector<scoring::FrameMatches> matches;
  const scoring::TrackingMetrics tracking = scoring::EvaluateBoxTracking(gt_seq_, tracker_seq_, {});
  const scoring::TrackingMetrics tracking_3d =
      scoring::EvaluateCentreTracking(gt_seq_, tracker_seq_, {}, &matches);
  std::vector<scoring::AttentionFrame> attention;
  std::vector<scoring::ReportSample> samples;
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
    samples.push_back(sample);
  }
  const scoring::InterestMetrics interest = scoring::ComputeInterestMetrics(attention);
  scoring::CentringParams centring_params;
  centring_params.image_width_px = s.rig.camera.width_px;
  centring_params.image_height_px = s.rig.camera.height_px;
  centring_params.cx_px = s.rig.camera.cx_px;
  centring_params.cy_px = s.rig.camera.cy_px;
  centring_params.band_fraction = params_.centre_band_fraction;
  const scoring::CentringMetrics centring =
      scoring::ComputeCentringMetrics(attention, centring_params);

  nlohmann::json metrics;
  metrics["scenario"] = s.name;
  metrics["file"] = s.path;
  metrics["seed"] = s.seed;
  metrics["mode"] = s.mode;
  metrics["tracker"] = TrackerParamsJson(params_);
  metrics["frames"] = frames;
  metrics["duration_s"] = static_cast<double>(frames) * dt_s;
  metrics["tracking"] = tracking;
  metrics["tracking_3d"] = tracking_3d;
  metrics["interest"] = interest;
  metrics["centring"] = centring;
  metrics["timing"] = {{"sim_ms_per_frame", Median(timing.source_ms)},
                       {"tracker_ms_per_frame", Median(timing.tracker_ms)},
                       {"wall_s", timing.wall_s},
                       {"realtime_factor", timing.wall_s > 0 ? frames * dt_s / timing.wall_s : 0.0},
                       {"paced", timing.paced},
                       {"late_frames", timing.late_frames}};

  RunResult result;
  result.frames = frames;
  const std::vector<scoring::Expectation> checked =
      CheckExpectations(s, &metrics, &result.expectations_failed);
  result.expectations_hold = result.expectations_failed == 0;

  // --- Outputs ---
  WriteJsonFile((out / "metrics.json").string(), metrics);
  scoring::WriteMotFile(out / "gt.txt", scoring::ToMotRecords(gt_seq_));
  scoring::WriteMotFile(out / "tracks.txt", scoring::ToMotRecords(tracker_seq_));
  {
    std::ofstream f(out / "timeline.jsonl");
    for (std::size_t i = 0; i < records_.size(); ++i) {
      const FrameRecord& r = records_[i];
      nlohmann::json intent = nlohmann::json::object();
      for (const scenes::PersonSpec& p : s.people) {
        intent[std::to_string(p.id)] = p.IntendsAt(r.t_s);
      }
      f << nlohmann::json{{"frame", i + 1},
                          {"t_s", r.t_s},
                          {"intent", intent},
                          {"interested_id", OptionalId(r.interested_id)},
                          {"interested_gt_id", OptionalId(samples[i].interested_gt_id)},
                          {"tracked_id", OptionalId(r.tracked_id)},
                          {"tracked_reason", ToString(r.tracked_reason)},
                          {"head_ids", r.head_ids},
                          {"pan_rad", r.pantilt.pan_rad},
                          {"tilt_rad", r.pantilt.tilt_rad}}
               .dump()
        << "\n";
    }
    if (!f) throw std::runtime_error((out / "timeline.jsonl").string() + ": cannot write");
  }
  scoring::ReportInput report;
  report.title = s.name;
  report.summary = {
      {"file", s.path},
      {"seed", std::to_string(s.seed)},
      {"mode", s.mode},
      {"tracker profile", ToString(params_.profile)},
      {"frames", std::to_string(frames)},
      {"result", result.expectations_hold ? "PASS" : "FAIL"},
      {"realtime factor", scoring::FormatFixed(metrics["timing"]["realtime_factor"], 2)}};
  if (!s.description.empty())
    report.summary.insert(report.summary.begin() + 1, {"about", s.description});
  report.expectations = checked;
  report.tables = {scoring::TrackingSummaryTable("Tracking (head boxes, IoU 0.5)", tracking),
                   scoring::TrackingPerPersonTable("Tracking per person", tracking),
                   scoring::TrackingSummaryTable("Tracking (head centres, 300 mm)", tracking_3d),
                   scoring::InterestSummaryTable("Interest", interest),
                   scoring::InterestPerPersonTable("Interest per person", interest),
                   scoring::IntentIntervalTable("Intent intervals", interest),
                   scoring::CentringSummaryTable("Pan/tilt centring", centring)};
  for (const scenes::PersonSpec& p : s.people) {
    report.persons.push_back({p.id, "person " + std::to_string(p.id)});
  }
  report.samples = std::move(samples);
  report.key_frames = std::move(key_frames_);
  scoring::WriteHtmlReport(report, out / "report.html");
  result.metrics = std::move(metrics);
  return result;
}

}  // namespace heed::cli
