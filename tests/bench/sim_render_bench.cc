// Speed of the simulator at 320x240: skinning three people, rendering + reading back a stereo
// pair of a furnished room with three people, and a whole SimStereoCamera frame with ground
// truth. Target (issue): >= 150 pairs/s median on one core for the render step.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <memory>

#include "heed/sim/room.h"
#include "heed/sim/stand_in_person.h"
#include "heed/sim/stereo_head.h"
#include "heed/tracker/geometry.h"
#ifdef HEED_SIM_HAVE_HUMANS
#include "heed/sim/humans/character.h"
#include "heed/sim/humans/humanoid.h"

#include "bench_camera.h"
#endif

namespace heed::sim {
namespace {

// People: generated humanoids walking (if the humans library is built), or stand-ins.
std::shared_ptr<const PersonModel> Model(bool humanoid) {
#ifdef HEED_SIM_HAVE_HUMANS
  if (humanoid) {
    static std::shared_ptr<const PersonModel> m = [] {
      const std::string path =
          (std::filesystem::temp_directory_path() / "heed_sim_render_bench.glb").string();
      WriteHumanoidGltf(HumanoidParams{}, path);
      std::shared_ptr<const Character> c = Character::Load(path);
      std::filesystem::remove(path);
      return MakeCharacterModel(c);
    }();
    return m;
  }
#endif
  (void)humanoid;
  static auto m = std::make_shared<const StandInPerson>(StandInPersonParams{});
  return m;
}

struct Scene {
  World world;
  Eigen::Isometry3d X_WL;
  int triangles = 0;
  int people = 3;
  // `spread` false: the three people of every benchmark (two heads in view); true (cost
  // curves): `n` people in rows of up to four across the view, each row 700 mm further away.
  explicit Scene(bool humanoid, int n = 3, bool spread = false) : people(n) {
    AddRoom(RoomConfig{}, &world);
    RigGeometry rig;
    X_WL = heed::X_WP(0, 0, rig.base_height_mm, 0) * heed::X_PL(rig, 0, 0.1);
    auto model = Model(humanoid);
    const int columns = std::min(people, 4);
    for (int k = 0; k < people; ++k) {
      PersonState s;
      s.X_WM.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const double x = 2000.0 + 700.0 * (k / 4);
      if (spread)
        s.X_WM.translation() = Eigen::Vector3d(x, (k % 4 - 0.5 * (columns - 1)) * 0.15 * x, 0);
      else
        s.X_WM.translation() = Eigen::Vector3d(1800 + 700 * k, -700 + 700 * k, 0);
      world.AddPerson(k + 1, model, s);
    }
    std::vector<Mesh> meshes;
    HeadKeypoints hk;
    model->Pose(world.GetPersonState(1).pose, &meshes, &hk);
    for (const Mesh& m : meshes) triangles += static_cast<int>(m.indices.size() / 3);
  }
  // The people walk (clip time advances with t) when the model has clips.
  void SetTime(double t, bool humanoid) {
    for (int k = 0; k < people; ++k) {
      PersonState s = world.GetPersonState(k + 1);
      if (humanoid) s.pose.clips = {ClipSample{"walk", t + 0.3 * k, 1.0, true}};
      s.pose.look = HeadLook{0.3 * std::sin(t + k), 0.0, 1.0};
      world.SetPersonState(k + 1, s);
    }
  }
};

bool HaveHumans() {
#ifdef HEED_SIM_HAVE_HUMANS
  return true;
#else
  return false;
#endif
}

void BM_SkinThreePeople(benchmark::State& state) {
  const bool humanoid = state.range(0) == 1 && HaveHumans();
  Scene scene(humanoid);
  StereoHead head;
  double t = 0;
  for (auto _ : state) {
    scene.SetTime(t += 1.0 / 30, humanoid);
    head.PoseWorld(scene.world, t);
  }
  state.counters["tris_per_person"] = scene.triangles;
  state.SetLabel(humanoid ? "humanoid" : "stand-in");
}

// Renders the pair (colour L/R, depth and ids L, people re-uploaded each frame) once per
// iteration from the camera pose X_WL_of(i) of iteration i (0 is the warm-up: shader
// compilation, static uploads). Arg 0: stand-ins, 1: humanoids.
template <class CameraPose>
void RenderPairs(benchmark::State& state, CameraPose X_WL_of, const StereoHeadConfig& config = {}) {
  const bool humanoid = state.range(0) == 1 && HaveHumans();
  Scene scene(humanoid);
  StereoHead head(config);
  scene.SetTime(0, humanoid);
  head.PoseWorld(scene.world, 0);
  RenderRequest req;
  req.ground_truth = false;
  head.RenderPosed(X_WL_of(scene, 0), req);
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(head.RenderPosed(X_WL_of(scene, ++i), req));
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["tris_per_person"] = scene.triangles;
  state.SetLabel(humanoid ? "humanoid" : "stand-in");
}

// The pair from the scene's still camera.
void BM_RenderStereoPair(benchmark::State& state) {
  RenderPairs(state, [](const Scene& scene, int) { return scene.X_WL; });
}

// The same pair with the people lit per pixel, as every draw was before
// RendererConfig::vertex_lighting_dynamic became the default: what the lights per vertex save.
void BM_RenderStereoPairPerPixel(benchmark::State& state) {
  StereoHeadConfig config;
  config.renderer.vertex_lighting_dynamic = false;
  RenderPairs(
      state, [](const Scene& scene, int) { return scene.X_WL; }, config);
}

// The same pair with the camera panning a little every frame (0.05 deg a frame, back and forth),
// so that no view starts from the static tail kept from the one before
// (RendererConfig::reuse_static_tail): a moving head's cost. Arg as BM_RenderStereoPair.
void BM_RenderStereoPairMovingCamera(benchmark::State& state) {
  const RigGeometry rig;
  RenderPairs(state, [&rig](const Scene&, int i) {
    const double pan = 0.05 * M_PI / 180 * (i % 40 < 20 ? i % 40 : 40 - i % 40);
    return heed::X_WP(0, 0, rig.base_height_mm, 0) * heed::X_PL(rig, pan, 0.1);
  });
}

// The same pair with the heads casting shadows (StereoHeadConfig.head_shadows), side by side:
// Arg 0 without, 1 with (humanoids).
void BM_RenderStereoPairShadows(benchmark::State& state) {
  const bool humanoid = HaveHumans();
  Scene scene(humanoid);
  StereoHeadConfig config;
  config.head_shadows = state.range(0) == 1;
  StereoHead head(config);
  scene.SetTime(0, humanoid);
  head.PoseWorld(scene.world, 0);
  RenderRequest req;
  req.ground_truth = false;
  head.RenderPosed(scene.X_WL, req);  // warm-up: shader compile, static uploads
  for (auto _ : state) benchmark::DoNotOptimize(head.RenderPosed(scene.X_WL, req));
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(config.head_shadows ? "head shadows" : "no shadows");
}

// Everything a SimStereoCamera::Grab does: skinning, the pair, and ground truth.
void BM_FullFrameWithGroundTruth(benchmark::State& state) {
  const bool humanoid = state.range(0) == 1 && HaveHumans();
  Scene scene(humanoid);
  StereoHead head;
  FrameGroundTruth gt;
  double t = 0;
  head.Render(scene.world, t, scene.X_WL, {}, &gt);
  for (auto _ : state) {
    scene.SetTime(t += 1.0 / 30, humanoid);
    benchmark::DoNotOptimize(head.Render(scene.world, t, scene.X_WL, {}, &gt));
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(humanoid ? "humanoid" : "stand-in");
}

// The same frame with StereoHeadConfig.threads 2 (right view and ground truth on a second
// context; the caller waits for the ground truth here, where a run's loop steps the tracker).
// Wall time is the figure: CPU time counts the calling thread only.
void BM_FullFrameTwoThreads(benchmark::State& state) {
  const bool humanoid = HaveHumans();
  Scene scene(humanoid);
  StereoHeadConfig config;
  config.threads = static_cast<int>(state.range(0));
  StereoHead head(config);
  RenderRequest req;
  req.ground_truth = false;
  double t = 0;
  head.Render(scene.world, t, scene.X_WL, req);
  for (auto _ : state) {
    scene.SetTime(t += 1.0 / 30, humanoid);
    const StereoImages images = head.Render(scene.world, t, scene.X_WL, req);
    head.StartGroundTruth(images);
    benchmark::DoNotOptimize(head.FinishGroundTruth());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(config.threads == 2 ? "two threads" : "one thread");
}

// 4 ms of this thread's CPU time: stands in for the tracker's step (no GL).
void WorkFor4Ms() {
  timespec a, b;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
  do {
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
  } while ((b.tv_sec - a.tv_sec) * 1e3 + (b.tv_nsec - a.tv_nsec) * 1e-6 < 4.0);
}

// A closed loop's frame with two threads: render, start the ground truth, 4 ms of "tracker"
// work in the calling thread, wait for the truth. Arg 0: the next frame is rendered when it is
// due (as BM_FullFrameTwoThreads); 1: it is rendered ahead on the worker during the work
// (StereoHead::AheadFrame; the pose never changes here, so every frame hits). Wall time per
// frame is the figure; on an idle 2-core machine the difference is the overlap.
void BM_LoopFrameAhead(benchmark::State& state) {
  const bool humanoid = HaveHumans();
  const bool ahead = state.range(0) == 1;
  Scene scene(humanoid);
  StereoHeadConfig config;
  config.threads = 2;
  StereoHead head(config);
  RenderRequest req;
  req.ground_truth = false;
  const double dt = 1.0 / 15;
  double t = 0;
  scene.SetTime(t, humanoid);
  StereoImages images = head.Render(scene.world, t, scene.X_WL, req);
  for (auto _ : state) {
    std::optional<AheadFrame> next;
    if (ahead) {
      next = AheadFrame{t + dt, scene.X_WL, true,
                        [&scene, humanoid, t1 = t + dt] { scene.SetTime(t1, humanoid); }};
    }
    head.StartGroundTruth(images, next);
    WorkFor4Ms();
    benchmark::DoNotOptimize(head.FinishGroundTruth());
    t += dt;
    if (!ahead) {
      head.WaitForWorker();
      scene.SetTime(t, humanoid);
    }
    images = head.Render(scene.world, t, scene.X_WL, req);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["ahead_hits"] = static_cast<double>(head.AheadHits());
  state.SetLabel(ahead ? "rendered ahead" : "rendered when due");
}

// Cost curve: a whole frame (skinning, the pair, ground truth) with N walking humanoids in view,
// at 320x240 (Args N, 320) and 640x480 (N, 640; the camera scaled, same field of view).
void BM_FrameWithPeople(benchmark::State& state) {
  const bool humanoid = HaveHumans();
  Scene scene(humanoid, static_cast<int>(state.range(0)), /*spread=*/true);
  StereoHeadConfig config;
  if (state.range(1) == 640) config.camera = heed::bench::DoubleResolution(config.camera);
  StereoHead head(config);
  FrameGroundTruth gt;
  double t = 0;
  head.Render(scene.world, t, scene.X_WL, {}, &gt);
  int visible = 0;
  for (auto _ : state) {
    scene.SetTime(t += 1.0 / 30, humanoid);
    benchmark::DoNotOptimize(head.Render(scene.world, t, scene.X_WL, {}, &gt));
  }
  for (const PersonGroundTruth& p : gt.people) visible += p.head_pixels_visible > 0;
  state.counters["heads_in_view"] = visible;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Arg 1 = generated humanoids (Character), 0 = ~5k-triangle stand-ins re-uploaded as if skinned.
BENCHMARK(BM_SkinThreePeople)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPair)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPairPerPixel)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPairMovingCamera)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullFrameWithGroundTruth)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPairShadows)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullFrameTwoThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoopFrameAhead)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FrameWithPeople)
    ->ArgsProduct({{1, 3, 6, 12}, {320, 640}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heed::sim

BENCHMARK_MAIN();
