// One Tracker::Step at 320x240 with three heads present, stereo matching included (right image
// given, StereoBM runs), one core; and, side by side, whole-frame Haar detection on the same
// left images, so the ratio can be reported. Run with --benchmark_repetitions=5.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "../tracker/synthetic_scene.h"
#include "bench_camera.h"
#include "heed/tracker/params_fields.h"
#include "heed/tracker/tracker.h"

namespace {

constexpr int kFrames = 60;

// This thread's CPU time (ms): the machine is shared, so wall time overstates the cost.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Three heads moving slowly in front of a textured wall; frames rendered once, outside timing.
// With `sway`, three people standing in view instead: each head holds its place and sways
// sideways as a standing person does (20 mm, one period in the 2 s loop so the loop has no jump,
// a third of a period apart: up to 2 mm a frame), so each shows motion.
std::vector<heed::StereoFrame> MakeFrames(bool sway) {
  const heed::CameraModel cam;
  heed::testing::Scene scene;
  scene.background_z_mm = 4000;
  scene.heads.resize(3);
  std::vector<heed::StereoFrame> frames;
  for (int i = 0; i < kFrames; ++i) {
    const double t = i / 30.0;
    scene.heads[0].centre_mm = Eigen::Vector3d(-450 + 60 * t, 0, 1700);
    scene.heads[1].centre_mm = Eigen::Vector3d(50, -80, 2100 - 40 * t);
    scene.heads[2].centre_mm = Eigen::Vector3d(550, 40, 2600);
    if (sway) {
      const Eigen::Vector3d base[3] = {{-390, 0, 1700}, {50, -80, 2060}, {550, 40, 2600}};
      for (int k = 0; k < 3; ++k)
        scene.heads[k].centre_mm =
            base[k] + Eigen::Vector3d(20 * std::sin(2 * M_PI * (t / 2.0 + k / 3.0)), 0, 0);
    }
    frames.push_back(heed::testing::MakeFrame(cam, scene, t, heed::testing::DepthSource::kStereo));
  }
  return frames;
}

const std::vector<heed::StereoFrame>& Frames(bool sway = false) {
  static const std::vector<heed::StereoFrame> still = MakeFrames(false);
  static const std::vector<heed::StereoFrame> swaying = MakeFrames(true);
  return sway ? swaying : still;
}

// Steps `tracker` over `frames` in turn (30 Hz): 45 untimed steps first (one exploration cycle,
// so the heads exist), then one timed step per iteration. Per-frame CPU time: Google Benchmark
// reports means; the median frame is what the targets speak of (frames with face detection are
// the slow tail).
void TimeSteps(benchmark::State& state, heed::Tracker* tracker,
               const std::vector<heed::StereoFrame>& frames) {
  double t = 0;
  std::size_t i = 0;
  auto next = [&]() {
    heed::StereoFrame f = frames[i % frames.size()];
    f.timestamp_s = t;
    t += 1 / 30.0;
    ++i;
    return f;
  };
  // The head count after the warm-up (the same whatever the iterations), and each timed step's.
  std::size_t heads = 0;
  for (int k = 0; k < 45; ++k) heads = tracker->Step(next()).heads.size();
  state.counters["heads"] = static_cast<double>(heads);
  std::vector<double> cpu_ms, step_heads;
  for (auto _ : state) {
    state.PauseTiming();
    const heed::StereoFrame f = next();
    state.ResumeTiming();
    const double c0 = ThreadCpuMs();
    const heed::TrackerOutput out = tracker->Step(f);
    cpu_ms.push_back(ThreadCpuMs() - c0);
    step_heads.push_back(static_cast<double>(out.heads.size()));
    benchmark::DoNotOptimize(out);
  }
  std::sort(cpu_ms.begin(), cpu_ms.end());
  std::sort(step_heads.begin(), step_heads.end());
  if (!cpu_ms.empty()) {
    state.counters["frame_cpu_median_ms"] = cpu_ms[cpu_ms.size() / 2];
    state.counters["frame_cpu_p90_ms"] = cpu_ms[cpu_ms.size() * 9 / 10];
    state.counters["heads_median"] = step_heads[step_heads.size() / 2];
  }
}

// Arg 0: the seed profile, 1: heed (side by side in one run), 2: heed with background_heads
// off, 3: heed on the swaying discs. The discs show no face and, moving slowly or in depth only,
// no motion either, so the heed profile takes the ones that hold still long enough for background
// and removes them (heads_median 2 in Arg 1): Arg 2 keeps the three heads the target speaks of by
// switching that off, Arg 3 by its own rules (each disc sways, as people in view do, so moves).
// Args 4 and 5: Args 1 and 3 with blazeface_faces (BlazeFace instead of the frontal cascade).
// HEED_BENCH_TRACKER="name=value,name=value": tracker parameters set after the profile (the
// names and values of a scenario's `tracker:` mapping), e.g. `body_silhouette=false` to time the
// step without one switch, side by side with the same binary. A bad name or value is reported
// and the benchmark skipped.
bool ApplyBenchOverrides(benchmark::State& state, heed::TrackerParams* params) {
  const char* text = std::getenv("HEED_BENCH_TRACKER");
  if (text == nullptr) return true;
  std::stringstream items(text);
  std::string item;
  try {
    while (std::getline(items, item, ',')) {
      if (item.empty()) continue;
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos)
        throw std::invalid_argument("HEED_BENCH_TRACKER: '" + item + "': expected name=value");
      heed::SetTrackerParam({item.substr(0, eq), item.substr(eq + 1), "HEED_BENCH_TRACKER"},
                            params);
    }
    params->Validate();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return false;
  }
  return true;
}

void BM_TrackerStep(benchmark::State& state) {
  cv::setNumThreads(1);
  const heed::TrackerProfile profile =
      state.range(0) == 0 ? heed::TrackerProfile::kSeed : heed::TrackerProfile::kHeed;
  static const char* const kLabels[] = {"seed",         "heed",           "heed_keep_still",
                                        "heed_swaying", "heed_blazeface", "heed_swaying_blazeface"};
  state.SetLabel(kLabels[state.range(0)]);
  heed::TrackerParams params = heed::TrackerParams::ForProfile(profile);
  if (state.range(0) == 2) params.background_heads = false;
  if (state.range(0) >= 4) params.blazeface_faces = true;
  if (!ApplyBenchOverrides(state, &params)) return;
  heed::Tracker tracker{params, heed::RigGeometry()};
  TimeSteps(state, &tracker, Frames(state.range(0) == 3 || state.range(0) == 5));
}
BENCHMARK(BM_TrackerStep)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

void BM_WholeFrameHaar(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = Frames();
  cv::CascadeClassifier cascade(heed::TrackerParams().face_cascade_path);
  if (cascade.empty()) {
    state.SkipWithError("cascade not found");
    return;
  }
  std::vector<cv::Mat> greys;
  for (const auto& f : frames) {
    cv::Mat g;
    cv::cvtColor(f.left_bgr, g, cv::COLOR_BGR2GRAY);
    greys.push_back(g);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    std::vector<cv::Rect> faces;
    cascade.detectMultiScale(greys[i++ % greys.size()], faces, 1.1, 3, 0, cv::Size(20, 20));
    benchmark::DoNotOptimize(faces);
  }
}
BENCHMARK(BM_WholeFrameHaar)->Unit(benchmark::kMillisecond);

// Cost curve: N heads (rows of up to four across the view, each row 500 mm further) at 320x240
// or 640x480 (the camera scaled, same field of view), heed profile, the median frame's CPU time.
std::vector<heed::StereoFrame> MakeCrowdFrames(int n, int width) {
  heed::CameraModel cam;
  if (width == 640) cam = heed::bench::DoubleResolution(cam);
  heed::testing::Scene scene;
  scene.background_z_mm = 4500;
  scene.heads.resize(n);
  const int columns = std::min(n, 4);
  std::vector<heed::StereoFrame> frames;
  for (int i = 0; i < 30; ++i) {
    const double t = i / 30.0;
    for (int k = 0; k < n; ++k) {
      const double z = 1700 + 500 * (k / 4);
      scene.heads[k].centre_mm =
          Eigen::Vector3d((k % 4 - 0.5 * (columns - 1)) * 0.14 * z + 40 * t, -40 + 20 * (k % 2), z);
    }
    frames.push_back(heed::testing::MakeFrame(cam, scene, t, heed::testing::DepthSource::kStereo));
  }
  return frames;
}

void BM_TrackerStepPeople(benchmark::State& state) {
  cv::setNumThreads(1);
  const std::vector<heed::StereoFrame> frames =
      MakeCrowdFrames(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  heed::Tracker tracker{heed::TrackerParams::ForProfile(heed::TrackerProfile::kHeed),
                        heed::RigGeometry()};
  TimeSteps(state, &tracker, frames);
}
BENCHMARK(BM_TrackerStepPeople)
    ->ArgsProduct({{1, 3, 6, 12}, {320, 640}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
