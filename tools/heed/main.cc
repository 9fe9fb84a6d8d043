// heed: one binary, one subcommand per job. Exit codes: 0 success, 1 an expectation failed,
// 2 bad input (a wrong file, flag or device), 3 an internal error.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>

#include "heed/cli/batch.h"
#include "heed/cli/live.h"
#include "heed/cli/progress.h"
#include "heed/cli/run.h"
#include "heed/cli/synthetic_sequence.h"
#include "heed/cli/track.h"
#include "heed/io/session.h"
#ifdef HEED_HAVE_HARDWARE
#include "heed/hardware/devices.h"
#endif

namespace {

constexpr int kExitExpectationFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

int Track(const std::string& session_dir, const std::string& out_dir) {
  heed::io::SessionReader reader(session_dir);
  heed::TrackerParams params;
  heed::cli::Progress progress("track " + session_dir);
  const heed::cli::TrackSummary s = heed::cli::RunTrack(
      reader, static_cast<std::int64_t>(reader.frame_count()), params, reader.info().rig, out_dir,
      [&](std::int64_t done, std::int64_t total) { progress.Update(done, total); });
  progress.Finish();
  std::printf("%lld frames: heads seen in %lld, someone interested in %lld, %d head ids\n",
              static_cast<long long>(s.frames), static_cast<long long>(s.frames_with_heads),
              static_cast<long long>(s.frames_interested), s.distinct_ids);
  std::printf("tracker step: %.2f ms median\n", s.median_step_ms);
  std::printf("wrote %s/outputs.jsonl and %s/tracks.txt\n", out_dir.c_str(), out_dir.c_str());
  return 0;
}

int Run(heed::cli::RunOptions options, bool quiet) {
  heed::cli::Progress progress("run " + options.scenario_path);
  if (!quiet) options.progress = [&](std::int64_t d, std::int64_t t) { progress.Update(d, t); };
  const heed::cli::RunResult r = heed::cli::RunScenario(options);
  progress.Finish();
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
  std::printf("report: %s/report.html\n", options.out_dir.c_str());
  return r.expectations_hold ? 0 : kExitExpectationFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heed: notice people and tell who wants to interact with the robot"};
  app.set_version_flag("--version", std::string("heed ") + HEED_VERSION);
  app.require_subcommand(1);

  // heed run
  heed::cli::RunOptions run;
  std::uint64_t run_seed = 0;
  std::string run_mode;
  bool quiet = false;
  auto* run_cmd =
      app.add_subcommand("run", "Run a scenario closed-loop in the simulator and score it");
  run_cmd->add_option("SCENARIO", run.scenario_path, "Scenario file (scenes/README.md)")
      ->required();
  run_cmd->add_option("--out", run.out_dir, "Output folder (default out/<scenario name>)");
  auto* seed_opt = run_cmd->add_option("--seed", run_seed, "Override the scenario's seed");
  run_cmd->add_option("--mode", run_mode, "full, oracle-depth, oracle-faces or oracle")
      ->check(CLI::IsMember({"full", "oracle-depth", "oracle-faces", "oracle"}));
  run_cmd->add_flag("--video", run.video, "Also write an annotated run.mp4");
  run_cmd->add_flag("--quiet", quiet, "No progress line");

  // heed batch
  heed::cli::BatchOptions batch;
  std::string shard;
  auto* batch_cmd = app.add_subcommand("batch", "Run many scenarios and summarise them");
  batch_cmd->add_option("PATH", batch.paths, "Scenario files or folders")->required();
  batch_cmd->add_option("--jobs,-j", batch.jobs, "Scenarios at once")->capture_default_str();
  batch_cmd->add_option("--shard", shard, "K/N: run only this machine's share of a sweep");
  batch_cmd->add_option("--seeds", batch.seeds, "Run each scenario with each of these seeds");
  batch_cmd->add_option("--mode", batch.mode, "Override every scenario's perception mode")
      ->check(CLI::IsMember({"full", "oracle-depth", "oracle-faces", "oracle"}));
  batch_cmd->add_option("--out", batch.out_dir, "Output folder")->capture_default_str();

  // heed track
  std::string session_dir, out_dir = "out/track";
  auto* track = app.add_subcommand("track", "Run the tracker over a recorded session folder");
  track->add_option("SESSION", session_dir, "Session folder (io/README.md)")->required();
  track->add_option("--out", out_dir, "Output folder")->capture_default_str();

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

  // heed live / heed devices
  std::string camera_device, pantilt_device = "none", calibration;
  heed::cli::LiveOptions live;
  auto* live_cmd = app.add_subcommand(
      "live", "Track with real devices or a recorded session until Ctrl-C (optionally recording)");
  live_cmd
      ->add_option("--camera", camera_device,
                   "megadcs[:GUID], uvc:LEFT,RIGHT, uvc-sbs:N, or session:DIR")
      ->required();
  live_cmd->add_option("--pantilt", pantilt_device, "trackerpod, ptu46:PORT, or none")
      ->capture_default_str();
  live_cmd->add_option("--calibration", calibration,
                       "SVS .ini (megadcs) or OpenCV stereo file (uvc)");
  live_cmd->add_option("--record", live.record_dir, "Record the session into this folder");
  live_cmd->add_option("--frames", live.max_frames, "Stop after this many frames (0: no limit)");
  live_cmd->add_option("--out", live.out_dir, "Output folder")->capture_default_str();
  auto* devices = app.add_subcommand("devices", "List the cameras and pan/tilt units connected");

  // heed demo
  std::string demo_out = "out/demo";
  auto* demo = app.add_subcommand("demo", "Run the default scenario (scenes/default.yaml)");
  demo->add_option("--out", demo_out, "Output folder")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*run_cmd) {
      if (*seed_opt) run.seed = run_seed;
      if (!run_mode.empty()) run.mode = run_mode;
      if (run.out_dir.empty()) {
        run.out_dir = "out/" + std::filesystem::path(run.scenario_path).stem().string();
      }
      return Run(run, quiet);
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
    if (*track) return Track(session_dir, out_dir);
    if (*devices) {
#ifdef HEED_HAVE_HARDWARE
      std::printf("%s", heed::hw::ListDevices().c_str());
      return 0;
#else
      throw std::invalid_argument(
          "this heed was built without hardware support (HEED_BUILD_HARDWARE=OFF)");
#endif
    }
    if (*live_cmd) {
      std::unique_ptr<heed::StereoCamera> camera;
      std::unique_ptr<heed::PanTiltUnit> pantilt;
      if (camera_device.rfind("session:", 0) == 0) {
        auto reader = std::make_unique<heed::io::SessionReader>(camera_device.substr(8));
        live.rig = reader->info().rig;
        camera = std::move(reader);
      } else {
#ifdef HEED_HAVE_HARDWARE
        heed::hw::StereoCameraOptions copts;
        copts.calibration_path = calibration;
        copts.clock_s = [] {
          return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
              .count();
        };
        camera = heed::hw::OpenStereoCamera(camera_device, copts);
#else
        throw std::invalid_argument("--camera " + camera_device +
                                    ": built without hardware support");
#endif
      }
      if (pantilt_device != "none") {
#ifdef HEED_HAVE_HARDWARE
        pantilt = heed::hw::OpenPanTilt(pantilt_device, heed::hw::PanTiltOptions{});
#else
        throw std::invalid_argument("--pantilt " + pantilt_device +
                                    ": built without hardware support");
#endif
      }
      std::signal(SIGINT, OnSignal);
      std::signal(SIGTERM, OnSignal);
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
    if (*make_seq) {
      const int n = heed::cli::WriteSyntheticSequence(sequence_dir, seq);
      std::printf("wrote %d frames to %s\n", n, sequence_dir.c_str());
      return 0;
    }
    if (*demo) {
      heed::cli::RunOptions options;
      options.scenario_path = std::string(HEED_SOURCE_DIR) + "/scenes/default.yaml";
      options.out_dir = demo_out;
      return Run(options, false);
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
