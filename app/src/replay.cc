#include "heed/app/replay.h"
#include "heed/app/scenario_check.h"

#include "heed/app/mcap_output.h"
#include "heed/app/outputs.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "heed/io/frame_truth.h"
#include "heed/io/json.h"
#include "heed/io/session.h"
#include "heed/loop/scorer.h"
#include "heed/scenes/scenario.h"
#include "heed/scoring/policy.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/params_fields.h"
#include "heed/tracker/tracker.h"

namespace heed::app {

namespace fs = std::filesystem;

namespace {

// `heed run --record` of a scenario with several seeds writes one session per seed.
void RejectSessionOfSeeds(const std::string& session_dir) {
  const fs::path dir(session_dir);
  if (fs::exists(dir / "session.json") || !fs::is_directory(dir)) return;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("seed_", 0) == 0 &&
        fs::exists(entry.path() / "session.json")) {
      throw std::invalid_argument(session_dir +
                                  ": holds one session per seed; replay one of them, e.g. " +
                                  entry.path().string());
    }
  }
}

loop::CallbackSink ProgressSink(const std::function<void(std::int64_t, std::int64_t)>& progress,
                                std::int64_t total) {
  return loop::CallbackSink([progress, total](const loop::FrameEvent& e) {
    if (progress) progress(e.index + 1, total);
  });
}

}  // namespace

RunRecord ReadRunRecord(const std::string& run_json) {
  const nlohmann::json j = io::ReadJsonFile(run_json);
  const std::string& where = run_json;
  RunRecord record;
  scenes::Scenario& s = record.scenario;
  s = scenes::ParseScenario(io::Require<std::string>(j, "scenario_yaml", where),
                            io::Require<std::string>(j, "scenario_path", where));
  if (!j.contains("seed") || !j["seed"].is_number_unsigned()) {
    throw std::invalid_argument(where + ".seed: expected an unsigned integer");
  }
  s.seed = j["seed"].get<std::uint64_t>();
  s.mode = io::Require<std::string>(j, "mode", where);
  if (j.contains("tracker_profile")) {
    record.tracker_profile = j["tracker_profile"].is_string()
                                 ? ParseTrackerProfile(j["tracker_profile"].get<std::string>())
                                 : std::nullopt;
    if (!record.tracker_profile) {
      throw std::invalid_argument(where + ".tracker_profile: expected \"seed\" or \"heed\", got " +
                                  io::Show(j["tracker_profile"]));
    }
  }
  return record;
}

TrackResult RunTrack(StereoCamera& source, const TrackOptions& o) {
  const TrackerParams& params = o.params;
  const RigGeometry& rig = o.rig;
  Tracker tracker(params, rig);
  tracker.SetWholeFrameDepth(o.on_frame || !o.mcap_path.empty());  // the view, MCAP: all of D
  loop::Config config;
  config.stop = o.stop;
  config.timing_spill_stem = (fs::path(o.out_dir) / ".timing").string();
  loop::Loop track(source, nullptr, tracker, config);
  loop::OutputsSink outputs((fs::path(o.out_dir) / "outputs.jsonl").string(), params);
  loop::TracksSink tracks((fs::path(o.out_dir) / "tracks.txt").string(), params);
  // A session without a scenario: the rig on the world's origin (mcap::RunInfo).
  const std::unique_ptr<mcap::McapSink> mcap =
      MaybeMcapSink(o.mcap_path, source.Model(), rig, heed::X_WP(0.0, 0.0, rig.base_height_mm, 0.0),
                    params, {{"source", source.Describe()}});
  loop::CallbackSink view(o.on_frame);
  loop::CallbackSink progress_sink = ProgressSink(o.progress, o.total_frames);
  for (loop::Sink* sink :
       std::initializer_list<loop::Sink*>{&outputs, &tracks, mcap.get(), &view, &progress_sink}) {
    if (sink) track.AddSink(sink);
  }
  const loop::Result ran = track.Run();
  return {tracks.Summary(), ran.timing.tracker_ms.UpperMedian()};
}

ReplayResult ReplaySession(const ReplayOptions& options) {
  RejectSessionOfSeeds(options.session_dir);
  io::SessionReader reader(options.session_dir);
  for (const std::string& w : reader.warnings())
    std::fprintf(stderr, "heed: warning: %s\n", w.c_str());
  const auto total = static_cast<std::int64_t>(reader.frame_count());
  ReplayResult result;
  const fs::path run_json = fs::path(options.session_dir) / "run.json";
  if (!fs::exists(run_json)) {
    TrackOptions track;
    track.total_frames = total;
    track.params =
        TrackerParams::ForProfile(options.tracker_profile.value_or(TrackerProfile::kHeed));
    track.rig = reader.info().rig;
    track.out_dir = options.out_dir;
    track.progress = options.progress;
    track.on_frame = options.on_frame;
    track.stop = options.stop;
    track.mcap_path = options.mcap_path;
    result.track = RunTrack(reader, track);
    return result;
  }
  const RunRecord record = ReadRunRecord(run_json.string());
  RemoveStaleOutputs(options.out_dir, true, options.video, {}, false);
  const scenes::Scenario& s = record.scenario;
  // The profile: --tracker, else the one the run used (run.json), else the scenario's.
  const TrackerParams params = MakeTrackerParams(
      s.tracker_params, options.tracker_profile ? options.tracker_profile : record.tracker_profile);
  const Eigen::Isometry3d X_WP = heed::X_WP(s.rig.position_W_mm.x(), s.rig.position_W_mm.y(),
                                            reader.info().rig.base_height_mm, s.rig.yaw_rad);
  Tracker tracker(params, reader.info().rig);
  tracker.SetWholeFrameDepth(options.on_frame ||
                             !options.mcap_path.empty());  // the view and MCAP show all of D
  loop::Config config;
  config.stop = options.stop;
  config.timing_spill_stem = (fs::path(options.out_dir) / ".timing").string();
  const std::string gt_file = (fs::path(options.session_dir) / "ground_truth.jsonl").string();
  config.truth = [&reader, &gt_file](std::int64_t i) {
    const nlohmann::json* gt = reader.LastGroundTruth();
    if (gt == nullptr) throw std::invalid_argument(gt_file + ": missing (run.json needs it)");
    return io::FrameTruthFromJson(*gt, gt_file + ":" + std::to_string(i + 1));
  };
  loop::Loop replay(reader, nullptr, tracker, config);
  loop::OutputsSink outputs((fs::path(options.out_dir) / "outputs.jsonl").string(), params);
  loop::ScorerSink scorer(s, params, X_WP,
                          {options.out_dir, total, options.key_frames, options.video,
                           PlanViewPng(s), options.key_frames});
  const std::unique_ptr<mcap::McapSink> mcap =
      MaybeMcapSink(options.mcap_path, reader.Model(), reader.info().rig, X_WP, params,
                    {{"source", reader.info().source},
                     {"session", options.session_dir},
                     {"scenario_path", s.path},
                     {"seed", std::to_string(s.seed)},
                     {"mode", s.mode},
                     {"tracker_profile", ToString(params.profile)}});
  loop::CallbackSink view(options.on_frame);
  loop::CallbackSink progress = ProgressSink(options.progress, total);
  for (loop::Sink* sink :
       std::initializer_list<loop::Sink*>{&outputs, &scorer, mcap.get(), &view, &progress}) {
    if (sink) replay.AddSink(sink);
  }
  const loop::Result ran = replay.Run();
  result.scored = true;
  result.run = scorer.Finish(ran.timing);
  result.run.stopped = ran.reason == loop::EndReason::kStopped;
  return result;
}

}  // namespace heed::app
