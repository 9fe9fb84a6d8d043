#include "heed/cli/replay.h"
#include "heed/tracker/params_fields.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "heed/cli/run_scoring.h"
#include "heed/io/json.h"
#include "heed/io/session.h"
#include "heed/scenes/scenario.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/tracker.h"

namespace heed::cli {

namespace fs = std::filesystem;

namespace {

// The scenario the run used, from the session's run.json (with the run's seed and mode).
scenes::Scenario ScenarioOf(const fs::path& run_json) {
  std::ifstream in(run_json);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(run_json.string() + ": not JSON: " + e.what());
  }
  const std::string where = run_json.string();
  scenes::Scenario s = scenes::ParseScenario(io::Require<std::string>(j, "scenario_yaml", where),
                                             io::Require<std::string>(j, "scenario_path", where));
  if (!j.contains("seed") || !j["seed"].is_number_unsigned()) {
    throw std::invalid_argument(where + ".seed: expected an unsigned integer");
  }
  s.seed = j["seed"].get<std::uint64_t>();
  s.mode = io::Require<std::string>(j, "mode", where);
  return s;
}

}  // namespace

ReplayResult ReplaySession(const ReplayOptions& options) {
  const fs::path dir(options.session_dir);
  if (!fs::exists(dir / "session.json") && fs::is_directory(dir)) {
    // `heed run --record` of a scenario with several seeds writes one session per seed.
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().filename().string().rfind("seed_", 0) == 0 &&
          fs::exists(entry.path() / "session.json")) {
        throw std::invalid_argument(options.session_dir +
                                    ": holds one session per seed; replay one of them, e.g. " +
                                    entry.path().string());
      }
    }
  }
  io::SessionReader reader(options.session_dir);
  const auto total = static_cast<std::int64_t>(reader.frame_count());
  ReplayResult result;
  const fs::path run_json = fs::path(options.session_dir) / "run.json";
  if (!fs::exists(run_json)) {
    result.track =
        RunTrack(reader, total,
                 TrackerParams::ForProfile(options.tracker_profile.value_or(TrackerProfile::kHeed)),
                 reader.info().rig, options.out_dir, options.progress, options.on_frame);
    return result;
  }
  const scenes::Scenario s = ScenarioOf(run_json);
  const TrackerParams params = MakeTrackerParams(s.tracker_params, options.tracker_profile);
  const Eigen::Isometry3d X_WP = heed::X_WP(s.rig.position_W_mm.x(), s.rig.position_W_mm.y(),
                                            reader.info().rig.base_height_mm, s.rig.yaw_rad);
  ScorerOptions scorer_options;
  scorer_options.out_dir = options.out_dir;
  scorer_options.frames_total = total;
  scorer_options.key_frames = options.key_frames;
  scorer_options.video = options.video;
  RunScorer scorer(s, params, X_WP, scorer_options);
  Tracker tracker(params, reader.info().rig);

  RunTiming timing;
  const auto wall_start = std::chrono::steady_clock::now();
  const std::string gt_file = (fs::path(options.session_dir) / "ground_truth.jsonl").string();
  StereoFrame frame;
  bool stopped = false;
  for (std::int64_t i = 0;; ++i) {
    if (options.stop != nullptr && options.stop->load()) {
      stopped = true;
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!reader.Grab(&frame)) break;
    const nlohmann::json* gt = reader.LastGroundTruth();
    if (gt == nullptr) throw std::invalid_argument(gt_file + ": missing (run.json needs it)");
    const FrameTruth truth = FrameTruthFromJson(*gt, gt_file + ":" + std::to_string(i + 1));
    const auto t1 = std::chrono::steady_clock::now();
    const TrackerOutput output = tracker.Step(frame);
    const auto t2 = std::chrono::steady_clock::now();
    timing.source_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    timing.tracker_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    scorer.Add(frame.left_bgr, output, truth);
    if (options.on_frame) options.on_frame(frame, output, tracker.LastDebugImages());
    if (options.progress) options.progress(i + 1, total);
  }
  timing.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.scored = true;
  result.run = scorer.Finish(timing);
  result.run.stopped = stopped;
  return result;
}

}  // namespace heed::cli
