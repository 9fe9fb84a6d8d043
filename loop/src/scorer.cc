#include "heed/loop/scorer.h"

#include <algorithm>
#include <cmath>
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

// The bearing of a head from the pan/tilt base P (geometry.h: x right, y down, z forward; pan
// > 0 right, tilt > 0 up): the angles that point the axes' origin at the head centre.
scoring::Bearing BearingOf(int gt_id, const Eigen::Vector3d& p_PoH_P) {
  return {gt_id, std::atan2(p_PoH_P.x(), p_PoH_P.z()),
          std::atan2(-p_PoH_P.y(), std::hypot(p_PoH_P.x(), p_PoH_P.z()))};
}

// The ground-truth person whose head centre is nearest the interested head's, within 300 mm
// (the 3D matching distance): names whom attention is on in a key frame's caption.
std::optional<int> NearestPerson(const TrackerOutput& output,
                                 const std::vector<scoring::HeadObservation>& gt_heads,
                                 const Eigen::Isometry3d& X_WP) {
  if (!output.interested_id) return std::nullopt;
  for (const HeadReport& h : output.heads) {
    if (h.id != *output.interested_id) continue;
    const Eigen::Vector3d p_W = X_WP * h.p_PoH_P_mm;
    std::optional<int> best;
    double best_mm = 300.0;
    for (const scoring::HeadObservation& g : gt_heads) {
      const double d = (g.p_WoH_W_mm - p_W).norm();
      if (d <= best_mm) {
        best_mm = d;
        best = g.id;
      }
    }
    return best;
  }
  return std::nullopt;
}

}  // namespace

void ScorerSink::MotStream::Open(const std::string& file_path) {
  path = file_path;
  file.open(path, std::ios::binary);
  if (!file) error = path + ": cannot open for writing";
}

void ScorerSink::MotStream::Add(std::int64_t frame_index,
                                const std::vector<scoring::HeadObservation>& heads) {
  if (!error.empty()) return;
  const std::vector<scoring::MotRecord> frame =
      scoring::ToMotRecords(static_cast<int>(frame_index + 1), heads);
  try {
    scoring::WriteMot(file, frame, records);
  } catch (const std::invalid_argument& e) {
    error = e.what();
    bad_record = true;
  }
  records += frame.size();
}

void ScorerSink::MotStream::Close() {
  if (error.empty()) {
    file.flush();
    if (!file) error = path + ": write failed";
  }
  file.close();
  if (error.empty()) return;
  if (bad_record) throw std::invalid_argument(error);
  throw std::runtime_error(error);
}

void WriteJsonFile(const std::string& path, const nlohmann::json& value) {
  io::WriteFileAtomically(path, value.dump(2) + "\n");  // never half a file (io/atomic_file.h)
}

std::vector<scoring::ExpectationSpec> ExpectationsOf(const scenes::Scenario& s) {
  std::vector<scoring::ExpectationSpec> specs;
  for (const scenes::Expectation& e : s.expectations) {
    scoring::ExpectationSpec spec;
    spec.where = s.path + ":" + std::to_string(e.source_line);
    spec.metric = e.metric;
    spec.comparison = e.op;
    spec.threshold = e.value;
    spec.known_failure = e.known_failure;
    spec.report_only = e.report_only;
    spec.person = e.person;
    spec.interval = e.interval;
    spec.during_s = e.during_s;
    specs.push_back(spec);
  }
  return specs;
}

std::optional<double> LookUpScoped(const nlohmann::json& metrics,
                                   const scoring::ExpectationSpec& e) {
  if (e.interval) {
    const nlohmann::json* list = nullptr;
    if (metrics.contains("attention") && metrics["attention"].contains("intervals")) {
      list = &metrics["attention"]["intervals"];
    }
    if (list == nullptr || !list->is_array()) return std::nullopt;
    int k = 0;
    for (const nlohmann::json& iv : *list) {
      if (e.person && iv.value("gt_id", 0) != *e.person) continue;
      if (++k == *e.interval) return scoring::MetricAt(iv, e.metric);
    }
    return std::nullopt;
  }
  if (e.person) {
    const std::string id = std::to_string(*e.person);
    if (!metrics.contains("persons") || !metrics["persons"].contains(id)) return std::nullopt;
    return scoring::MetricAt(metrics["persons"][id], e.metric);
  }
  return scoring::MetricAt(metrics, e.metric);
}

ScorerSink::ScorerSink(const scenes::Scenario& scenario, const TrackerParams& params,
                       const Eigen::Isometry3d& X_WP, const ScorerOptions& options)
    : scenario_(scenario),
      params_(params),
      policy_(scoring::PolicyFor(params.gamma_face_s)),
      X_WP_(X_WP),
      options_(options),
      engagement_(params) {
  fs::create_directories(options_.out_dir);
  const fs::path out(options_.out_dir);
  gt_mot_.Open((out / "gt.txt").string());
  tracker_mot_.Open((out / "tracks.txt").string());
  timeline_path_ = (out / "timeline.jsonl").string();
  timeline_.open(timeline_path_);
  CheckTimeline();
  scoring::CentringParams centring;
  centring.image_width_px = scenario_.rig.camera.width_px;
  centring.image_height_px = scenario_.rig.camera.height_px;
  centring.cx_px = scenario_.rig.camera.cx_px;
  centring.cy_px = scenario_.rig.camera.cy_px;
  centring.band_fraction = params_.centre_band_fraction;
  std::vector<int> ids;
  for (const scenes::PersonSpec& p : scenario_.people) ids.push_back(p.id);
  // HOTA's second pass reads each frame back from a spill file, removed once read.
  run_ = std::make_unique<Scope>((out / ".hota-run").string(), centring, ids);
  const std::vector<scoring::ExpectationSpec> specs = ExpectationsOf(scenario_);
  for (std::size_t k = 0; k < specs.size(); ++k) {
    windows_.push_back(
        {specs[k].during_s
             ? std::make_unique<Scope>((out / (".hota-window-" + std::to_string(k))).string(),
                                       centring, ids)
             : nullptr,
         specs[k].during_s.value_or(std::pair<double, double>{})});
  }
  // The report's samples go to a file as they come (read back by the plots, removed with the
  // last holder: the run's result, which a multi-seed report plots).
  samples_ = std::make_shared<scoring::SampleSpill>((out / ".report-samples.spill").string());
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
  if (output.command.move) last_command_ = output.command;
  rec.commanded = last_command_;
  for (const HeadReport& h : output.heads) rec.head_ids.push_back(h.id);
  for (const PersonEngagement& e : engagement_.Update(output)) {
    if (e.level == EngagementLevel::kEngaged) rec.engaged_head_ids.push_back(e.id);
  }
  std::vector<scoring::HeadObservation> gt_heads, tracker_heads;
  const Eigen::Isometry3d X_PW = X_WP_.inverse();
  for (const io::PersonTruth& p : truth.people) {
    if (p.intent) rec.intent_gt_ids.push_back(p.id);
    if (!scoring::GroundTruthHeadCounts(policy_, p.in_front, p.visible_fraction)) continue;
    gt_heads.push_back({p.id, ToBox(p.head_box_px), p.p_WoH_W_mm, 1.0});
    rec.bearings.push_back(BearingOf(p.id, X_PW * p.p_WoH_W_mm));
    if (p.face_box_px.area() > 0) {
      rec.faces.push_back({p.id, p.face_box_px.x + p.face_box_px.width / 2,
                           p.face_box_px.y + p.face_box_px.height / 2});
    }
  }
  for (const HeadReport& h : output.heads) {
    if (!scoring::CountsAsPerson(policy_, h.since_face_s, h.SincePerson())) continue;
    tracker_heads.push_back({h.id, ToBox(h.face_rect_px), X_WP_ * h.p_PoH_P_mm, 1.0});
  }
  rec.interested_person = NearestPerson(output, gt_heads, X_WP_);
  rec.pictures = static_cast<int>(truth.pictures.size());
  for (const io::PictureTruth& p : truth.pictures) rec.pictures_in_view += p.wholly_in_view;
  gt_mot_.Add(i, gt_heads);
  tracker_mot_.Add(i, tracker_heads);
  ++frames_;
  if (scoring_error_.empty()) {
    try {
      for (Window& w : windows_) {
        if (w.scope != nullptr && rec.t_s >= w.during_s.first && rec.t_s < w.during_s.second)
          w.scope->attention.Add(AddToScope(w.scope.get(), rec, gt_heads, tracker_heads));
      }
      scoring::AttentionFrame a = AddToScope(run_.get(), rec, gt_heads, tracker_heads);
      scoring::ReportSample sample;
      sample.time_s = rec.t_s;
      sample.intent_gt_ids = rec.intent_gt_ids;
      sample.interested_gt_id = a.attended_gt_id;
      sample.interest_unmatched = a.attending && !a.attended_gt_id;
      if (rec.tracked_id) {
        sample.attended_gt_id = a.followed_gt_id;
        sample.attending_unmatched = !a.followed_gt_id;
      }
      sample.tracked_gt_ids = a.tracked_gt_ids;
      sample.pan_deg = rec.pantilt.pan_rad * 180.0 / kPi;
      sample.tilt_deg = rec.pantilt.tilt_rad * 180.0 / kPi;
      if (rec.commanded) {
        sample.commanded_pan_deg = rec.commanded->pan_rad * 180.0 / kPi;
        sample.commanded_tilt_deg = rec.commanded->tilt_rad * 180.0 / kPi;
      }
      for (const scoring::Bearing& b : a.bearings) {
        if (b.gt_id != a.followed_gt_id) continue;
        sample.bearing_pan_deg = b.pan_rad * 180.0 / kPi;
        sample.bearing_tilt_deg = b.tilt_rad * 180.0 / kPi;
      }
      AddTimelineLine(rec, a.attended_gt_id);
      run_->attention.Add(std::move(a));
      samples_->Add(sample);
    } catch (const std::invalid_argument& e) {
      scoring_error_ = e.what();
    }
  }
  AddKeyFrameAndVideo(i, event, rec);
  previous_ = std::move(rec);
  previous_tracker_heads_ = std::move(tracker_heads);
}

void ScorerSink::AddTimelineLine(const FrameRecord& r, const std::optional<int>& interested_gt_id) {
  if (!timeline_error_.empty()) return;
  nlohmann::json intent = nlohmann::json::object();
  for (const scenes::PersonSpec& p : scenario_.people) {
    intent[std::to_string(p.id)] = p.IntendsAt(r.t_s);
  }
  timeline_ << nlohmann::json{{"frame", frames_},
                              {"t_s", r.t_s},
                              {"intent", intent},
                              {"interested_id", OptionalId(r.interested_id)},
                              {"interested_gt_id", OptionalId(interested_gt_id)},
                              {"tracked_id", OptionalId(r.tracked_id)},
                              {"tracked_reason", ToString(r.tracked_reason)},
                              {"head_ids", r.head_ids},
                              {"pan_rad", r.pantilt.pan_rad},
                              {"tilt_rad", r.pantilt.tilt_rad}}
                   .dump()
            << "\n";
  CheckTimeline();
}

void ScorerSink::CheckTimeline() {
  if (timeline_error_.empty() && !timeline_) timeline_error_ = timeline_path_ + ": cannot write";
}

std::string ScorerSink::EventsAt(const FrameRecord& now) const {
  if (!previous_) return "";
  const FrameRecord& before = *previous_;
  std::vector<std::string> events;
  for (int id : now.intent_gt_ids) {
    if (std::find(before.intent_gt_ids.begin(), before.intent_gt_ids.end(), id) ==
        before.intent_gt_ids.end()) {
      events.push_back("intent onset: person " + std::to_string(id));
    }
  }
  if (now.interested_id != before.interested_id) {
    if (!before.interested_id) {
      events.push_back("attention gained: head " + std::to_string(*now.interested_id));
    } else if (!now.interested_id) {
      events.push_back("attention lost: head " + std::to_string(*before.interested_id));
    } else {
      std::string e = "attention switched: head " + std::to_string(*before.interested_id) + " to " +
                      std::to_string(*now.interested_id);
      if (now.interested_person && now.interested_person == before.interested_person) {
        e += " (both on person " + std::to_string(*now.interested_person) + ": an identity switch)";
      }
      events.push_back(e);
    }
  }
  // A head that counted as a person (a face seen on it) and is gone.
  for (const scoring::HeadObservation& h : previous_tracker_heads_) {
    if (std::find(now.head_ids.begin(), now.head_ids.end(), h.id) == now.head_ids.end()) {
      events.push_back("head " + std::to_string(h.id) + " lost");
    }
  }
  std::string text;
  for (const std::string& e : events) text += (text.empty() ? "" : "; ") + e;
  return text;
}

void ScorerSink::AddKeyFrameAndVideo(std::int64_t i, const FrameEvent& event,
                                     const FrameRecord& now) {
  const bool even = std::find(key_frame_indices_.begin(), key_frame_indices_.end(), i) !=
                    key_frame_indices_.end();
  std::string what = EventsAt(now);
  const double t_s = event.truth->t_s;
  const bool at_event =
      !what.empty() && event_frames_ < options_.event_key_frames && t_s - last_event_t_s_ >= 0.5;
  if (!at_event) what.clear();
  const bool key = even || at_event;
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
    if (at_event) {
      ++event_frames_;
      last_event_t_s_ = t_s;
    }
    std::ostringstream caption;
    caption << "frame " << i + 1 << (what.empty() ? "" : ": " + what);
    // Encoded with the report, after the loop: a PNG costs ~10 ms, a frame's whole budget.
    key_frames_.push_back({caption.str(), t_s, {}});
    key_frame_views_.push_back(view);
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

ScorerSink::Scope::Scope(const std::string& spill_stem, const scoring::CentringParams& centring,
                         std::vector<int> person_ids)
    : box(scoring::BoxTrackingParams{}, spill_stem + "-2d.spill"),
      centre(scoring::CentreTrackingParams{}, spill_stem + "-3d.spill"),
      attention(centring, std::move(person_ids), spill_stem) {}

// Scoring (scoring/ knows neither the simulator nor the tracker). Interest and attention name
// a person through the 3D matches (head centres within 300 mm): they judge whom the tracker
// attends, not how well its box fits the head's silhouette.
scoring::AttentionFrame ScorerSink::AddToScope(
    Scope* scope, const FrameRecord& r, const std::vector<scoring::HeadObservation>& gt,
    const std::vector<scoring::HeadObservation>& tracker) {
  scope->box.Add(gt, tracker);
  const scoring::FrameMatches m = scope->centre.Add(gt, tracker);
  ++scope->frames;
  scoring::AttentionFrame a;
  a.time_s = r.t_s;
  a.intent_gt_ids = r.intent_gt_ids;
  a.attending = r.interested_id.has_value();
  if (a.attending) {
    a.attended_gt_id = scoring::GtIdOfTracker(m, *r.interested_id);
    a.attended_tracker_id = r.interested_id;
  }
  if (r.tracked_id) a.followed_gt_id = scoring::GtIdOfTracker(m, *r.tracked_id);
  a.framing_group = r.tracked_reason == TrackReason::kGroup;
  for (const scoring::HeadObservation& h : gt) a.visible_gt_ids.push_back(h.id);
  a.face_centres_px = r.faces;
  a.bearings = r.bearings;
  for (const scoring::Match& x : m) a.tracked_gt_ids.push_back(x.gt_id);
  a.pan_rad = r.pantilt.pan_rad;
  a.tilt_rad = r.pantilt.tilt_rad;
  a.pictures = r.pictures;
  a.pictures_in_view = r.pictures_in_view;
  for (int head : r.engaged_head_ids) {
    const std::optional<int> gt_id = scoring::GtIdOfTracker(m, head);
    if (gt_id) {
      a.engaged_gt_ids.push_back(*gt_id);
    } else {
      ++a.engaged_unmatched;
    }
  }
  return a;
}

scoring::RunScores ScorerSink::ScoresOf(Scope* scope) {
  scoring::RunScores run;
  run.tracking = scope->box.Result();
  run.tracking_3d = scope->centre.Result();
  scope->attention.Result(&run);
  return run;
}

std::vector<std::optional<double>> ScorerSink::MeasureWindows() {
  std::vector<std::optional<double>> values;
  const std::vector<scoring::ExpectationSpec> specs = ExpectationsOf(scenario_);
  for (std::size_t k = 0; k < specs.size(); ++k) {
    std::optional<double> value;
    std::unique_ptr<Scope>& scope = windows_[k].scope;
    if (scope != nullptr && scope->frames > 0) {
      nlohmann::json window = ScoresOf(scope.get());
      window["frames"] = scope->frames;
      value = LookUpScoped(window, specs[k]);
    }
    scope.reset();
    values.push_back(value);
  }
  return values;
}

std::vector<scoring::Measured> ScorerSink::Measure(
    const nlohmann::json& metrics, const std::vector<std::optional<double>>& windows) const {
  std::vector<scoring::Measured> measured;
  const std::vector<scoring::ExpectationSpec> specs = ExpectationsOf(scenario_);
  for (std::size_t k = 0; k < specs.size(); ++k) {
    measured.push_back(
        scoring::Summarise({specs[k].during_s ? windows[k] : LookUpScoped(metrics, specs[k])}));
  }
  return measured;
}

// The layout of metrics.json (docs/metrics.md defines every key).
nlohmann::json ScorerSink::MetricsJson(const scoring::RunScores& run, const Timing& timing) const {
  const scenes::Scenario& s = scenario_;
  const std::int64_t frames = frames_;
  const double dt_s = 1.0 / s.frame_rate_hz;
  nlohmann::json metrics;
  metrics["scenario"] = s.name;
  metrics["file"] = s.path;
  metrics["seed"] = s.seed;
  metrics["mode"] = s.mode;
  metrics["tracker"] = io::ToJson(params_);
  metrics["frames"] = frames;
  metrics["duration_s"] = static_cast<double>(frames) * dt_s;
  metrics.update(nlohmann::json(run));
  metrics["timing"] = {{"sim_ms_per_frame", timing.source_ms.UpperMedian()},
                       {"tracker_ms_per_frame", timing.tracker_ms.UpperMedian()},
                       {"wall_s", timing.wall_s},
                       {"realtime_factor", timing.wall_s > 0 ? frames * dt_s / timing.wall_s : 0.0},
                       {"paced", timing.paced},
                       {"late_frames", timing.late_frames}};
  return metrics;
}

void ScorerSink::WriteReport(const scoring::RunScores& run, const nlohmann::json& metrics,
                             const std::vector<scoring::Expectation>& checked, bool pass) {
  const scenes::Scenario& s = scenario_;
  scoring::ReportInput report;
  report.title = s.name;
  report.summary = {
      {"file", s.path},
      {"seed", std::to_string(s.seed)},
      {"mode", s.mode},
      {"tracker profile", ToString(params_.profile)},
      {"frames", std::to_string(frames_)},
      {"result", scoring::VerdictOf(checked).text},
      {"realtime factor", scoring::FormatFixed(metrics["timing"]["realtime_factor"], 2)}};
  if (!s.description.empty()) {
    report.summary.insert(report.summary.begin() + 1, {"about", s.description});
  }
  (void)pass;
  report.headline = HeadlineOf(metrics);
  report.expectations = checked;
  report.tables = {
      scoring::TrackingSummaryTable("Tracking (head boxes, IoU 0.5)", run.tracking),
      scoring::TrackingPerPersonTable("Tracking per person", run.tracking),
      scoring::TrackingSummaryTable("Tracking (head centres, 300 mm)", run.tracking_3d),
      scoring::InterestSummaryTable("Interest", run.interest),
      scoring::InterestPerPersonTable("Interest per person", run.interest),
      scoring::IntentIntervalTable("Intent intervals", run.interest),
      scoring::CentringSummaryTable("Pan/tilt centring", run.centring)};
  for (const scenes::PersonSpec& p : s.people) {
    report.persons.push_back({p.id, "person " + std::to_string(p.id)});
  }
  report.sample_spill = samples_;
  for (std::size_t k = 0; k < key_frames_.size(); ++k)
    key_frames_[k].png = EncodePng(key_frame_views_[k]);
  key_frame_views_.clear();
  report.key_frames = std::move(key_frames_);
  report.plan_view_png = options_.plan_view_png;
  scoring::WriteHtmlReport(report, fs::path(options_.out_dir) / "report.html");
}

RunResult ScorerSink::Finish(const Timing& timing) {
  if (video_.isOpened()) video_.release();
  const fs::path out(options_.out_dir);
  if (!scoring_error_.empty()) throw std::invalid_argument(scoring_error_);
  const std::vector<std::optional<double>> windows = MeasureWindows();
  const scoring::RunScores run = ScoresOf(run_.get());
  nlohmann::json metrics = MetricsJson(run, timing);
  RunResult result;
  result.frames = frames();
  const std::vector<scoring::Expectation> checked = scoring::CheckExpectations(
      ExpectationsOf(scenario_), Measure(metrics, windows), &metrics, &result.expectations_failed);
  result.expectations_hold = result.expectations_failed == 0;
  WriteJsonFile((out / "metrics.json").string(), metrics);
  gt_mot_.Close();
  tracker_mot_.Close();
  timeline_.close();
  CheckTimeline();
  if (!timeline_error_.empty()) throw std::runtime_error(timeline_error_);
  WriteReport(run, metrics, checked, result.expectations_hold);
  result.metrics = std::move(metrics);
  result.samples = samples_;
  return result;
}

namespace {

struct Figure {
  const char* group;
  const char* label;
  const char* path;
  int decimals;
  const char* meaning;
};

// The headline's figures, in the order shown: the 3D and interest groups first.
constexpr Figure kHeadline[] = {
    {"3D head centres (300 mm)", "IDF1", "tracking_3d.identity.idf1", 3,
     "share of true head positions carried by the one tracker id matched to each person"},
    {"3D head centres (300 mm)", "MOTA", "tracking_3d.clear.mota", 3,
     "1 - (misses + false heads + id switches) / true heads; head centre within 300 mm"},
    {"3D head centres (300 mm)", "HOTA", "tracking_3d.hota.hota", 3,
     "detection and association accuracy together, over distance thresholds"},
    {"interest", "F1", "interest.f1", 3,
     "frames the tracker attends the person who intends to interact, against the script"},
    {"interest", "precision", "interest.precision", 3,
     "of the frames with attention, the share on a person who intends"},
    {"interest", "median onset latency (s)", "interest.median_latency_s", 2,
     "intent onset to the first frame attending that person"},
    {"pan/tilt", "centred while followed", "centring.followed_centred_fraction", 3,
     "frames the followed face is inside the centre band"},
    {"pan/tilt", "pan lag, median (deg)", "following.pan_lag_median_deg", 1,
     "measured pan behind the followed head's bearing"},
    {"2D head boxes (IoU 0.5)", "MOTA", "tracking.clear.mota", 3,
     "the reported head box against the true head box (the seed profile reports its face "
     "box, which rarely reaches IoU 0.5 with the whole head; heed reports the head's box)"},
    {"2D head boxes (IoU 0.5)", "IDF1", "tracking.identity.idf1", 3,
     "the same boxes, identity-matched"},
};

}  // namespace

std::vector<scoring::HeadlineFigure> HeadlineOf(const nlohmann::json& metrics,
                                                const nlohmann::json* over_seeds) {
  std::vector<scoring::HeadlineFigure> out;
  for (const Figure& f : kHeadline) {
    const std::optional<double> v = scoring::MetricAt(metrics, f.path);
    std::string text = v ? scoring::FormatFixed(*v, f.decimals) : "n/a";
    if (over_seeds != nullptr && over_seeds->contains(f.path)) {
      const nlohmann::json& o = (*over_seeds)[f.path];
      if (o["min"].is_number()) {
        text += " (" + scoring::FormatFixed(o["min"].get<double>(), f.decimals) + " to " +
                scoring::FormatFixed(o["max"].get<double>(), f.decimals) + ", " +
                std::to_string(o["present"].get<int>()) + " of " +
                std::to_string(o["runs"].get<int>()) + " seeds)";
      }
    }
    out.push_back({f.group, f.label, text, f.meaning});
  }
  return out;
}

namespace {

// Each expectation over the seeds: the median of the seeds that measured it, with the count.
std::vector<scoring::Measured> MeasureOverSeeds(const scenes::Scenario& s,
                                                const std::vector<SeedRun>& seed_runs) {
  std::vector<scoring::Measured> measured;
  for (std::size_t i = 0; i < s.expectations.size(); ++i) {
    std::vector<std::optional<double>> values;
    for (const SeedRun& r : seed_runs) {
      const nlohmann::json& list = r.result.metrics["expectations"];
      values.push_back(i < list.size() ? scoring::MetricAt(list[i], "value") : std::nullopt);
    }
    measured.push_back(scoring::Summarise(values));
  }
  return measured;
}

// The spread table: each headline and expectation metric's min, median and max over the seeds,
// and each seed's value (columns: one per seed, so the table stays narrow).
scoring::ReportTable SpreadTable(const std::vector<SeedRun>& seed_runs,
                                 const nlohmann::json& spread,
                                 const std::vector<scoring::Expectation>& checked,
                                 const std::vector<scoring::Measured>& measured) {
  scoring::ReportTable t;
  t.title = "Spread over seeds";
  t.note = "min, median and max over the seeds that produced the value; then each seed's";
  t.header = {"metric", "min", "median", "max", "seeds"};
  for (const SeedRun& r : seed_runs) t.header.push_back("seed " + std::to_string(r.seed));
  const auto fmt = [](const std::optional<double>& v) {
    return v ? scoring::FormatFixed(*v, 3) : std::string("n/a");
  };
  const auto add = [&](const std::string& name, const scoring::Measured& m,
                       const std::vector<std::optional<double>>& per_seed) {
    std::vector<std::string> row = {name, fmt(m.min), fmt(m.median), fmt(m.max),
                                    std::to_string(m.present) + "/" + std::to_string(m.runs)};
    for (const std::optional<double>& v : per_seed) row.push_back(fmt(v));
    t.rows.push_back(row);
  };
  for (const Figure& f : kHeadline) {
    if (!spread.contains(f.path)) continue;
    std::vector<std::optional<double>> per_seed;
    for (const SeedRun& r : seed_runs)
      per_seed.push_back(scoring::MetricAt(r.result.metrics, f.path));
    add(f.path, scoring::Summarise(per_seed), per_seed);
  }
  for (std::size_t i = 0; i < checked.size(); ++i) {
    std::vector<std::optional<double>> per_seed;
    for (const SeedRun& r : seed_runs) {
      const nlohmann::json& list = r.result.metrics["expectations"];
      per_seed.push_back(i < list.size() ? scoring::MetricAt(list[i], "value") : std::nullopt);
    }
    const std::string scope = checked[i].scope.empty() ? "" : " (" + checked[i].scope + ")";
    add("expect: " + checked[i].metric + scope, measured[i], per_seed);
  }
  return t;
}

}  // namespace

RunResult WriteOverSeeds(const scenes::Scenario& s, const std::vector<SeedRun>& seed_runs,
                         const std::string& out_dir,
                         const std::vector<std::uint8_t>& plan_view_png) {
  if (seed_runs.empty()) throw std::invalid_argument("WriteOverSeeds: no runs");
  const fs::path out(out_dir);
  std::vector<nlohmann::json> runs;
  RunResult result;
  scoring::ReportTable table;
  table.title = "Seeds";
  table.note = "each seed's own report has its key frames and tables";
  table.header = {"seed", "its expectations", "frames", "report"};
  table.link_column = 3;
  for (const SeedRun& r : seed_runs) {
    runs.push_back(r.result.metrics);
    runs.back().erase("expectations");
    runs.back().erase("tracker");
    result.frames += r.result.frames;
    result.stopped = result.stopped || r.result.stopped;
    table.rows.push_back({std::to_string(r.seed), r.result.expectations_hold ? "hold" : "fail",
                          std::to_string(r.result.frames), r.name + "/report.html"});
  }

  nlohmann::json metrics = scoring::MedianOfRuns(runs);
  metrics.erase("seed");
  metrics["tracker"] = seed_runs.front().result.metrics.value("tracker", nlohmann::json());
  metrics["seeds"] = nlohmann::json::array();
  for (const SeedRun& r : seed_runs) metrics["seeds"].push_back(r.seed);
  metrics["aggregate"] = "median over seeds";
  metrics["over_seeds"] = scoring::SpreadOfRuns(runs);
  metrics["per_seed"] = runs;
  const std::vector<scoring::Measured> measured = MeasureOverSeeds(s, seed_runs);
  const std::vector<scoring::Expectation> checked = scoring::CheckExpectations(
      ExpectationsOf(s), measured, &metrics, &result.expectations_failed);
  result.expectations_hold = result.expectations_failed == 0;
  WriteJsonFile((out / "metrics.json").string(), metrics);

  scoring::ReportInput report;
  report.title = s.name + " (median over " + std::to_string(runs.size()) + " seeds)";
  report.summary = {{"file", s.path},
                    {"mode", s.mode},
                    {"result", scoring::VerdictOf(checked).text},
                    {"expectations", "checked on the median over the seeds of each value"}};
  report.headline = HeadlineOf(metrics, &metrics["over_seeds"]);
  report.expectations = checked;
  for (const scenes::PersonSpec& p : s.people) {
    report.persons.push_back({p.id, "person " + std::to_string(p.id)});
  }
  for (const SeedRun& r : seed_runs) {
    report.run_plots.push_back(
        {"seed " + std::to_string(r.seed), r.name + "/report.html", {}, r.result.samples});
  }
  report.tables = {SpreadTable(seed_runs, metrics["over_seeds"], checked, measured), table};
  report.plan_view_png = plan_view_png;
  scoring::WriteHtmlReport(report, out / "report.html");
  result.metrics = std::move(metrics);
  return result;
}

}  // namespace heed::loop
