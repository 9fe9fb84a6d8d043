// heed run SCENARIO, heed demo.

#include <filesystem>
#include <stdexcept>

#include "commands.h"

namespace heed::cmd {

void AddRunCommand(CLI::App& app, Commands& commands) {
  struct Args {
    app::RunOptions run;
    std::string seed, mode, camera = "sim", pantilt = "sim", tracker;
    bool quiet = false, view = false, progress = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("run", "Run a scenario closed-loop in the simulator and score it");
  cmd->add_option("SCENARIO", a->run.scenario_path, "Scenario file (scenes/README.md)")->required();
  cmd->add_option("--out", a->run.out_dir, "Output folder (default out/<scenario name>)");
  cmd->add_option("--seed", a->seed, "Override the scenario's seed (an integer in [0, 10^15])");
  cmd->add_option("--mode", a->mode, kPerceptionModes)->check(CLI::IsMember(kModeChoices));
  cmd->add_option("--camera", a->camera, "sim (a scenario is scored on simulated images)")
      ->capture_default_str();
  cmd->add_option("--pantilt", a->pantilt,
                  "sim (the scenario's simulated unit), trackerpod, or ptu46:PORT (hardware in "
                  "the loop)")
      ->capture_default_str();
  cmd->add_option("--record", a->run.record_dir,
                  "Also record the session with ground truth (heed replay scores it)");
  cmd->add_option("--mcap", a->run.mcap_path,
                  "Also write the run as an MCAP file for Foxglove (mcap/README.md); several "
                  "seeds: FILE_seed_N.mcap each");
  a->run.render_threads = 2;
  cmd->add_option("--threads", a->run.render_threads,
                  "Render threads: 2 renders the right view and the ground truth beside the "
                  "left view and the tracker; 1 renders everything in turn (the same outputs)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_flag("--video", a->run.video, "Also write an annotated run.mp4");
  cmd->add_flag("--view", a->view, "Show the live view window (heed-view)");
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->add_flag("--progress", a->progress,
                "A progress line with the time left on stderr even when it is not a terminal");
  AddTrackerOption(cmd, &a->tracker);
  commands.Add(cmd, [a] {
    if (a->camera != "sim") {
      throw std::invalid_argument(
          "--camera " + a->camera +
          ": a scenario is scored on simulated images, so heed run takes --camera sim only; "
          "to drive a simulated pan/tilt from a real camera use `heed live --camera " +
          a->camera + " --pantilt sim`");
    }
    if (!a->seed.empty()) a->run.seed = SeedOption(a->seed, "--seed");
    if (!a->mode.empty()) a->run.mode = a->mode;
    a->run.tracker_profile = TrackerProfileOption(a->tracker);
    if (a->run.out_dir.empty()) {
      a->run.out_dir = "out/" + std::filesystem::path(a->run.scenario_path).stem().string();
    }
    return RunScenarioCommand(a->run, a->quiet, a->pantilt, a->view, a->progress);
  });
}

void AddDemoCommand(CLI::App& app, Commands& commands) {
  auto out = std::make_shared<std::string>("out/demo");
  auto* cmd = app.add_subcommand("demo", "Run the default scenario (scenes/default.yaml, seed 1)");
  cmd->add_option("--out", *out, "Output folder")->capture_default_str();
  commands.Add(cmd, [out] {
    app::RunOptions options;
    options.scenario_path = std::string(HEED_SOURCE_DIR) + "/scenes/default.yaml";
    options.out_dir = *out;
    options.seed = 1;  // one run, so its report has the timeline and the key frames
    return RunScenarioCommand(options, false, "sim", false);
  });
}

}  // namespace heed::cmd
