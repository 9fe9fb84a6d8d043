// heed: one binary, one subcommand per job. Exit codes: 0 success, 1 an expectation failed,
// 2 bad input (a wrong file, flag or device), 3 an internal error.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "heed/cli/batch.h"
#include "heed/cli/live.h"
#include "heed/cli/progress.h"
#include "heed/cli/replay.h"
#include "heed/cli/run.h"
#include "heed/cli/synthetic_sequence.h"
#include "heed/cli/track.h"
#include "heed/io/session.h"
#include "heed/tracker/params_fields.h"
#include "heed/view/panel.h"
#include "heed/view/stream.h"
#ifdef HEED_HAVE_HARDWARE
#include "heed/hardware/devices.h"
#endif

namespace {

constexpr int kExitExpectationFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

constexpr int kExitInterrupted = 130;  // the shell's convention for SIGINT

double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
void SleepSeconds(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

void CatchStopSignals() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

// --pantilt: "sim" (null: the caller's simulated unit), "none" (null), or a real device.
std::shared_ptr<heed::PanTiltUnit> OpenPanTiltOption(const std::string& device) {
  if (device == "sim" || device == "none") return nullptr;
#ifdef HEED_HAVE_HARDWARE
  return heed::hw::OpenPanTilt(device, heed::hw::PanTiltOptions{});
#else
  throw std::invalid_argument("--pantilt " + device + ": built without hardware support");
#endif
}

// --view: the live view window, in the separate heed-view process (heed/view/stream.h).
class LiveView {
 public:
  explicit LiveView(std::string source) : source_(std::move(source)) {
    const std::string no_display = heed::view::NoDisplayReason();
    if (!no_display.empty()) throw std::invalid_argument("--view: " + no_display);
    const auto viewer = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "heed-view";
    if (!std::filesystem::exists(viewer)) {
      throw std::invalid_argument("--view: " + viewer.string() +
                                  " not found (it is built when OpenCV's highgui is installed)");
    }
    process_ = std::make_unique<heed::view::ViewerProcess>(
        viewer.string(), std::vector<std::string>{"--title", "heed: " + source_});
  }
  void Show(const heed::StereoFrame& frame, const heed::TrackerOutput& output,
            const heed::TrackerDebugImages& debug) {
    if (!process_->open()) return;
    const cv::Mat panel =
        heed::view::ComposeViewPanel(frame.left_bgr, output, debug, frame.pantilt, source_);
    if (!process_->Show(panel)) std::fprintf(stderr, "\nheed: view window closed; going on\n");
  }
  auto Callback() {
    return [this](const heed::StereoFrame& f, const heed::TrackerOutput& o,
                  const heed::TrackerDebugImages& d) { Show(f, o, d); };
  }

 private:
  std::string source_;
  std::unique_ptr<heed::view::ViewerProcess> process_;
};

// Ctrl-C ends the run after the current frame; --view opens the live view (null without it).
template <typename Options>
std::unique_ptr<LiveView> WireStopAndView(bool view, const std::string& source, Options* options) {
  CatchStopSignals();
  options->stop = &g_stop;
  if (!view) return nullptr;
  auto live_view = std::make_unique<LiveView>(source);
  options->on_frame = live_view->Callback();
  return live_view;
}

int PrintRun(const heed::cli::RunResult& r, const std::string& out_dir) {
  const auto& m = r.metrics;
  auto num = [&](const char* path) {
    const auto v = heed::cli::MetricAt(m, path);
    return v ? *v : std::nan("");
  };
  std::printf(
      "%s: %lld frames, MOTA %.3f, IDF1 %.3f, HOTA %.3f, interest F1 %.3f, %.1fx realtime\n",
      m.value("scenario", "").c_str(), static_cast<long long>(r.frames), num("tracking.clear.mota"),
      num("tracking.identity.idf1"), num("tracking.hota.hota"), num("interest.f1"),
      num("timing.realtime_factor"));
  if (m.contains("seeds")) {
    std::printf("  (medians over seeds %s; each seed's outputs in %s/seed_N/)\n",
                m["seeds"].dump().c_str(), out_dir.c_str());
  }
  for (const auto& e : m["expectations"]) {
    const bool pass = e.value("pass", false);
    const bool known = !e.value("known_failure", "").empty();
    std::printf("  %s  %s %s %g (measured %s)\n",
                pass    ? "pass"
                : known ? "known failure"
                        : "FAIL",
                e.value("metric", "").c_str(), e.value("comparison", "").c_str(),
                e.value("threshold", 0.0),
                e["value"].is_number() ? std::to_string(e["value"].get<double>()).c_str() : "none");
  }
  std::printf("report: %s/report.html\n", out_dir.c_str());
  if (r.stopped) {
    std::printf("stopped after %lld frames: the metrics cover those frames only\n",
                static_cast<long long>(r.frames));
    return kExitInterrupted;
  }
  return r.expectations_hold ? 0 : kExitExpectationFailed;
}

int Replay(heed::cli::ReplayOptions options, bool view) {
  heed::cli::Progress progress("replay " + options.session_dir);
  options.progress = [&](std::int64_t done, std::int64_t total) { progress.Update(done, total); };
  const auto live_view = WireStopAndView(view, "session:" + options.session_dir, &options);
  const heed::cli::ReplayResult r = heed::cli::ReplaySession(options);
  progress.Finish();
  if (!r.scored) {
    const heed::cli::TrackSummary& s = r.track;
    std::printf("%lld frames: heads seen in %lld, someone interested in %lld, %d head ids\n",
                static_cast<long long>(s.frames), static_cast<long long>(s.frames_with_heads),
                static_cast<long long>(s.frames_interested), s.distinct_ids);
    std::printf("tracker step: %.2f ms median\n", s.median_step_ms);
    std::printf(
        "no ground truth in the session (not recorded by heed run): wrote %s/outputs.jsonl "
        "and %s/tracks.txt\n",
        options.out_dir.c_str(), options.out_dir.c_str());
    return 0;
  }
  return PrintRun(r.run, options.out_dir);
}

// --pantilt names a real unit: hardware in the loop, paced to the wall clock.
int Run(heed::cli::RunOptions options, bool quiet, const std::string& pantilt_device, bool view) {
  heed::cli::Progress progress("run " + options.scenario_path);
  if (!quiet) options.progress = [&](std::int64_t d, std::int64_t t) { progress.Update(d, t); };
  options.pantilt = OpenPanTiltOption(pantilt_device);
  if (options.pantilt) {
    options.clock_s = MonotonicSeconds;
    options.sleep_s = SleepSeconds;
  }
  const auto live_view = WireStopAndView(view, "sim:" + options.scenario_path, &options);
  const heed::cli::RunResult r = heed::cli::RunScenarioOverSeeds(options);
  progress.Finish();
  if (!options.record_dir.empty()) {
    std::printf("recorded %lld frames in %s (heed replay %s scores them again)\n",
                static_cast<long long>(r.frames), options.record_dir.c_str(),
                options.record_dir.c_str());
  }
  return PrintRun(r, options.out_dir);
}

// --camera for live and record: a real camera or a recorded session; sets the rig of a session.
std::unique_ptr<heed::StereoCamera> OpenCameraOption(const std::string& device,
                                                     const std::string& calibration,
                                                     heed::RigGeometry* rig) {
  if (device == "sim") {
    throw std::invalid_argument(
        "--camera sim: the simulated camera needs a scenario: use `heed run SCENARIO` (or "
        "`heed record DIR --scenario SCENARIO`)");
  }
  if (device.rfind("session:", 0) == 0) {
    auto reader = std::make_unique<heed::io::SessionReader>(device.substr(8));
    *rig = reader->info().rig;
    return reader;
  }
#ifdef HEED_HAVE_HARDWARE
  heed::hw::StereoCameraOptions options;
  options.calibration_path = calibration;
  options.clock_s = MonotonicSeconds;
  return heed::hw::OpenStereoCamera(device, options);
#else
  (void)calibration;
  throw std::invalid_argument("--camera " + device + ": built without hardware support");
#endif
}

// heed live (and heed record --camera): the tracker on a camera until the stream ends or Ctrl-C.
int Live(heed::cli::LiveOptions live, const std::string& camera_device,
         const std::string& calibration, const std::string& pantilt_device, bool view) {
  std::unique_ptr<heed::StereoCamera> camera =
      OpenCameraOption(camera_device, calibration, &live.rig);
  live.calibration_path = calibration;
  std::shared_ptr<heed::PanTiltUnit> pantilt = OpenPanTiltOption(pantilt_device);
  if (pantilt_device == "sim") pantilt = heed::cli::MakeClockedSimPanTilt(MonotonicSeconds);
  std::unique_ptr<LiveView> live_view;
  if (view) {
    live_view = std::make_unique<LiveView>(camera->Describe());
    live.on_frame = live_view->Callback();
  }
  CatchStopSignals();
  heed::cli::Progress progress("live " + camera->Describe());
  const auto summary = heed::cli::RunLive(*camera, pantilt.get(), live, g_stop,
                                          [&](std::int64_t n) { progress.Update(n, 0); });
  progress.Finish();
  std::printf("%lld frames (%s); outputs in %s/outputs.jsonl",
              static_cast<long long>(summary.frames), summary.ended_because.c_str(),
              live.out_dir.c_str());
  if (!live.record_dir.empty()) {
    std::printf("; %lld frames recorded in %s", static_cast<long long>(summary.frames_recorded),
                live.record_dir.c_str());
  }
  std::printf("\n");
  const bool device_error = summary.ended_because != "end of stream" &&
                            summary.ended_because != "stopped" &&
                            summary.ended_because != "frame limit";
  if (device_error) std::fprintf(stderr, "heed: %s\n", summary.ended_because.c_str());
  return device_error ? kExitBadInput : 0;
}

const char* const kPerceptionModes = "full, oracle-depth, oracle-faces or oracle";
const std::vector<std::string> kModeChoices = {"full", "oracle-depth", "oracle-faces", "oracle"};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heed: notice people and tell who wants to interact with the robot"};
  app.set_version_flag("--version", std::string("heed ") + HEED_VERSION);
  app.require_subcommand(1);
  const std::string pantilt_help =
      "sim (the scenario's simulated unit), trackerpod, or ptu46:PORT (hardware in the loop)";

  // heed run
  heed::cli::RunOptions run;
  std::uint64_t run_seed = 0;
  std::string run_mode, run_camera = "sim", run_pantilt = "sim";
  bool quiet = false, run_view = false;
  auto* run_cmd =
      app.add_subcommand("run", "Run a scenario closed-loop in the simulator and score it");
  run_cmd->add_option("SCENARIO", run.scenario_path, "Scenario file (scenes/README.md)")
      ->required();
  run_cmd->add_option("--out", run.out_dir, "Output folder (default out/<scenario name>)");
  auto* seed_opt = run_cmd->add_option("--seed", run_seed, "Override the scenario's seed");
  run_cmd->add_option("--mode", run_mode, kPerceptionModes)->check(CLI::IsMember(kModeChoices));
  run_cmd->add_option("--camera", run_camera, "sim (a scenario is scored on simulated images)")
      ->capture_default_str();
  run_cmd->add_option("--pantilt", run_pantilt, pantilt_help)->capture_default_str();
  run_cmd->add_option("--record", run.record_dir,
                      "Also record the session with ground truth (heed replay scores it)");
  run_cmd->add_flag("--video", run.video, "Also write an annotated run.mp4");
  run_cmd->add_flag("--view", run_view, "Show the live view window (heed-view)");
  run_cmd->add_flag("--quiet", quiet, "No progress line");
  // --tracker seed|heed (tracker/README.md, "Profiles"), on run, batch, replay and live.
  const std::vector<std::string> kProfiles = {"seed", "heed"};
  const char* const kProfileHelp =
      "Tracker profile: heed (default) or seed (the seed's process as written)";
  std::string run_profile, batch_profile, replay_profile, live_profile;
  run_cmd->add_option("--tracker", run_profile, kProfileHelp)->check(CLI::IsMember(kProfiles));

  // heed batch
  heed::cli::BatchOptions batch;
  std::string shard;
  auto* batch_cmd = app.add_subcommand("batch", "Run many scenarios and summarise them");
  batch_cmd->add_option("PATH", batch.paths, "Scenario files or folders")->required();
  batch_cmd->add_option("--jobs,-j", batch.jobs, "Scenarios at once")->capture_default_str();
  batch_cmd->add_option("--shard", shard, "K/N: run only this machine's share of a sweep");
  batch_cmd->add_option("--seeds", batch.seeds, "Run each scenario with each of these seeds");
  batch_cmd->add_option("--mode", batch.mode, "Override every scenario's perception mode")
      ->check(CLI::IsMember(kModeChoices));
  batch_cmd->add_option("--out", batch.out_dir, "Output folder")->capture_default_str();
  batch_cmd->add_option("--tracker", batch.tracker_profile, kProfileHelp)
      ->check(CLI::IsMember(kProfiles));
  batch_cmd->add_flag("--compare-profiles", batch.compare_profiles,
                      "Run under both profiles (OUT/seed, OUT/heed); OUT/compare.md side by side");

  // heed replay (alias: track)
  heed::cli::ReplayOptions replay;
  replay.out_dir = "out/replay";
  bool replay_view = false;
  auto* replay_cmd = app.add_subcommand(
      "replay", "Run the tracker over a recorded session (scored when heed run recorded it)");
  replay_cmd->alias("track");
  replay_cmd->add_option("SESSION", replay.session_dir, "Session folder (io/README.md)")
      ->required();
  replay_cmd->add_option("--out", replay.out_dir, "Output folder")->capture_default_str();
  replay_cmd->add_flag("--video", replay.video,
                       "Also write an annotated run.mp4 (scored sessions)");
  replay_cmd->add_flag("--view", replay_view, "Show the live view window (heed-view)");
  replay_cmd->add_option("--tracker", replay_profile, kProfileHelp)
      ->check(CLI::IsMember(kProfiles));

  // heed make-sequence
  std::string sequence_dir;
  heed::cli::SyntheticSequenceOptions seq;
  auto* make_seq =
      app.add_subcommand("make-sequence", "Write a synthetic stereo session (no renderer needed)");
  make_seq->add_option("DIR", sequence_dir, "Output session folder (must not exist)")->required();
  make_seq->add_option("--seed", seq.seed, "Texture seed")->capture_default_str();
  make_seq->add_option("--duration", seq.duration_s, "Seconds")->capture_default_str();
  make_seq->add_option("--fps", seq.frame_rate_hz, "Frame rate")->capture_default_str();
  make_seq->add_flag("--disparity", seq.write_disparity, "Also store exact disparity");

  // heed live
  std::string camera_device, pantilt_device = "none", calibration;
  heed::cli::LiveOptions live;
  bool live_view = false;
  const std::string camera_help = "megadcs[:GUID], uvc:LEFT,RIGHT, uvc-sbs:N, or session:DIR";
  const std::string live_pantilt_help =
      "none (a fixed camera), sim (a simulated unit), trackerpod, or ptu46:PORT";
  auto* live_cmd = app.add_subcommand(
      "live", "Track with real devices or a recorded session until Ctrl-C (optionally recording)");
  live_cmd->add_option("--camera", camera_device, camera_help)->required();
  live_cmd->add_option("--pantilt", pantilt_device, live_pantilt_help)->capture_default_str();
  live_cmd->add_option("--calibration", calibration,
                       "SVS .ini (megadcs) or OpenCV stereo file (uvc)");
  live_cmd->add_option("--record", live.record_dir, "Record the session into this folder");
  live_cmd->add_option("--frames", live.max_frames, "Stop after this many frames (0: no limit)");
  live_cmd->add_option("--out", live.out_dir, "Output folder")->capture_default_str();
  live_cmd->add_flag("--view", live_view, "Show the live view window (heed-view)");
  live_cmd->add_option("--tracker", live_profile, kProfileHelp)->check(CLI::IsMember(kProfiles));

  // heed record
  std::string record_dir, record_scenario, record_camera, record_pantilt = "none",
                                                          record_calibration;
  std::string record_out = "out/record";
  std::int64_t record_frames = 0;
  bool record_view = false;
  auto* record_cmd = app.add_subcommand(
      "record", "Record a session: from devices (as heed live) or a scenario (as heed run)");
  record_cmd->add_option("DIR", record_dir, "Session folder to write (io/README.md)")->required();
  auto* record_scenario_opt = record_cmd->add_option(
      "--scenario", record_scenario, "A scenario: simulated images with ground truth");
  auto* record_camera_opt = record_cmd->add_option("--camera", record_camera, camera_help);
  record_scenario_opt->excludes(record_camera_opt);
  record_cmd->add_option("--pantilt", record_pantilt, live_pantilt_help + "; with --scenario: sim")
      ->capture_default_str();
  record_cmd->add_option("--calibration", record_calibration,
                         "SVS .ini (megadcs) or OpenCV stereo file (uvc)");
  record_cmd->add_option("--frames", record_frames, "Stop after this many frames (0: no limit)");
  record_cmd->add_option("--out", record_out, "Folder for the tracker's outputs")
      ->capture_default_str();
  record_cmd->add_flag("--view", record_view, "Show the live view window (heed-view)");

  auto* devices = app.add_subcommand("devices", "List the cameras and pan/tilt units connected");

  // heed demo
  std::string demo_out = "out/demo";
  auto* demo = app.add_subcommand("demo", "Run the default scenario (scenes/default.yaml, seed 1)");
  demo->add_option("--out", demo_out, "Output folder")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    run.tracker_profile = heed::ParseTrackerProfile(run_profile);
    replay.tracker_profile = heed::ParseTrackerProfile(replay_profile);
    if (!live_profile.empty())
      live.params = heed::TrackerParams::ForProfile(*heed::ParseTrackerProfile(live_profile));
    if (*run_cmd) {
      if (run_camera != "sim") {
        throw std::invalid_argument(
            "--camera " + run_camera +
            ": a scenario is scored on simulated images, so heed run takes --camera sim only; "
            "to drive a simulated pan/tilt from a real camera use `heed live --camera " +
            run_camera + " --pantilt sim`");
      }
      if (*seed_opt) run.seed = run_seed;
      if (!run_mode.empty()) run.mode = run_mode;
      if (run.out_dir.empty()) {
        run.out_dir = "out/" + std::filesystem::path(run.scenario_path).stem().string();
      }
      return Run(run, quiet, run_pantilt, run_view);
    }
    if (*batch_cmd) {
      if (!shard.empty()) heed::cli::ParseShard(shard, &batch.shard_index, &batch.shard_count);
      batch.heed_binary = std::filesystem::read_symlink("/proc/self/exe").string();
      const auto rows = heed::cli::RunBatch(batch);
      int failed = 0, bad = 0;
      for (const auto& r : rows) {
        failed += r.exit_code == 1;
        bad += r.exit_code != 0 && r.exit_code != 1;
      }
      std::printf("%zu scenarios: %zu passed, %d failed, %d errors; summary in %s/summary.md\n",
                  rows.size(), rows.size() - failed - bad, failed, bad, batch.out_dir.c_str());
      if (bad > 0) return kExitBadInput;
      return failed > 0 ? kExitExpectationFailed : 0;
    }
    if (*replay_cmd) return Replay(replay, replay_view);
    if (*devices) {
#ifdef HEED_HAVE_HARDWARE
      std::printf("%s", heed::hw::ListDevices().c_str());
      return 0;
#else
      throw std::invalid_argument(
          "this heed was built without hardware support (HEED_BUILD_HARDWARE=OFF)");
#endif
    }
    if (*live_cmd) return Live(live, camera_device, calibration, pantilt_device, live_view);
    if (*record_cmd) {
      if (record_scenario.empty() == record_camera.empty()) {
        throw std::invalid_argument(
            "record: give --scenario FILE (simulated) or --camera DEVICE (real)");
      }
      if (!record_scenario.empty()) {
        if (record_frames != 0)
          throw std::invalid_argument(
              "--frames: a scenario sets its own length (duration_s); --frames is for --camera");
        if (!record_calibration.empty())
          throw std::invalid_argument(
              "--calibration: the simulated camera is calibrated by the scenario's rig.camera; "
              "--calibration is for --camera");
        heed::cli::RunOptions options;
        options.scenario_path = record_scenario;
        options.out_dir = record_out;
        options.record_dir = record_dir;
        return Run(options, false, record_pantilt == "none" ? "sim" : record_pantilt, record_view);
      }
      heed::cli::LiveOptions options;
      options.out_dir = record_out;
      options.record_dir = record_dir;
      options.max_frames = record_frames;
      return Live(options, record_camera, record_calibration, record_pantilt, record_view);
    }
    if (*make_seq) {
      const int n = heed::cli::WriteSyntheticSequence(sequence_dir, seq);
      std::printf("wrote %d frames to %s\n", n, sequence_dir.c_str());
      return 0;
    }
    if (*demo) {
      heed::cli::RunOptions options;
      options.scenario_path = std::string(HEED_SOURCE_DIR) + "/scenes/default.yaml";
      options.out_dir = demo_out;
      options.seed = 1;  // one run, so its report has the timeline and the key frames
      return Run(options, false, "sim", false);
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "heed: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "heed: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heed: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return 0;
}
