#pragma once
// `heed run`: one scenario closed-loop in the simulator, scored against ground truth. A
// composition of the one loop (heed/loop/loop.h): the scenario as a camera port
// (heed/sim/scenario_world.h), its simulated pan/tilt (or a real unit), and the outputs,
// recorder, scorer, view and progress sinks.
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

#include "heed/loop/loop.h"
#include "heed/loop/scorer.h"
#include "heed/tracker/ports.h"

namespace heed::app {

using loop::RunResult;

struct RunOptions {
  std::string scenario_path;
  std::string out_dir;                ///< created; outputs listed in README.md
  std::optional<std::uint64_t> seed;  ///< overrides the scenario's seed
  std::optional<std::string> mode;    ///< overrides the perception mode
  /// `--tracker seed|heed`: the profile, instead of the scenario's `tracker: {profile: ...}`
  /// (its other `tracker:` overrides still apply).
  std::optional<TrackerProfile> tracker_profile;
  bool video = false;  ///< also write run.mp4 with the tracker's state drawn
  int key_frames = 8;  ///< annotated frames in the report, evenly spaced; as many at events
  /// 1 or 2 (`heed run --threads`, default 2 there): with 2 the simulator renders the right
  /// view beside the left one and computes each frame's ground truth beside the tracker's step
  /// (sim::StereoHeadConfig.threads); the outputs are the same bytes.
  int render_threads = 1;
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
  /// Also write the run as an MCAP file for Foxglove (mcap/README.md); with several seeds, one
  /// file per seed (McapPathForSeed).
  std::string mcap_path;
  /// Set from another thread or a signal handler (Ctrl-C): the run ends after the current frame
  /// and scores the frames run so far.
  const std::atomic<bool>* stop = nullptr;
  /// Called after each frame with what the tracker saw and decided (the live view).
  std::function<void(const loop::FrameEvent&)> on_frame;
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

}  // namespace heed::app
