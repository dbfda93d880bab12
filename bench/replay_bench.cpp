// The trainer's replay side (make bench): prioritised sampling of a batch from the sum tree
// against the naive linear scan it replaces, and decoding a sampled batch of uint8 frames.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "lidar_active_slam/learning/replay_buffer.hpp"
#include "lidar_active_slam/learning/sum_tree.hpp"

namespace {

using namespace lidar_active_slam::learning;

std::vector<double> randomPriorities(std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.01, 2.0);
  std::vector<double> p(n);
  for (double& x : p) x = u(rng);
  return p;
}

void BM_SumTreeStratifiedBatch(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const std::vector<double> p = randomPriorities(n);
  SumTree tree(n);
  for (std::size_t i = 0; i < n; ++i) tree.set(i, p[i]);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto _ : state) {
    const double slice = tree.total() / 64.0;
    std::size_t sum = 0;
    for (int b = 0; b < 64; ++b) sum += tree.find((b + u(rng)) * slice);
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_SumTreeStratifiedBatch)->Arg(60000)->Arg(1000000);

// The reference: one pass over all priorities per batch (the batch's sorted prefixes).
void BM_LinearScanStratifiedBatch(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const std::vector<double> p = randomPriorities(n);
  double total = 0.0;
  for (double x : p) total += x;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto _ : state) {
    const double slice = total / 64.0;
    std::size_t sum = 0, k = 0;
    double running = 0.0;
    for (int b = 0; b < 64; ++b) {
      const double prefix = (b + u(rng)) * slice;
      while (k + 1 < n && running + p[k] <= prefix) running += p[k++];
      sum += k;
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_LinearScanStratifiedBatch)->Arg(60000)->Arg(1000000);

void BM_ReplaySampleCompactBatch(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  FrameShape shape;  // the compact card: 16 x 256 depth, 64 x 64 map
  PrioritisedReplay replay(shape, 20000, 0.6, 1e-3);
  std::vector<float> depth(shape.depthSize(), 0.3F), map(shape.mapSize(), 0.5F);
  FrameIdStack stack;
  for (int i = 0; i < 20000; ++i) {
    const StackIds before = stack.empty() ? StackIds{} : stack.ids();
    stack.push(replay.addFrames(depth.data(), map.data()));
    if (i == 0) continue;
    Transition t;
    t.state = before;
    t.next_state = stack.ids();
    replay.add(t);
  }
  std::mt19937_64 rng(3);
  for (auto _ : state) {
    ReplayBatch b = replay.sample(static_cast<std::size_t>(batch), 0.4, rng);
    benchmark::DoNotOptimize(b.depth.data());
  }
  state.counters["MB"] = static_cast<double>(replay.bytes()) / 1e6;
}
BENCHMARK(BM_ReplaySampleCompactBatch)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
