// ExplorationEnv steps per second on one core: simulator (16 x 256 rays, 20 physics steps),
// de-skew, grid insertion, local map, depth image, observation stacks and reward, for the
// compact card's inputs (3 x 16 x 256 depth, 3 x 64 x 64 map) and the paper card's (256 x 256).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>

#include "lidar_active_slam/learning/env_batch.hpp"
#include "lidar_active_slam/learning/exploration_env.hpp"
#include "lidar_active_slam/sim/training_world.hpp"

namespace {

namespace learning = lidar_active_slam::learning;
namespace nn = lidar_active_slam::nn;
namespace sim = lidar_active_slam::sim;

nn::ModelCard card(const std::string& name) {
  return nn::ModelCard::fromFile(std::string(LAS_SOURCE_DIR) + "/models/" + name + ".yaml");
}

/// The paper's training place: 85 x 32 m.
const std::shared_ptr<const sim::World>& paperWorld() {
  static const auto world =
      std::make_shared<const sim::World>(sim::generateTrainingWorld(sim::TrainingWorldConfig{}));
  return world;
}

void stepEnv(benchmark::State& state, const std::string& card_name) {
  learning::ExplorationEnv env(learning::ExplorationEnvConfig{}, card(card_name));
  std::uint64_t seed = 1;
  env.reset(paperWorld(), seed);
  std::mt19937_64 rng(7);
  // Mostly slow straight-ish actions, so that episodes last (a random policy crashes quickly).
  std::uniform_int_distribution<int> linear(0, 3);
  std::uniform_int_distribution<int> angular(2, 6);
  std::int64_t episodes = 0;
  for (auto _ : state) {
    const learning::EnvStep step = env.step(linear(rng), angular(rng));
    benchmark::DoNotOptimize(env.mapObservation().data());
    if (step.done) {
      state.PauseTiming();
      env.reset(paperWorld(), ++seed);
      ++episodes;
      state.ResumeTiming();
    }
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["episodes"] = static_cast<double>(episodes);
}

/// The reference in the same run: the simulator's part of a step alone (same world, 16 x 256 rays).
void BM_SimStepTraining16x256(benchmark::State& state) {
  sim::SimEnvironment env(learning::ExplorationEnvConfig::trainingSimConfig());
  env.reset(paperWorld(), *paperWorld()->start, 1);
  for (auto _ : state) {
    const sim::StepResult result = env.step(sim::Twist2{0.0, 1.0});
    benchmark::DoNotOptimize(result.scan.points.data());
  }
}

void BM_ExplorationEnvStepCompact(benchmark::State& state) { stepEnv(state, "compact"); }
void BM_ExplorationEnvStepPaper(benchmark::State& state) { stepEnv(state, "paper"); }

/// Four environments on the batch's worker thread; the calling thread only waits here.
void BM_EnvBatchStepCompact4(benchmark::State& state) {
  learning::EnvBatch batch(4, learning::ExplorationEnvConfig{}, card("compact"));
  batch.resetAll(paperWorld(), 1);
  std::vector<learning::EnvAction> actions(4, learning::EnvAction{2, 4});
  std::uint64_t seed = 100;
  for (auto _ : state) {
    const std::vector<learning::EnvStep>& steps = batch.step(actions);
    for (int i = 0; i < batch.size(); ++i) {
      if (!steps[static_cast<std::size_t>(i)].done) continue;
      state.PauseTiming();
      batch.env(i).reset(paperWorld(), ++seed);
      state.ResumeTiming();
    }
  }
  state.counters["env_steps_per_s"] = benchmark::Counter(
      4.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_SimStepTraining16x256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExplorationEnvStepCompact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExplorationEnvStepPaper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnvBatchStepCompact4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
