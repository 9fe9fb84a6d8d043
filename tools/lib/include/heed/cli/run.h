#pragma once
// `heed run`: one scenario closed-loop in the simulator, scored against ground truth.
//
// The loop, at a fixed time step dt = 1 / frame_rate_hz (design.md "One loop"):
//   t = i dt: people, distractors and lights are set from the scenario for time t
//   -> pan/tilt dynamics advance to t -> the simulated stereo head renders at the pan/tilt's
//   true pose -> the tracker steps -> its pan/tilt command goes to the simulated unit.
// Ground truth goes to scoring beside the tracker's outputs, never into the tracker.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace heed::cli {

struct RunOptions {
  std::string scenario_path;
  std::string out_dir;                ///< created; outputs listed in README.md
  std::optional<std::uint64_t> seed;  ///< overrides the scenario's seed
  std::optional<std::string> mode;    ///< overrides the perception mode
  bool video = false;                 ///< also write run.mp4 with the tracker's state drawn
  int key_frames = 8;                 ///< annotated frames in the report
  /// Called after each frame with (frames done, frames in all).
  std::function<void(std::int64_t, std::int64_t)> progress;
};

struct RunResult {
  bool expectations_hold = false;
  int expectations_failed = 0;
  std::int64_t frames = 0;
  nlohmann::json metrics;  ///< what metrics.json holds
};

/// Runs the scenario and writes its outputs. Throws std::invalid_argument for a bad scenario
/// or option (naming the file, line and key) and std::runtime_error for a file that cannot be
/// written or a renderer that cannot start.
RunResult RunScenario(const RunOptions& options);

/// Looks up a dotted path ("interest.f1", "tracking.clear.mota") in a JSON object; empty when
/// absent or not a number.
std::optional<double> MetricAt(const nlohmann::json& metrics, const std::string& dotted_path);

}  // namespace heed::cli
