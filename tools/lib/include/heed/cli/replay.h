#pragma once
// `heed replay`: a recorded session through the identical tracker, open loop (the recorded
// pan/tilt states are used as they are).
//
// A session that `heed run --record` wrote from the simulator carries its scenario (run.json)
// and ground truth (ground_truth.jsonl): it is scored by the same code as the run, into the same
// files (metrics.json, gt.txt, tracks.txt, outputs.jsonl, timeline.jsonl, report.html), and the
// tracker outputs and metrics equal the run's (timing aside). Any other session (a real camera,
// `heed make-sequence`) gives outputs.jsonl and tracks.txt, as `heed track` does.

#include <cstdint>
#include <functional>
#include <string>

#include "heed/cli/run.h"
#include "heed/cli/track.h"

namespace heed::cli {

struct ReplayOptions {
  std::string session_dir;
  std::string out_dir;
  bool video = false;  ///< scored sessions: also write run.mp4
  /// `--tracker seed|heed`, as heed run's (unscored sessions: this profile, default heed).
  std::optional<TrackerProfile> tracker_profile;
  int key_frames = 8;
  std::function<void(std::int64_t, std::int64_t)> progress;
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const StereoFrame&, const TrackerOutput&, const TrackerDebugImages&)> on_frame;
};

struct ReplayResult {
  bool scored = false;  ///< the session carried a scenario and ground truth
  RunResult run;        ///< when scored
  TrackSummary track;   ///< when not scored
};

/// Throws std::invalid_argument or std::runtime_error naming the session file and line that is
/// missing or malformed (io/README.md), before the tracker runs.
ReplayResult ReplaySession(const ReplayOptions& options);

}  // namespace heed::cli
