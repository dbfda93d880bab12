// Occupancy mapping of one full VLP-16 revolution (16 x 1800 = 28,800 points, 80 m range) in a
// 120 m x 80 m hall: the 2D grid at 0.2 m, the rotated 256 x 256 local map, and liboctomap's
// insertion of the same scan (what octomap_server does per cloud) measured in the same run.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/mapping/local_map.hpp"
#include "lidar_active_slam/mapping/occupancy_grid.hpp"
#include "lidar_active_slam/mapping/scan_inserter.hpp"

namespace {

namespace common = lidar_active_slam::common;
namespace mapping = lidar_active_slam::mapping;

constexpr double kSensorX = 3.1;
constexpr double kSensorY = -2.3;
constexpr double kSensorZ = 0.5;

// The hall scan from (x, y), moved into the map frame.
std::vector<common::LidarPoint> hallScanFrom(double x, double y) {
  common::SpinningLidarPattern pattern;
  pattern.max_range = 80.0;
  std::vector<common::LidarPoint> p =
      common::scanBoxRoom(common::BoxRoom{-57.0, 63.0, -38.0, 42.0, 8.0}, pattern, x, y, kSensorZ)
          .points;
  for (common::LidarPoint& q : p) {
    q.x = static_cast<float>(q.x + x);
    q.y = static_cast<float>(q.y + y);
    q.z = static_cast<float>(q.z + kSensorZ);
  }
  return p;
}

const std::vector<common::LidarPoint>& hallScan() {
  static const std::vector<common::LidarPoint> points = hallScanFrom(kSensorX, kSensorY);
  return points;
}

const mapping::SensorOrigin kOrigin{kSensorX, kSensorY, kSensorZ, 0.0};

void BM_GridInsertVlp16Scan(benchmark::State& state) {
  mapping::OccupancyGrid2D grid(mapping::OccupancyGridConfig{});
  mapping::ScanInserter inserter(mapping::ProjectionConfig{}, grid.resolution());
  const auto& points = hallScan();
  for (auto _ : state) {
    const mapping::InsertStats stats = inserter.insert(points, kOrigin, &grid);
    benchmark::DoNotOptimize(stats.free_cells);
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points.size()));
}

// A robot driving at 1 m/s: each scan 0.1 m further, 40 scans cycled, so cells keep changing
// (fewer sit at a clamp than when one pose repeats).
void BM_GridInsertMovingRobot(benchmark::State& state) {
  std::vector<std::vector<common::LidarPoint>> scans;
  for (int i = 0; i < 40; ++i) scans.push_back(hallScanFrom(kSensorX + 0.1 * i, kSensorY));
  mapping::OccupancyGrid2D grid(mapping::OccupancyGridConfig{});
  mapping::ScanInserter inserter(mapping::ProjectionConfig{}, grid.resolution());
  std::size_t next = 0;
  for (auto _ : state) {
    const mapping::SensorOrigin origin{kSensorX + 0.1 * static_cast<double>(next), kSensorY,
                                       kSensorZ, 0.0};
    const mapping::InsertStats stats = inserter.insert(scans[next], origin, &grid);
    benchmark::DoNotOptimize(stats.free_cells);
    next = (next + 1) % scans.size();
  }
}

void BM_GridInsertReference(benchmark::State& state) {
  mapping::OccupancyGrid2D grid(mapping::OccupancyGridConfig{});
  mapping::ProjectionConfig config;
  config.ray_merge_angle = 0.0;
  for (auto _ : state) {
    const mapping::InsertStats stats =
        mapping::insertScanReference(config, hallScan(), kOrigin, &grid);
    benchmark::DoNotOptimize(stats.free_cells);
  }
}

void BM_LocalMapExtraction(benchmark::State& state) {
  mapping::OccupancyGrid2D grid(mapping::OccupancyGridConfig{});
  mapping::ScanInserter inserter(mapping::ProjectionConfig{}, grid.resolution());
  inserter.insert(hallScan(), kOrigin, &grid);
  mapping::LocalMap map;
  const mapping::RobotPose robot{kSensorX, kSensorY, 0.0, 0.7};
  for (auto _ : state) {
    mapping::extractLocalMap(grid, robot, mapping::LocalMapConfig{}, &map);
    benchmark::DoNotOptimize(map.cells.data());
  }
}

void BM_LocalMapExtractionReference(benchmark::State& state) {
  mapping::OccupancyGrid2D grid(mapping::OccupancyGridConfig{});
  mapping::ScanInserter inserter(mapping::ProjectionConfig{}, grid.resolution());
  inserter.insert(hallScan(), kOrigin, &grid);
  mapping::LocalMap map;
  const mapping::RobotPose robot{kSensorX, kSensorY, 0.0, 0.7};
  for (auto _ : state) {
    mapping::extractLocalMapReference(grid, robot, mapping::LocalMapConfig{}, &map);
    benchmark::DoNotOptimize(map.cells.data());
  }
}

// octomap_server inserts every cloud with insertPointCloud (no discretisation) at the cloud's
// sensor origin and range limit; the same call here, same resolution and range.
void octoMapInsert(benchmark::State& state, bool discretize) {
  octomap::OcTree tree(0.2);
  octomap::Pointcloud cloud;
  for (const common::LidarPoint& p : hallScan()) cloud.push_back(p.x, p.y, p.z);
  const octomap::point3d origin(static_cast<float>(kSensorX), static_cast<float>(kSensorY),
                                static_cast<float>(kSensorZ));
  for (auto _ : state) {
    tree.insertPointCloud(cloud, origin, 80.0, false, discretize);
    benchmark::DoNotOptimize(tree.size());
  }
}
void BM_OctoMapInsertVlp16Scan(benchmark::State& state) { octoMapInsert(state, false); }
void BM_OctoMapInsertDiscretized(benchmark::State& state) { octoMapInsert(state, true); }

// A 200 m x 200 m site explored end to end (every cell observed), for the memory it takes.
void BM_Memory200mExploredMap(benchmark::State& state) {
  mapping::OccupancyGrid2D grid(mapping::OccupancyGridConfig{});
  const int cells = static_cast<int>(200.0 / grid.resolution());
  for (auto _ : state) {
    grid.clear();
    for (int y = -cells / 2; y < cells / 2; ++y) {
      for (int x = -cells / 2; x < cells / 2; ++x) grid.update({x, y}, (x * 7 + y * 3) % 50 == 0);
    }
    benchmark::DoNotOptimize(grid.knownCells());
  }
  const double mib = static_cast<double>(grid.memoryBytes()) / (1024.0 * 1024.0);
  state.counters["MiB"] = mib;
  state.counters["tiles"] = static_cast<double>(grid.tileCount());
  state.counters["dense_int8_MiB"] = cells * static_cast<double>(cells) / (1024.0 * 1024.0);
  std::fprintf(stderr, "memory of a 200 m x 200 m explored map at 0.2 m: %.2f MiB (%zu tiles)\n",
               mib, grid.tileCount());
}

BENCHMARK(BM_GridInsertVlp16Scan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridInsertMovingRobot)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridInsertReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalMapExtraction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalMapExtractionReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoMapInsertVlp16Scan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoMapInsertDiscretized)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Memory200mExploredMap)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
