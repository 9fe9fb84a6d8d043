#pragma once
// `heed run`: one scenario closed-loop in the simulator, scored against ground truth.
//
// The loop, at a fixed time step dt = 1 / frame_rate_hz (design.md "One loop"):
//   t = i dt: people, distractors and lights are set from the scenario for time t
//   -> pan/tilt dynamics advance to t -> the simulated stereo head renders at the pan/tilt's
//   true pose -> the tracker steps -> its pan/tilt command goes to the simulated unit.
// Ground truth goes to scoring beside the tracker's outputs, never into the tracker.
//
// Hardware in the loop: with `pantilt` set, a real pan/tilt unit replaces the simulated one. The
// simulated head is rendered at the angles the unit reports, its commands go to the unit, and the
// loop keeps real time (frame i starts at i dt on `clock_s`), since a real unit moves in real
// time. The unit is stopped and released however the run ends.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "heed/tracker/frame.h"
#include "heed/tracker/output.h"
#include "heed/tracker/ports.h"
#include "heed/tracker/tracker.h"

namespace heed::cli {

struct RunOptions {
  std::string scenario_path;
  std::string out_dir;                ///< created; outputs listed in README.md
  std::optional<std::uint64_t> seed;  ///< overrides the scenario's seed
  std::optional<std::string> mode;    ///< overrides the perception mode
  /// `--tracker seed|heed`: the profile, instead of the scenario's `tracker: {profile: ...}`
  /// (its other `tracker:` overrides still apply).
  std::optional<TrackerProfile> tracker_profile;
  bool video = false;  ///< also write run.mp4 with the tracker's state drawn
  int key_frames = 8;  ///< annotated frames in the report
  /// Called after each frame with (frames done, frames in all).
  std::function<void(std::int64_t, std::int64_t)> progress;

  /// Hardware in the loop: a real pan/tilt unit instead of the simulated one (see above).
  std::shared_ptr<PanTiltUnit> pantilt;
  /// Real-time pacing (used only with `pantilt`): a monotonic clock in seconds and a sleep.
  /// Injected, so tests run without waiting.
  std::function<double()> clock_s;
  std::function<void(double)> sleep_s;
  /// Also record the session, with ground truth and the scenario, into this folder (io/README.md);
  /// `heed replay` scores it exactly as this run is scored.
  std::string record_dir;
  /// Set from another thread or a signal handler (Ctrl-C): the run ends after the current frame
  /// and scores the frames run so far.
  const std::atomic<bool>* stop = nullptr;
  /// Called after each frame with what the tracker saw and decided (the live view).
  std::function<void(const StereoFrame&, const TrackerOutput&, const TrackerDebugImages&)> on_frame;
};

struct RunResult {
  bool expectations_hold = false;
  int expectations_failed = 0;
  std::int64_t frames = 0;
  bool stopped = false;    ///< `stop` ended the run early
  nlohmann::json metrics;  ///< what metrics.json holds
};

/// Runs the scenario and writes its outputs. Throws std::invalid_argument for a bad scenario
/// or option (naming the file, line and key) and std::runtime_error for a file that cannot be
/// written or a renderer that cannot start.
RunResult RunScenario(const RunOptions& options);

/// The scenario over its `seeds:` (scenes/README.md): one RunScenario per seed into
/// OUT/seed_N/ (and RECORD/seed_N/), then OUT/metrics.json with the median of every metric over
/// the runs, the expectations checked on those medians, and OUT/report.html with a row per
/// seed. A scenario without `seeds:`, or options.seed given, is one RunScenario into OUT.
RunResult RunScenarioOverSeeds(const RunOptions& options);

/// Looks up a dotted path ("interest.f1", "tracking.clear.mota") in a JSON object; empty when
/// absent or not a number.
std::optional<double> MetricAt(const nlohmann::json& metrics, const std::string& dotted_path);

}  // namespace heed::cli
