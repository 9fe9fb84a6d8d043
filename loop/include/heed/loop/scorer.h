#pragma once
// The scorer sink: scores a run against its ground truth, the same code for `heed run` and
// `heed replay` of a recorded simulator session, so both give the same metrics.
//
// It writes gt.txt, tracks.txt, timeline.jsonl and the video as it goes, and reduces each frame
// into the metrics as it arrives (scoring's streams: CLEAR, identity and HOTA per variant, with
// HOTA's second pass read back from a spill file in the run's folder, and the attention frames),
// for the whole run and, in scopes of their own, for each expectation's time window; at the end
// it writes metrics.json and report.html (composed into the file, never held whole;
// docs/metrics.md defines every key of metrics.json). Nothing is kept per frame: the report's
// samples (its plots, and the multi-seed report's) and the following's lags (their exact
// medians) go to spill files in the run's folder as they arrive (scoring/spill.h), read back at
// the end and removed (README.md, "Measured").
// A scenario played over several seeds is summarised by WriteOverSeeds.

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "heed/loop/loop.h"
#include "heed/scenes/scenario.h"
#include "heed/scoring/interest.h"
#include "heed/scoring/policy.h"
#include "heed/scoring/report.h"
#include "heed/scoring/run_metrics.h"
#include "heed/scoring/sequence.h"
#include "heed/scoring/tracking.h"
#include "heed/tracker/engagement.h"
#include "heed/tracker/params.h"

namespace heed::loop {

/// What a scored run (or a scenario over its seeds) came to.
struct RunResult {
  bool expectations_hold = false;
  int expectations_failed = 0;
  std::int64_t frames = 0;
  bool stopped = false;    ///< the stop flag ended the run early
  nlohmann::json metrics;  ///< what metrics.json holds
  /// The timeline, spilled in the run's folder (a multi-seed report plots it); the file goes
  /// with the last copy of the result.
  std::shared_ptr<const scoring::SampleSpill> samples;
};

/// The headline of a report: the figures whose meaning is clear first (3D head centres,
/// interest, pan/tilt), then the 2D head boxes, each labelled with what it measures. With
/// `over_seeds` (SpreadOfRuns) each value also shows its range over the seeds.
std::vector<scoring::HeadlineFigure> HeadlineOf(const nlohmann::json& metrics,
                                                const nlohmann::json* over_seeds = nullptr);

struct ScorerOptions {
  std::string out_dir;
  std::int64_t frames_total = 0;  ///< frames the run will have (places the key frames)
  int key_frames = 8;             ///< evenly spaced
  bool video = false;
  /// The scenario's plan view (PNG bytes, app/scenario_check.h) shown in the report; may be empty.
  std::vector<std::uint8_t> plan_view_png = {};
  /// Also at events (intent onset, attention gained, lost or switched, a person's head lost),
  /// at most this many, at least 0.5 s apart.
  int event_key_frames = 8;
};

/// The scenario's expectations in scoring's terms ("FILE:LINE" as where).
std::vector<scoring::ExpectationSpec> ExpectationsOf(const scenes::Scenario& scenario);

/// An expectation's value in the sections of a run or a window (run_metrics.h): the metric
/// path in the run, in persons.<person>, or in the interval-th of attention.intervals (of the
/// person, if given). Empty when absent or null.
std::optional<double> LookUpScoped(const nlohmann::json& metrics,
                                   const scoring::ExpectationSpec& spec);

class ScorerSink final : public Sink {
 public:
  /// Creates out_dir. `X_WP` places the pan/tilt base in the world, so tracker heads (in P)
  /// and ground truth (in W) meet in one frame. The scenario must outlive the sink.
  ScorerSink(const scenes::Scenario& scenario, const TrackerParams& params,
             const Eigen::Isometry3d& X_WP, const ScorerOptions& options);

  /// Frame i (from 0, in order); throws std::invalid_argument when the event has no truth.
  void OnFrame(const FrameEvent& event) override;
  void OnEnd(const Result& result) override;
  std::int64_t frames() const { return frames_; }

  /// Scores the frames seen, checks the scenario's expectations and writes every output.
  /// Call after the loop ended; throws std::runtime_error naming a file that cannot be written.
  RunResult Finish(const Timing& timing);

 private:
  // What the scorer takes of a frame (and keeps of the frame before, for its events).
  struct FrameRecord {
    double t_s = 0.0;
    std::optional<int> interested_id, tracked_id;
    TrackReason tracked_reason = TrackReason::kNone;
    std::vector<int> head_ids;
    std::vector<int> engaged_head_ids;  ///< heads at ENGAGED (ROS4HRI)
    std::vector<int> intent_gt_ids;
    std::vector<scoring::FaceCentre> faces;
    std::vector<scoring::Bearing> bearings;  ///< of each counted ground-truth head, from P
    PanTiltState pantilt;
    std::optional<PanTiltCommand> commanded;  ///< the last move commanded, held
    /// The person nearest the interested head (head centres within 300 mm), for key frames.
    std::optional<int> interested_person;
    int pictures = 0, pictures_in_view = 0;  ///< the ground truth's, whole in view
  };
  /// One scope's scoring, the whole run or an expectation's window (during_s): each variant's
  /// tracking metrics and the attention frames, reduced frame by frame.
  struct Scope {
    Scope(const std::string& spill_stem, const scoring::CentringParams& centring,
          std::vector<int> person_ids);
    scoring::TrackingStream box, centre;
    scoring::AttentionStream attention;
    std::int64_t frames = 0;
  };

  /// A MOTChallenge file (gt.txt, tracks.txt) written frame by frame as the run goes, so its
  /// records are never held; a failure is kept and thrown by Close, when the file used to be
  /// written whole, so the outputs before it come out as before.
  struct MotStream {
    std::string path;
    std::ofstream file;
    std::size_t records = 0;
    std::string error;        ///< the first failure; nothing more is written after it
    bool bad_record = false;  ///< error is a record WriteMot rejects (std::invalid_argument)
    void Open(const std::string& file_path);
    void Add(std::int64_t frame_index, const std::vector<scoring::HeadObservation>& heads);
    /// Throws std::runtime_error or std::invalid_argument (as WriteMotFile) on a failure.
    void Close();
  };

  void AddKeyFrameAndVideo(std::int64_t index, const FrameEvent& event, const FrameRecord& now);
  /// What happened at frame `now` against the frame before ("intent onset: person 1; attention
  /// gained: head 3"), "" when nothing did.
  std::string EventsAt(const FrameRecord& now) const;
  /// Frame `r` (with its counted heads) into a scope; returns the frame's attention data.
  static scoring::AttentionFrame AddToScope(Scope* scope, const FrameRecord& r,
                                            const std::vector<scoring::HeadObservation>& gt,
                                            const std::vector<scoring::HeadObservation>& tracker);
  /// The scope's metrics (once, after the last frame).
  static scoring::RunScores ScoresOf(Scope* scope);
  /// Notes the timeline's first failure to write (timeline_error_, thrown by Finish).
  void CheckTimeline();
  void AddTimelineLine(const FrameRecord& r, const std::optional<int>& interested_gt_id);
  /// The value of each expectation with a window (during_s) scored on its frames; empty for
  /// the others.
  std::vector<std::optional<double>> MeasureWindows();
  /// Each expectation's value: in its scope, over its window (`windows`: MeasureWindows).
  std::vector<scoring::Measured> Measure(const nlohmann::json& metrics,
                                         const std::vector<std::optional<double>>& windows) const;
  nlohmann::json MetricsJson(const scoring::RunScores& run, const Timing& timing) const;
  void WriteReport(const scoring::RunScores& run, const nlohmann::json& metrics,
                   const std::vector<scoring::Expectation>& checked, bool pass);

  const scenes::Scenario& scenario_;
  TrackerParams params_;
  scoring::ScoringPolicy policy_;
  Eigen::Isometry3d X_WP_;
  ScorerOptions options_;
  std::vector<std::int64_t> key_frame_indices_;
  cv::VideoWriter video_;
  MotStream gt_mot_, tracker_mot_;
  std::string timeline_path_;
  std::ofstream timeline_;
  std::string timeline_error_;
  std::unique_ptr<Scope> run_;
  /// An expectation's window: the frames with from <= t < to (during_s), scored in a scope of
  /// their own.
  struct Window {
    std::unique_ptr<Scope> scope;  ///< null without during_s, and once measured
    std::pair<double, double> during_s;
  };
  std::vector<Window> windows_;  ///< per expectation
  /// The first frame that could not be scored (std::invalid_argument), thrown by Finish.
  std::string scoring_error_;
  std::int64_t frames_ = 0;
  std::optional<FrameRecord> previous_;  ///< the frame before (for EventsAt)
  std::vector<scoring::HeadObservation> previous_tracker_heads_;
  std::shared_ptr<scoring::SampleSpill> samples_;  ///< the report's, spilled as they arrive
  std::vector<scoring::KeyFrame> key_frames_;      // .png filled in WriteReport
  std::vector<cv::Mat> key_frame_views_;           // parallel to key_frames_: the images to encode
  EngagementTracker engagement_;
  std::optional<PanTiltCommand> last_command_;
  int event_frames_ = 0;
  double last_event_t_s_ = -1e300;
};

/// One seed's run of a scenario over several seeds.
struct SeedRun {
  std::uint64_t seed = 0;
  std::string name;  ///< its folder, "seed_N"
  RunResult result;
};

/// OUT/metrics.json with the median of every metric over the runs (the expectations checked on
/// those medians) and OUT/report.html with a row per seed (and the plan view when given). Throws
/// std::invalid_argument for no runs.
RunResult WriteOverSeeds(const scenes::Scenario& scenario, const std::vector<SeedRun>& runs,
                         const std::string& out_dir,
                         const std::vector<std::uint8_t>& plan_view_png = {});

/// Writes `value` as indented JSON, atomically (io/atomic_file.h: a reader never sees half a
/// file); throws std::runtime_error naming the file on failure.
void WriteJsonFile(const std::string& path, const nlohmann::json& value);

}  // namespace heed::loop
