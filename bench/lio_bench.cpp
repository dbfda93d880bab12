// Per-scan cost of the odometry on simulated VLP-16 sweeps (1800 firings x 16 rings, 10 Hz) of a
// drive through a procedural world, with the PCL GICP reference on the same sweeps.
#include <deque>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "lidar_active_slam/lio/gicp_odometry.hpp"
#include "lidar_active_slam/lio/imu_deskew.hpp"
#include "lidar_active_slam/lio/lio_estimator.hpp"
#include "lidar_active_slam/sim/drive_route.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"

namespace lidar_active_slam {
namespace {

struct Recording {
  std::vector<common::LidarScan> scans;
  std::vector<std::vector<lio::ImuSample>> imu;  // readings up to each scan's arrival
};

/// 1 s at rest, then 15 s of driving (150 sweeps) in a 60 x 60 m procedural world.
const Recording& recording() {
  static const Recording r = [] {
    Recording out;
    sim::ProceduralWorldConfig world_config;
    world_config.size_x = 60.0;
    world_config.size_y = 60.0;
    world_config.seed = 3;
    const auto world =
        std::make_shared<const sim::World>(sim::generateProceduralWorld(world_config));
    sim::SimEnvironment env{sim::SimConfig{}};
    env.reset(world, *world->start, 3);
    sim::GroundTruthMapConfig map_config;
    map_config.viewpoint_spacing = 10.0;
    sim::DriveRoute route(sim::computeGroundTruthMap(*world, *world->start, map_config),
                          *world->start, sim::DriveRouteConfig{}, 3);
    std::vector<lio::ImuSample> pending;
    long ticks = 0;
    while (out.scans.size() < 160) {
      if (ticks++ % 20 == 0)
        env.setCommand(env.time() < 1.0 ? sim::Twist2{} : route.command(env.pose()));
      const sim::TickResult tick = env.tick();
      if (tick.imu)
        pending.push_back({tick.imu->stamp, tick.imu->specific_force, tick.imu->angular_velocity});
      if (tick.scan) {
        out.scans.push_back(*tick.scan);
        out.imu.push_back(pending);
        pending.clear();
      }
    }
    return out;
  }();
  return r;
}

void BM_LioScanVlp16(benchmark::State& state) {
  const Recording& r = recording();
  std::unique_ptr<lio::LioEstimator> estimator;
  std::size_t next = r.scans.size();
  lio::StageTimes sum;
  double tracked = 0.0;
  for (auto _ : state) {
    if (next == r.scans.size()) {
      state.PauseTiming();
      estimator = std::make_unique<lio::LioEstimator>(lio::LioConfig{});
      // Warm up through the rest and the first metres: initialisation is not the per-scan cost.
      for (next = 0; next < 15; ++next) {
        for (const auto& s : r.imu[next]) estimator->addImu(s);
        estimator->processScan(r.scans[next]);
      }
      state.ResumeTiming();
    }
    for (const auto& s : r.imu[next]) estimator->addImu(s);
    const lio::ScanResult result = estimator->processScan(r.scans[next++]);
    benchmark::DoNotOptimize(result.base_pose);
    sum.features += result.times.features + result.times.preprocess;
    sum.deskew += result.times.deskew;
    sum.solve += result.times.solve;
    sum.map_update += result.times.map_update;
    tracked += result.status == lio::ScanStatus::kTracked ? 1.0 : 0.0;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["features_ms"] = sum.features / n;
  state.counters["deskew_ms"] = sum.deskew / n;
  state.counters["solve_ms"] = sum.solve / n;
  state.counters["map_ms"] = sum.map_update / n;
  state.counters["tracked"] = tracked / n;
  state.counters["points"] = static_cast<double>(r.scans.back().points.size());
}

// The IMU-only de-skew depth_image_node runs on each raw sweep before encoding it (deskew: imu),
// against the estimator's whole per-scan cost above: the share taken off the decision's path.
void BM_ImuDeskewVlp16(benchmark::State& state) {
  const Recording& r = recording();
  std::vector<std::deque<lio::ImuSample>> readings;  // the last two sweeps' readings per scan
  for (std::size_t k = 1; k < r.scans.size(); ++k) {
    std::deque<lio::ImuSample> d(r.imu[k - 1].begin(), r.imu[k - 1].end());
    d.insert(d.end(), r.imu[k].begin(), r.imu[k].end());
    readings.push_back(std::move(d));
  }
  const lio::ImuDeskewConfig config;
  common::LidarScan out;
  std::size_t next = 15;
  double deskewed = 0.0;
  for (auto _ : state) {
    const lio::ImuDeskewResult result = lio::deskewWithImu(
        r.scans[next], readings[next - 1], Eigen::Vector3d(1.0, 0.0, 0.0), config, &out);
    benchmark::DoNotOptimize(out.points.data());
    deskewed += result.status == lio::ImuDeskewStatus::kDeskewed ? 1.0 : 0.0;
    if (++next == r.scans.size()) next = 15;
  }
  state.counters["deskewed"] = deskewed / static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(r.scans.back().points.size());
}

void BM_PclGicpScanVlp16(benchmark::State& state) {
  const Recording& r = recording();
  std::unique_ptr<lio::GicpOdometry> odometry;
  std::size_t next = r.scans.size();
  for (auto _ : state) {
    if (next == r.scans.size()) {
      state.PauseTiming();
      lio::GicpOdometryConfig config;
      config.use_ndt = state.range(0) == 1;
      odometry = std::make_unique<lio::GicpOdometry>(config);
      next = 10;
      state.ResumeTiming();
    }
    std::vector<Eigen::Vector3d> points;
    for (const auto& p : r.scans[next].points) {
      const Eigen::Vector3d q(p.x, p.y, p.z);
      if (q.allFinite() && q.norm() > 1.0) points.push_back(q);
    }
    ++next;
    benchmark::DoNotOptimize(odometry->process(points));
  }
}

}  // namespace
}  // namespace lidar_active_slam

BENCHMARK(lidar_active_slam::BM_LioScanVlp16)->Unit(benchmark::kMillisecond)->Iterations(145);
BENCHMARK(lidar_active_slam::BM_ImuDeskewVlp16)->Unit(benchmark::kMillisecond);
BENCHMARK(lidar_active_slam::BM_PclGicpScanVlp16)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(40)
    ->Arg(1);
BENCHMARK_MAIN();
