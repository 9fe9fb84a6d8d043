#pragma once
// The scoring half of `heed run`, shared with `heed replay`, so that a replayed simulator session
// is scored by exactly the code that scored the live run.
//
//   FrameTruth   what scoring needs of one frame's ground truth, as plain data; a recorded
//                simulator session carries it as the lines of ground_truth.jsonl (io/README.md).
//   RunScorer    takes each frame's image, tracker output and truth as they come (writing
//                outputs.jsonl and the video as it goes, keeping a few small numbers per frame),
//                then scores the run and writes metrics.json, gt.txt, tracks.txt,
//                timeline.jsonl and report.html.

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "heed/cli/run.h"
#include "heed/scenes/scenario.h"
#include "heed/scoring/interest.h"
#include "heed/scoring/report.h"
#include "heed/scoring/sequence.h"
#include "heed/tracker/frame.h"
#include "heed/tracker/output.h"
#include "heed/tracker/params.h"

namespace heed::cli {

/// One person's ground truth in one frame (the fields scoring reads; sim/ground_truth.h defines
/// them).
struct PersonTruth {
  int id = 0;
  bool intent = false;
  bool in_front = false;
  double visible_fraction = 0.0;
  cv::Rect2d head_box_px;  ///< empty when !in_front
  cv::Rect2d face_box_px;
  Eigen::Vector3d p_WoH_W_mm = Eigen::Vector3d::Zero();
};

struct FrameTruth {
  double t_s = 0.0;
  PanTiltState pantilt_true;  ///< the pan/tilt's true angles (a real unit: its reading)
  std::vector<PersonTruth> people;
};

/// One line of a simulator session's ground_truth.jsonl.
nlohmann::json ToJson(const FrameTruth& truth);
/// `where` names the file and line in errors ("DIR/ground_truth.jsonl:12").
FrameTruth FrameTruthFromJson(const nlohmann::json& j, const std::string& where);

/// Checks the scenario's expectations against `metrics` (MetricAt paths) and stores them, with
/// pass/fail and known failures, in metrics["expectations"] and metrics["pass"]. Returns the
/// checked expectations (for the report) and sets `*failed` to how many failed that count.
std::vector<scoring::Expectation> CheckExpectations(const scenes::Scenario& scenario,
                                                    nlohmann::json* metrics, int* failed);

/// Writes `value` as indented JSON; throws std::runtime_error naming the file on failure.
void WriteJsonFile(const std::string& path, const nlohmann::json& value);

/// The median over runs of every number in their metrics.json objects, key by key (arrays
/// element by element when all runs have the same length); strings, booleans and anything the
/// runs do not share are taken from the first run. Throws std::invalid_argument for no runs.
nlohmann::json MedianOfRuns(const std::vector<nlohmann::json>& runs);

struct RunTiming {
  std::vector<double> source_ms;   ///< per frame: render (run) or reading the session (replay)
  std::vector<double> tracker_ms;  ///< per frame: Tracker::Step
  double wall_s = 0.0;
  int late_frames = 0;  ///< real-time runs: frames that started after their due time
  bool paced = false;   ///< the loop ran in real time (a real pan/tilt in the loop)
};

struct ScorerOptions {
  std::string out_dir;
  std::int64_t frames_total = 0;  ///< frames the run will have (places the key frames)
  int key_frames = 8;
  bool video = false;
};

class RunScorer final {
 public:
  /// Creates out_dir and opens outputs.jsonl. `X_WP` places the pan/tilt base in the world, so
  /// tracker heads (in P) and ground truth (in W) meet in one frame. Throws std::runtime_error
  /// naming a file that cannot be written.
  RunScorer(const scenes::Scenario& scenario, const TrackerParams& params,
            const Eigen::Isometry3d& X_WP, const ScorerOptions& options);
  RunScorer(const RunScorer&) = delete;
  RunScorer& operator=(const RunScorer&) = delete;

  /// Frame i (from 0, in order): the left image the tracker saw, its output and the truth.
  void Add(const cv::Mat& left_bgr, const TrackerOutput& output, const FrameTruth& truth);
  std::int64_t frames() const { return static_cast<std::int64_t>(records_.size()); }

  /// Scores the frames added, checks the scenario's expectations and writes every output.
  RunResult Finish(const RunTiming& timing);

 private:
  // What the run keeps of each frame: a few ids and numbers (memory stays small on long runs).
  struct FrameRecord {
    double t_s = 0.0;
    std::optional<int> interested_id, tracked_id;
    TrackReason tracked_reason = TrackReason::kNone;
    std::vector<int> head_ids;
    std::vector<int> intent_gt_ids;
    std::vector<scoring::FaceCentre> faces;
    PanTiltState pantilt;
  };

  const scenes::Scenario& scenario_;
  TrackerParams params_;
  Eigen::Isometry3d X_WP_;
  ScorerOptions options_;
  std::vector<std::int64_t> key_frame_indices_;
  std::ofstream outputs_;
  cv::VideoWriter video_;
  scoring::HeadSequence gt_seq_, tracker_seq_;
  std::vector<FrameRecord> records_;
  std::vector<scoring::KeyFrame> key_frames_;
};

}  // namespace heed::cli
