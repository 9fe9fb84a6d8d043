// Posing + CPU skinning of one generated humanoid (sim/humans): microseconds per character.

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>
#include <string>

#include "heed/sim/humans/character.h"
#include "heed/sim/humans/humanoid.h"

namespace {

const heed::sim::Character& Humanoid() {
  static const std::unique_ptr<heed::sim::Character> c = [] {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("humans_skinning_bench_" + std::to_string(::getpid()) + ".glb"))
                                 .string();
    heed::sim::WriteHumanoidGltf(heed::sim::HumanoidParams{}, path);
    auto loaded = heed::sim::Character::Load(path);
    std::filesystem::remove(path);
    return loaded;
  }();
  return *c;
}

// One clip (walk) with a head look, meshes reused between calls (the renderer's pattern).
void BM_PoseWalkWithLook(benchmark::State& state) {
  const auto& c = Humanoid();
  std::vector<heed::sim::Mesh> meshes;
  heed::sim::HeadKeypoints head;
  heed::sim::CharacterPose pose;
  pose.look = {0.3, 0.1, 0.8};
  double t = 0;
  std::size_t vertices = 0;
  for (auto _ : state) {
    pose.clips = {{"walk", t, 1.0}};
    c.Pose(pose, &meshes, &head);
    benchmark::DoNotOptimize(meshes.data());
    t += 1.0 / 30;
  }
  for (const auto& m : meshes) vertices += m.positions_M_mm.size();
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_PoseWalkWithLook)->Unit(benchmark::kMicrosecond);

// Two clips blended (walk + drink) and the glass shown.
void BM_PoseBlendTwoClips(benchmark::State& state) {
  const auto& c = Humanoid();
  std::vector<heed::sim::Mesh> meshes;
  heed::sim::HeadKeypoints head;
  heed::sim::CharacterPose pose;
  pose.show_glass = true;
  double t = 0;
  for (auto _ : state) {
    pose.clips = {{"walk", t, 0.5}, {"drink", 1.0, 0.5, false}};
    c.Pose(pose, &meshes, &head);
    benchmark::DoNotOptimize(meshes.data());
    t += 1.0 / 30;
  }
}
BENCHMARK(BM_PoseBlendTwoClips)->Unit(benchmark::kMicrosecond);

// Keypoints only (no skinning): what a ground-truth writer needs.
void BM_HeadKeypointsOnly(benchmark::State& state) {
  const auto& c = Humanoid();
  heed::sim::HeadKeypoints head;
  heed::sim::CharacterPose pose;
  double t = 0;
  for (auto _ : state) {
    pose.clips = {{"walk", t, 1.0}};
    c.Pose(pose, nullptr, &head);
    benchmark::DoNotOptimize(head);
    t += 1.0 / 30;
  }
}
BENCHMARK(BM_HeadKeypointsOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
