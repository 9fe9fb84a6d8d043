// heed replay SESSION (alias: track): the tracker over a recorded session.

#include <cstdio>

#include "commands.h"
#include "heed/cli/progress.h"
#include "heed/cli/replay.h"

namespace heed::cmd {

namespace {

int Replay(cli::ReplayOptions options, bool view) {
  cli::Progress progress("replay " + options.session_dir);
  options.progress = [&](std::int64_t done, std::int64_t total) { progress.Update(done, total); };
  options.stop = &CatchStopSignals();
  const auto live_view = MaybeView(view, "session:" + options.session_dir, &options.on_frame);
  const cli::ReplayResult r = cli::ReplaySession(options);
  progress.Finish();
  if (r.scored) return PrintRun(r.run, options.out_dir);
  const loop::TrackSummary& s = r.track.summary;
  std::printf("%lld frames: heads seen in %lld, someone interested in %lld, %d head ids\n",
              static_cast<long long>(s.frames), static_cast<long long>(s.frames_with_heads),
              static_cast<long long>(s.frames_interested), s.distinct_ids);
  std::printf("tracker step: %.2f ms median\n", r.track.median_step_ms);
  std::printf(
      "no ground truth in the session (not recorded by heed run): wrote %s/outputs.jsonl "
      "and %s/tracks.txt\n",
      options.out_dir.c_str(), options.out_dir.c_str());
  return 0;
}

}  // namespace

void AddReplayCommand(CLI::App& app, Commands& commands) {
  struct Args {
    cli::ReplayOptions replay;
    std::string tracker;
    bool view = false;
  };
  auto a = std::make_shared<Args>();
  a->replay.out_dir = "out/replay";
  auto* cmd = app.add_subcommand(
      "replay", "Run the tracker over a recorded session (scored when heed run recorded it)");
  cmd->alias("track");
  cmd->add_option("SESSION", a->replay.session_dir, "Session folder (io/README.md)")->required();
  cmd->add_option("--out", a->replay.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--video", a->replay.video, "Also write an annotated run.mp4 (scored sessions)");
  cmd->add_flag("--view", a->view, "Show the live view window (heed-view)");
  AddTrackerOption(cmd, &a->tracker);
  commands.Add(cmd, [a] {
    a->replay.tracker_profile = TrackerProfileOption(a->tracker);
    return Replay(a->replay, a->view);
  });
}

}  // namespace heed::cmd
