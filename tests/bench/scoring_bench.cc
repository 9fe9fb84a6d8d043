// Speed of the scoring module on sequences the size of a scenario run.

#include <benchmark/benchmark.h>

#include <random>

#include "heed/scoring/assignment.h"
#include "heed/scoring/tracking.h"

namespace heed::scoring {
namespace {

// num_frames frames of 4 people walking; the tracker jitters, drops 10% and renumbers a head
// now and then, so ids accumulate as in a long run.
void MakeScene(int num_frames, HeadSequence* gt, HeadSequence* tracker) {
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0.0, 2.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int ids[4] = {100, 101, 102, 103};
  int next_id = 200;
  for (int t = 0; t < num_frames; ++t) {
    std::vector<HeadObservation> g;
    std::vector<HeadObservation> k;
    for (int p = 0; p < 4; ++p) {
      HeadObservation h;
      h.id = p + 1;
      h.box_px = Box2d{40.0 * p + 20.0 * std::sin(t * 0.01 + p), 50.0, 24.0, 24.0};
      g.push_back(h);
      if (u(rng) < 0.1) continue;
      if (u(rng) < 0.005) ids[p] = next_id++;
      h.id = ids[p];
      h.box_px.left_px += jitter(rng);
      h.box_px.top_px += jitter(rng);
      k.push_back(h);
    }
    gt->frames.push_back(g);
    tracker->frames.push_back(k);
  }
}

void BM_EvaluateBoxTracking(benchmark::State& state) {
  HeadSequence gt;
  HeadSequence tracker;
  MakeScene(static_cast<int>(state.range(0)), &gt, &tracker);
  for (auto _ : state) {
    benchmark::DoNotOptimize(EvaluateBoxTracking(gt, tracker));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EvaluateBoxTracking)->Arg(300)->Arg(3000)->Unit(benchmark::kMillisecond);

void BM_SolveAssignment(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = u(rng);
  }
  for (auto _ : state) benchmark::DoNotOptimize(SolveAssignment(c));
}
BENCHMARK(BM_SolveAssignment)->Arg(8)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace heed::scoring

BENCHMARK_MAIN();
