// heed_soak: a long simulated run, as `heed live` runs on a robot (camera -> tracker -> pan/tilt
// -> outputs.jsonl and tracks.txt streamed to disk; no end-of-run scorer, which keeps about 1 KB
// a frame by design), paced to real time by the loop, sampling the process's resident memory.
// A benchmark, not a test (README.md, "Soak"): it takes as long as the run.
//
//   heed_soak --scenario scenes/two_people_one_interested.yaml --seed 2 --minutes 60 --out DIR
//
// Prints one line per sample (frame, scenario time, RSS) and a summary; exits 1 when a frame
// started late (more than half a period, the loop's count) or the resident memory grew by more
// than --max-growth-mb between the first sample after warm-up (10 % of the run) and the end.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "heed/loop/loop.h"
#include "heed/loop/sinks.h"
#include "heed/loop/stop.h"
#include "heed/scenes/scenario.h"
#include "heed/sim/scenario_world.h"
#include "heed/tracker/params_fields.h"
#include "heed/tracker/tracker.h"

namespace {

// Resident set size of this process, in MB (/proc/self/statm: pages).
double ResidentMb() {
  std::ifstream statm("/proc/self/statm");
  long total = 0, resident = 0;
  statm >> total >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heed_soak: a long paced simulated run, memory sampled (README.md, \"Soak\")"};
  std::string scenario_path = "scenes/two_people_one_interested.yaml", out = "out/soak";
  std::uint64_t seed = 2;
  double minutes = 60.0, max_growth_mb = 10.0, sample_s = 10.0;
  bool unpaced = false;
  app.add_option("--scenario", scenario_path, "Scenario file")->capture_default_str();
  app.add_option("--seed", seed, "Seed")->capture_default_str();
  app.add_option("--minutes", minutes, "Length of the run (scenario time)")->capture_default_str();
  app.add_option("--out", out, "Folder for outputs.jsonl and tracks.txt")->capture_default_str();
  app.add_option("--max-growth-mb", max_growth_mb, "Allowed RSS growth after warm-up")
      ->capture_default_str();
  app.add_option("--sample-s", sample_s, "Scenario seconds between samples")->capture_default_str();
  app.add_flag("--unpaced", unpaced, "As fast as possible (late frames are then not counted)");
  CLI11_PARSE(app, argc, argv);

  try {
    heed::scenes::Scenario s = heed::scenes::LoadScenario(scenario_path);
    s.seed = seed;
    s.duration_s = minutes * 60.0;
    const heed::TrackerParams params = heed::MakeTrackerParams(s.tracker_params);
    std::filesystem::create_directories(out);
    heed::sim::ScenarioCamera camera(s, std::filesystem::path(out) / "characters");
    heed::Tracker tracker(params, s.rig.geometry);
    heed::loop::Config config;
    config.max_frames = camera.frames();
    config.stop = &heed::loop::CatchStopSignals();
    if (!unpaced) {
      config.target_period_s = camera.frame_period_s();
      config.clock_s = MonotonicSeconds;
      config.sleep_s = [](double t) {
        std::this_thread::sleep_for(std::chrono::duration<double>(t));
      };
    }
    heed::loop::Loop run(camera, &camera.PanTilt(), tracker, config);
    heed::loop::OutputsSink outputs(out + "/outputs.jsonl", params, true);
    heed::loop::TracksSink tracks(out + "/tracks.txt", params);
    const auto every = std::max<std::int64_t>(1, std::llround(sample_s * s.frame_rate_hz));
    const std::int64_t warm = camera.frames() / 10;
    double warm_mb = -1, max_mb = 0, last_mb = 0;
    heed::loop::CallbackSink sampler([&](const heed::loop::FrameEvent& e) {
      if ((e.index + 1) % every != 0 && e.index + 1 != camera.frames()) return;
      last_mb = ResidentMb();
      max_mb = std::max(max_mb, last_mb);
      if (warm_mb < 0 && e.index >= warm) warm_mb = last_mb;
      std::printf("frame %8lld  t %8.1f s  rss %7.1f MB\n", static_cast<long long>(e.index + 1),
                  e.frame.timestamp_s, last_mb);
      std::fflush(stdout);
    });
    // Where a late frame's time went: each frame's end (after the file sinks) against its due
    // time, and the file sinks' own time (outputs.jsonl and tracks.txt, written on this thread).
    struct FrameEnd {
      std::int64_t index;
      double late_ms;   // end of the frame's sinks minus the frame's due start
      double sinks_ms;  // outputs.jsonl + tracks.txt
    };
    std::vector<FrameEnd> worst;  // the kWorst latest-ending frames
    constexpr std::size_t kWorst = 10;
    const double period_s = camera.frame_period_s();
    double loop_start_s = 0.0, sinks_start_s = 0.0;
    heed::loop::CallbackSink before_files(
        [&](const heed::loop::FrameEvent&) { sinks_start_s = MonotonicSeconds(); });
    heed::loop::CallbackSink after_files([&](const heed::loop::FrameEvent& e) {
      const double now_s = MonotonicSeconds();
      const FrameEnd f{e.index,
                       1e3 * (now_s - loop_start_s - static_cast<double>(e.index) * period_s),
                       1e3 * (now_s - sinks_start_s)};
      auto later = [](const FrameEnd& a, const FrameEnd& b) { return a.late_ms > b.late_ms; };
      if (worst.size() < kWorst || f.late_ms > worst.back().late_ms) {
        worst.insert(std::upper_bound(worst.begin(), worst.end(), f, later), f);
        if (worst.size() > kWorst) worst.pop_back();
      }
    });
    run.AddSink(&before_files);
    run.AddSink(&outputs);
    run.AddSink(&tracks);
    run.AddSink(&after_files);
    run.AddSink(&sampler);
    loop_start_s = MonotonicSeconds();
    const heed::loop::Result r = run.Run();
    if (!unpaced) {
      std::printf(
          "the %zu latest-ending frames (end of the file sinks after the due start; a\n"
          "frame counts as late when it *starts* more than half a period, %.0f ms, late):\n",
          worst.size(), 500.0 * period_s);
      for (const FrameEnd& f : worst) {
        const auto i = static_cast<std::size_t>(f.index);
        std::printf(
            "  frame %8lld  t %8.1f s  ends %7.1f ms after due  source %6.1f ms  "
            "tracker %6.1f ms  file sinks %6.1f ms\n",
            static_cast<long long>(f.index), static_cast<double>(f.index) * period_s, f.late_ms,
            i < r.timing.source_ms.values().size() ? r.timing.source_ms.values()[i] : -1.0,
            i < r.timing.tracker_ms.values().size() ? r.timing.tracker_ms.values()[i] : -1.0,
            f.sinks_ms);
      }
    }
    const double growth = warm_mb < 0 ? 0.0 : last_mb - warm_mb;
    std::printf(
        "soak: %lld frames (%s) in %.0f s wall, %s; %d late frames; rss after warm-up %.1f MB, "
        "at the end %.1f MB (growth %.1f MB), max %.1f MB\n",
        static_cast<long long>(r.frames), r.message.c_str(), r.timing.wall_s,
        r.timing.paced ? "paced to real time" : "unpaced", r.timing.late_frames, warm_mb, last_mb,
        growth, max_mb);
    const bool ok = r.timing.late_frames == 0 && growth <= max_growth_mb &&
                    r.reason != heed::loop::EndReason::kDeviceError;
    std::printf("soak: %s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heed_soak: %s\n", e.what());
    return 2;
  }
}
