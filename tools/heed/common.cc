// What several subcommands share: signals, the clock, device options, the live view, printing
// a scored run.

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "commands.h"
#include "heed/cli/progress.h"
#include "heed/io/session.h"
#include "heed/loop/stop.h"
#include "heed/scoring/policy.h"
#include "heed/tracker/params_fields.h"
#include "heed/view/panel.h"
#include "heed/view/stream.h"
#ifdef HEED_HAVE_HARDWARE
#include "heed/hardware/devices.h"
#endif

namespace heed::cmd {

void AddTrackerOption(CLI::App* cmd, std::string* profile) {
  cmd->add_option("--tracker", *profile,
                  "Tracker profile: heed (the default) or seed (the seed's process as written)")
      ->check(CLI::IsMember({"seed", "heed"}));
}

std::optional<TrackerProfile> TrackerProfileOption(const std::string& profile) {
  if (profile.empty()) return std::nullopt;
  return ParseTrackerProfile(profile);
}

const char* const kPerceptionModes = "full, oracle-depth, oracle-faces or oracle";
const std::vector<std::string> kModeChoices = {"full", "oracle-depth", "oracle-faces", "oracle"};
const char* const kCameraHelp = "megadcs[:GUID], uvc:LEFT,RIGHT, uvc-sbs:N, or session:DIR";
const char* const kLivePanTiltHelp =
    "none (a fixed camera), sim (a simulated unit), trackerpod, or ptu46:PORT";

const std::atomic<bool>& CatchStopSignals() { return loop::CatchStopSignals(); }

double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
void SleepSeconds(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

std::shared_ptr<PanTiltUnit> OpenPanTiltOption(const std::string& device) {
  if (device == "sim" || device == "none") return nullptr;
#ifdef HEED_HAVE_HARDWARE
  return hw::OpenPanTilt(device, hw::PanTiltOptions{});
#else
  throw std::invalid_argument("--pantilt " + device + ": built without hardware support");
#endif
}

std::unique_ptr<StereoCamera> OpenCameraOption(const std::string& device,
                                               const std::string& calibration, RigGeometry* rig) {
  if (device == "sim") {
    throw std::invalid_argument(
        "--camera sim: the simulated camera needs a scenario: use `heed run SCENARIO` (or "
        "`heed record DIR --scenario SCENARIO`)");
  }
  if (device.rfind("session:", 0) == 0) {
    auto reader = std::make_unique<io::SessionReader>(device.substr(8));
    for (const std::string& w : reader->warnings())
      std::fprintf(stderr, "heed: warning: %s\n", w.c_str());
    *rig = reader->info().rig;
    return reader;
  }
#ifdef HEED_HAVE_HARDWARE
  hw::StereoCameraOptions options;
  options.calibration_path = calibration;
  options.clock_s = MonotonicSeconds;
  return hw::OpenStereoCamera(device, options);
#else
  (void)calibration;
  throw std::invalid_argument("--camera " + device + ": built without hardware support");
#endif
}

struct LiveView::Process {
  std::unique_ptr<view::ViewerProcess> viewer;
};

LiveView::LiveView(std::string source) : source_(std::move(source)) {
  const std::string no_display = view::NoDisplayReason();
  if (!no_display.empty()) throw std::invalid_argument("--view: " + no_display);
  const auto viewer = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "heed-view";
  if (!std::filesystem::exists(viewer)) {
    throw std::invalid_argument("--view: " + viewer.string() +
                                " not found (it is built when OpenCV's highgui is installed)");
  }
  process_ = std::make_unique<Process>();
  process_->viewer = std::make_unique<view::ViewerProcess>(
      viewer.string(), std::vector<std::string>{"--title", "heed: " + source_});
}

LiveView::~LiveView() {
  process_->viewer->Close();
  std::fprintf(stderr, "heed: view: %lld frames sent, %lld dropped while the viewer lagged\n",
               static_cast<long long>(process_->viewer->sent()),
               static_cast<long long>(process_->viewer->dropped()));
}

void LiveView::Show(const loop::FrameEvent& e) {
  if (!process_->viewer->open()) return;
  const cv::Mat panel =
      view::ComposeViewPanel(e.frame.left_bgr, e.output, e.debug, e.frame.pantilt, source_);
  if (!process_->viewer->Show(panel))
    std::fprintf(stderr, "\nheed: view window closed; going on\n");
}

std::unique_ptr<LiveView> MaybeView(bool view, const std::string& source,
                                    std::function<void(const loop::FrameEvent&)>* on_frame) {
  if (!view) return nullptr;
  auto live_view = std::make_unique<LiveView>(source);
  *on_frame = live_view->Callback();
  return live_view;
}

int PrintRun(const cli::RunResult& r, const std::string& out_dir) {
  const auto& m = r.metrics;
  auto num = [&](const char* path) {
    const auto v = scoring::MetricAt(m, path);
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

// --pantilt names a real unit: hardware in the loop, paced to the wall clock.
int RunScenarioCommand(cli::RunOptions options, bool quiet, const std::string& pantilt_device,
                       bool view) {
  cli::Progress progress("run " + options.scenario_path);
  if (!quiet) options.progress = [&](std::int64_t d, std::int64_t t) { progress.Update(d, t); };
  options.pantilt = OpenPanTiltOption(pantilt_device);
  if (options.pantilt) {
    options.clock_s = MonotonicSeconds;
    options.sleep_s = SleepSeconds;
  }
  options.stop = &CatchStopSignals();
  const auto live_view = MaybeView(view, "sim:" + options.scenario_path, &options.on_frame);
  const cli::RunResult r = cli::RunScenarioOverSeeds(options);
  progress.Finish();
  if (!options.record_dir.empty()) {
    std::printf("recorded %lld frames in %s (heed replay %s scores them again)\n",
                static_cast<long long>(r.frames), options.record_dir.c_str(),
                options.record_dir.c_str());
  }
  return PrintRun(r, options.out_dir);
}

}  // namespace heed::cmd
