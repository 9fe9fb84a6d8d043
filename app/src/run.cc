#include "heed/app/run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "heed/app/live.h"
#include "heed/app/mcap_output.h"
#include "heed/app/outputs.h"
#include "heed/app/scenario_check.h"
#include "heed/loop/sinks.h"
#include "heed/scenes/scenario.h"
#include "heed/sim/scenario_world.h"
#include "heed/tracker/params_fields.h"

namespace heed::app {

namespace fs = std::filesystem;

namespace {

// Brings a real unit to the scenario's initial angles before the clock starts (at most 10 s).
void MoveToStart(double pan_rad, double tilt_rad, const RunOptions& options, PanTiltUnit* unit) {
  unit->MoveTo(pan_rad, tilt_rad);
  const double give_up_s = options.clock_s() + 10.0;
  options.sleep_s(0.05);
  while (unit->Read().moving) {
    if (options.clock_s() > give_up_s) {
      throw std::runtime_error(unit->Describe() +
                               ": still moving 10 s after the move to the start angles");
    }
    options.sleep_s(0.05);
  }
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read");
  return text.str();
}

}  // namespace

RunResult RunScenario(const RunOptions& options) {
  scenes::Scenario s = scenes::LoadScenario(options.scenario_path);
  if (options.seed) s.seed = *options.seed;
  if (options.mode) s.mode = *options.mode;
  const TrackerParams params = MakeTrackerParams(s.tracker_params, options.tracker_profile);
  const bool real_pantilt = options.pantilt != nullptr;
  if (real_pantilt && (!options.clock_s || !options.sleep_s)) {
    throw std::invalid_argument("RunOptions: a real pan/tilt needs clock_s and sleep_s");
  }
  PanTiltGuard guard(options.pantilt);  // calls serialised with the emergency stop
  const fs::path out(options.out_dir);
  RemoveStaleOutputs(options.out_dir, true, options.video, {}, true);
  sim::ScenarioCamera camera(s, out / "characters", guard.shared(), options.render_threads);
  Tracker tracker(params, s.rig.geometry);
  tracker.SetWholeFrameDepth(options.on_frame ||
                             !options.mcap_path.empty());  // the view and MCAP show all of D

  loop::Config config;
  config.max_frames = camera.frames();
  config.timing_spill_stem = (out / ".timing").string();
  config.stop = options.stop;
  config.truth = [&camera](std::int64_t) { return camera.LastTruth(); };
  if (real_pantilt) {
    config.target_period_s = camera.frame_period_s();
    config.clock_s = options.clock_s;
    config.sleep_s = options.sleep_s;
  }
  loop::Loop run(camera, &camera.PanTilt(), tracker, config);
  loop::OutputsSink outputs((out / "outputs.jsonl").string(), params);
  run.AddSink(&outputs);
  std::unique_ptr<loop::RecorderSink> recorder;
  if (!options.record_dir.empty()) {
    recorder = std::make_unique<loop::RecorderSink>(
        options.record_dir, io::SessionInfo{camera.Model(), s.rig.geometry, "sim:" + s.path});
    loop::WriteJsonFile((fs::path(options.record_dir) / "run.json").string(),
                        {{"scenario_path", s.path},
                         {"scenario_yaml", ReadText(options.scenario_path)},
                         {"seed", s.seed},
                         {"mode", s.mode},
                         {"tracker_profile", ToString(params.profile)}});
    run.AddSink(recorder.get());
  }
  loop::ScorerSink scorer(s, params, camera.X_WP(),
                          {options.out_dir, camera.frames(), options.key_frames, options.video,
                           PlanViewPng(s), options.key_frames});
  run.AddSink(&scorer);
  const std::unique_ptr<mcap::McapSink> mcap =
      MaybeMcapSink(options.mcap_path, camera.Model(), s.rig.geometry, camera.X_WP(), params,
                    {{"source", "sim:" + s.path},
                     {"scenario_path", s.path},
                     {"seed", std::to_string(s.seed)},
                     {"mode", s.mode},
                     {"tracker_profile", ToString(params.profile)}});
  if (mcap) run.AddSink(mcap.get());
  loop::CallbackSink view(options.on_frame);
  run.AddSink(&view);
  const std::int64_t frames = camera.frames();
  loop::CallbackSink progress([&](const loop::FrameEvent& e) {
    if (options.progress) options.progress(e.index + 1, frames);
  });
  run.AddSink(&progress);

  if (real_pantilt)
    MoveToStart(s.rig.initial_pan_rad, s.rig.initial_tilt_rad, options, guard.unit());
  const loop::Result ran = run.Run();
  RunResult result = scorer.Finish(ran.timing);
  result.stopped = ran.reason == loop::EndReason::kStopped;
  // A recording that failed (a full disk) did not stop the run: its metrics are written.
  if (recorder && !recorder->error().empty()) {
    throw std::runtime_error(
        recorder->error() + "; the run went on: its outputs and metrics are in " + options.out_dir);
  }
  return result;
}

RunResult RunScenarioOverSeeds(const RunOptions& options) {
  const scenes::Scenario s = scenes::LoadScenario(options.scenario_path);
  if (options.seed || s.seeds.size() <= 1) return RunScenario(options);
  const fs::path out(options.out_dir);
  const auto frames = static_cast<std::int64_t>(std::floor(s.duration_s * s.frame_rate_hz));
  const auto n = static_cast<std::int64_t>(s.seeds.size());
  std::vector<std::string> seed_dirs;
  for (std::uint64_t seed : s.seeds) seed_dirs.push_back("seed_" + std::to_string(seed));
  RemoveStaleOutputs(options.out_dir, false, options.video, seed_dirs, true);
  std::vector<loop::SeedRun> runs;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::string name = "seed_" + std::to_string(s.seeds[k]);
    RunOptions o = options;
    o.seed = s.seeds[k];
    o.out_dir = (out / name).string();
    if (!options.record_dir.empty()) o.record_dir = (fs::path(options.record_dir) / name).string();
    o.mcap_path = McapPathForSeed(options.mcap_path, s.seeds[k]);
    if (options.progress) {
      o.progress = [&options, k, frames, n](std::int64_t done, std::int64_t) {
        options.progress(k * frames + done, n * frames);
      };
    }
    runs.push_back({s.seeds[k], name, RunScenario(o)});
    if (runs.back().result.stopped) break;
  }
  return loop::WriteOverSeeds(s, runs, options.out_dir, PlanViewPng(s));
}

}  // namespace heed::app
