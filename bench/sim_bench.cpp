// The simulator's ray casting and stepping, one core. A full VLP-16 revolution (16 x 1800 =
// 28,800 rays) in a 200 x 200 m procedural world of >= 1000 obstacles: Embree packets (ours),
// Embree single rays, and Bullet's btCollisionWorld::rayTest as the reference; then the headless
// environment step with the training pattern (16 x 256 rays) and with the full VLP-16.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "lidar_active_slam/sim/collision_world.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/lidar_ray_caster.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"

namespace {

namespace sim = lidar_active_slam::sim;

const std::shared_ptr<const sim::World>& largeWorld() {
  static const std::shared_ptr<const sim::World> world = [] {
    sim::ProceduralWorldConfig config;
    config.size_x = 200.0;
    config.size_y = 200.0;
    config.seed = 7;
    return std::make_shared<const sim::World>(sim::generateProceduralWorld(config));
  }();
  return world;
}

Eigen::Isometry3f sensorAtStart() {
  const sim::Pose2 start = *largeWorld()->start;
  return Eigen::Isometry3f(
      Eigen::Translation3f(static_cast<float>(start.x), static_cast<float>(start.y), 0.32F) *
      Eigen::AngleAxisf(static_cast<float>(start.yaw), Eigen::Vector3f::UnitZ()));
}

/// One revolution from the start pose, cast firings_per_call firings at a time: 90 is what the
/// simulator's 200 Hz physics step casts (ring by ring across the firings), 1 is one fan of 16
/// elevations per packet, as before 2026-12-18.
void castRevolution(benchmark::State& state, int firings_per_call) {
  const sim::RayScene scene(*largeWorld(), 32);
  const sim::LidarConfig config;
  sim::LidarRayCaster lidar(config);
  const std::vector<Eigen::Isometry3f, Eigen::aligned_allocator<Eigen::Isometry3f>> poses(
      static_cast<std::size_t>(firings_per_call), sensorAtStart());
  std::mt19937_64 rng(1);
  for (auto _ : state) {
    lidar_active_slam::common::LidarScan scan = lidar.emptyScan(0.0);
    for (int firing = 0; firing < lidar.firings(); firing += firings_per_call) {
      const int count = std::min(firings_per_call, lidar.firings() - firing);
      lidar.castFirings(scene, poses.data(), firing, count, &rng, &scan);
    }
    benchmark::DoNotOptimize(scan.points.data());
    state.counters["points"] = static_cast<double>(scan.points.size());
  }
  state.counters["obstacles"] = static_cast<double>(largeWorld()->shapes.size() - 1);
  state.counters["triangles"] = static_cast<double>(scene.triangleCount());
  state.SetItemsProcessed(state.iterations() * 16 * 1800);
}

void BM_VelodyneRevolutionEmbree(benchmark::State& state) { castRevolution(state, 90); }
void BM_VelodyneRevolutionEmbreeFiringFans(benchmark::State& state) { castRevolution(state, 1); }

/// The 28,800 world-frame ray directions of one revolution from the start pose.
std::vector<Eigen::Vector3f> revolutionDirections() {
  const sim::LidarRayCaster lidar{sim::LidarConfig{}};
  const Eigen::Matrix3f rotation = sensorAtStart().rotation();
  std::vector<Eigen::Vector3f> directions;
  for (int firing = 0; firing < 1800; ++firing) {
    const double azimuth = -2.0 * M_PI * firing / 1800;
    for (int ring = 0; ring < 16; ++ring) {
      const double e = lidar.elevation(ring);
      directions.push_back(rotation *
                           Eigen::Vector3f(static_cast<float>(std::cos(e) * std::cos(azimuth)),
                                           static_cast<float>(std::cos(e) * std::sin(azimuth)),
                                           static_cast<float>(std::sin(e))));
    }
  }
  return directions;
}

void BM_VelodyneRevolutionEmbreeSingleRays(benchmark::State& state) {
  const sim::RayScene scene(*largeWorld(), 32);
  const std::vector<Eigen::Vector3f> directions = revolutionDirections();
  const Eigen::Vector3f origin = sensorAtStart().translation();
  for (auto _ : state) {
    float sum = 0.0F;
    for (const Eigen::Vector3f& d : directions) {
      const float range = scene.cast(origin, d, 0.4F, 80.0F);
      sum += std::isfinite(range) ? range : 0.0F;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(directions.size()));
}

void BM_VelodyneRevolutionBulletRayTest(benchmark::State& state) {
  const sim::CollisionWorld world(*largeWorld(), sim::DriveConfig{});
  const std::vector<Eigen::Vector3f> directions = revolutionDirections();
  const Eigen::Vector3d origin = sensorAtStart().translation().cast<double>();
  for (auto _ : state) {
    double sum = 0.0;
    for (const Eigen::Vector3f& d : directions) {
      const double range =
          world.rayTest(origin + 0.4 * d.cast<double>(), origin + 80.0 * d.cast<double>());
      sum += std::isfinite(range) ? range : 0.0;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(directions.size()));
}

/// The large world with `people` walking its corridors.
std::shared_ptr<const sim::World> worldWithPeople(int people) {
  if (people == 0) return largeWorld();
  sim::ProceduralWorldConfig config;
  config.size_x = 200.0;
  config.size_y = 200.0;
  config.seed = 7;
  config.pedestrians = people;
  return std::make_shared<const sim::World>(sim::generateProceduralWorld(config));
}

void stepEnvironment(benchmark::State& state, int firings, int people = 0) {
  sim::SimConfig config;
  config.lidar.firings_per_revolution = firings;
  sim::SimEnvironment env(config);
  const auto world = worldWithPeople(people);
  env.reset(world, *world->start, 1);
  int steps = 0;
  for (auto _ : state) {
    // Turn on the spot so that the robot never leaves its corridor however long the bench runs.
    const sim::StepResult result = env.step(sim::Twist2{0.0, 1.0});
    benchmark::DoNotOptimize(result.scan.points.data());
    if (++steps == 1000) {
      env.reset(world, *world->start, 1);
      steps = 0;
    }
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_EnvironmentStepTraining16x256(benchmark::State& state) { stepEnvironment(state, 256); }
void BM_EnvironmentStepVelodyne16x1800(benchmark::State& state) { stepEnvironment(state, 1800); }
void BM_EnvironmentStepTraining16x256People20(benchmark::State& state) {
  stepEnvironment(state, 256, 20);
}

/// A training episode in a fresh 200 x 200 m world: generation, Bullet and Embree builds, reset.
void BM_EnvironmentResetNewWorld200m(benchmark::State& state) {
  sim::SimEnvironment env{sim::SimConfig{}};
  std::uint64_t seed = 100;
  for (auto _ : state) {
    sim::ProceduralWorldConfig config;
    config.size_x = 200.0;
    config.size_y = 200.0;
    config.seed = seed++;
    const auto world = std::make_shared<const sim::World>(sim::generateProceduralWorld(config));
    env.reset(world, *world->start, seed);
    benchmark::DoNotOptimize(env.time());
  }
}

/// Ground truth of the 200 x 200 m world at 0.1 m: rasterising, reach, line of sight.
void BM_GroundTruthMap200m(benchmark::State& state) {
  const auto& world = largeWorld();
  for (auto _ : state) {
    const sim::GroundTruthMap map =
        sim::computeGroundTruthMap(*world, *world->start, sim::GroundTruthMapConfig{});
    state.counters["explorable_m2"] = map.explorableArea();
  }
}

}  // namespace

BENCHMARK(BM_VelodyneRevolutionEmbree)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VelodyneRevolutionEmbreeFiringFans)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VelodyneRevolutionEmbreeSingleRays)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VelodyneRevolutionBulletRayTest)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_EnvironmentStepTraining16x256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnvironmentStepVelodyne16x1800)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnvironmentStepTraining16x256People20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnvironmentResetNewWorld200m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GroundTruthMap200m)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
