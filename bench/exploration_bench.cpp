// The frontier planner on a 200 x 200 m map at 0.2 m (1000 x 1000 cells of a procedural world's
// ground truth), one core: the nearest frontier by Dial's Dijkstra (ours) against the same search
// with a binary heap (std::priority_queue, the textbook twin), the incremental refresh of the area
// one scan touched, and the headless evaluation on the env-1 world (sim seconds per wall second).
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <random>

#include "lidar_active_slam/exploration/action_mask.hpp"
#include "lidar_active_slam/exploration/frontier_planner.hpp"
#include "lidar_active_slam/exploration/headless_exploration.hpp"
#include "lidar_active_slam/exploration/safety_filter.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/lidar_ray_caster.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

namespace {

namespace ex = lidar_active_slam::exploration;
namespace sim = lidar_active_slam::sim;

struct Scenario {
  std::unique_ptr<ex::PlanningGrid> grid;
  ex::Pose2D robot;
};

const sim::GroundTruthMap& truth200() {
  static const sim::GroundTruthMap truth = [] {
    sim::ProceduralWorldConfig config;
    config.size_x = 200.0;
    config.size_y = 200.0;
    config.seed = 7;
    const sim::World world = sim::generateProceduralWorld(config);
    sim::GroundTruthMapConfig gt;
    gt.resolution = 0.2;
    gt.sensor_range = 1.0;  // only the occupancy is used
    gt.visibility_rays = 8;
    return sim::computeGroundTruthMap(world, *world.start, gt);
  }();
  return truth;
}

// The world's ground truth as the map, known where `known(x, y)` (metres) says so.
Scenario makeScenario(const std::function<bool(double, double)>& known, double rx, double ry) {
  const sim::GroundTruthMap& t = truth200();
  Scenario s;
  s.grid = std::make_unique<ex::PlanningGrid>(0.2, ex::CostmapConfig{});
  for (int y = 0; y < t.height; ++y) {
    for (int x = 0; x < t.width; ++x) {
      const double wx = t.origin_x + (x + 0.5) * t.resolution;
      const double wy = t.origin_y + (y + 0.5) * t.resolution;
      const auto c = s.grid->cellOf(wx, wy);
      const bool occupied = t.occupancy[static_cast<std::size_t>(y) * t.width + x] != 0;
      s.grid->setState(c.x, c.y,
                       !known(wx, wy)
                           ? ex::PlanningGrid::kUnknown
                           : (occupied ? ex::PlanningGrid::kOccupied : ex::PlanningGrid::kFree));
    }
  }
  s.grid->settle();
  // The robot on the free cell nearest (rx, ry) that is not lethal.
  double best = std::numeric_limits<double>::infinity();
  for (int dy = -50; dy <= 50; ++dy) {
    for (int dx = -50; dx <= 50; ++dx) {
      const auto c = s.grid->cellOf(rx, ry);
      const int cx = c.x + dx;
      const int cy = c.y + dy;
      if (!s.grid->contains(cx, cy)) continue;
      const int i = s.grid->indexOf(cx, cy);
      if (s.grid->state(i) != ex::PlanningGrid::kFree || s.grid->cost(i) != 0) continue;
      if (std::hypot(dx, dy) < best) {
        best = std::hypot(dx, dy);
        const ex::Point2 p = s.grid->centreOf(cx, cy);
        s.robot = {p.x, p.y, 0.0};
      }
    }
  }
  return s;
}

// Mid-exploration: the west half known, the robot 50 m west of the frontier.
const Scenario& halfKnown() {
  static const Scenario s = makeScenario([](double x, double) { return x < 0.0; }, -50.0, 0.0);
  return s;
}

// Nearly done: all known but a 10 x 10 m patch in the far corner (the search crosses the map).
const Scenario& farCorner() {
  static const Scenario s =
      makeScenario([](double x, double y) { return !(x > 85.0 && y > 85.0); }, -80.0, -80.0);
  return s;
}

void runPlanner(benchmark::State& state, const Scenario& s) {
  ex::FrontierPlannerConfig config;
  ex::SearchWorkspace ws;
  ex::PlannedPath p;
  for (auto _ : state) {
    p = ex::planToFrontier(*s.grid, s.robot, config, {}, &ws);
    benchmark::DoNotOptimize(p.points.data());
  }
  state.counters["found"] = p.found ? 1 : 0;
  state.counters["path_m"] = p.length;
  state.counters["cost_m"] = p.cost;
  state.counters["settled_cells"] = static_cast<double>(p.expanded);
  state.counters["map_cells"] = static_cast<double>(s.grid->width()) * s.grid->height();
}

void BM_NearestFrontier200m_HalfKnown(benchmark::State& state) { runPlanner(state, halfKnown()); }
void BM_NearestFrontier200m_FarCorner(benchmark::State& state) { runPlanner(state, farCorner()); }

// The textbook twin: Dijkstra with a binary heap over the same costs, stopping at the first
// frontier cell of a large enough cluster (clusters found by the library, as above).
void runHeapReference(benchmark::State& state, const Scenario& s) {
  const ex::PlanningGrid& g = *s.grid;
  ex::FrontierPlannerConfig config;
  ex::SearchWorkspace ws;
  const int w = g.width();
  const int h = g.height();
  std::vector<std::uint32_t> dist(static_cast<std::size_t>(w) * h);
  double found_cost = 0.0;
  for (auto _ : state) {
    const auto clusters = ex::findFrontierClusters(g, 3, {}, 1.0, &ws);
    benchmark::DoNotOptimize(clusters.data());
    std::fill(dist.begin(), dist.end(), std::numeric_limits<std::uint32_t>::max());
    using Item = std::pair<std::uint32_t, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    const auto c = g.cellOf(s.robot.x, s.robot.y);
    const int start = g.indexOf(c.x, c.y);
    dist[static_cast<std::size_t>(start)] = 0;
    q.push({0, start});
    while (!q.empty()) {
      const auto [d, u] = q.top();
      q.pop();
      if (d != dist[static_cast<std::size_t>(u)]) continue;
      if (g.frontier(u) && ws.label[static_cast<std::size_t>(u)] >= 0 && d >= 30) {
        found_cost = d * 0.02;
        break;
      }
      const int ux = u % w;
      const int uy = u / w;
      for (int k = 0; k < 8; ++k) {
        static const int kx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
        static const int ky[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        const int vx = ux + kx[k];
        const int vy = uy + ky[k];
        if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
        const int v = vy * w + vx;
        if (g.state(v) == ex::PlanningGrid::kOccupied || g.cost(v) == ex::PlanningGrid::kLethal) {
          continue;
        }
        const std::uint32_t enter =
            (g.state(v) == ex::PlanningGrid::kUnknown ? 20U : 10U) + g.cost(v);
        const std::uint32_t step = k < 4 ? enter : (enter * 14 + 5) / 10;
        if (d + step < dist[static_cast<std::size_t>(v)]) {
          dist[static_cast<std::size_t>(v)] = d + step;
          q.push({d + step, v});
        }
      }
    }
  }
  state.counters["cost_m"] = found_cost;
}

void BM_HeapDijkstraReference200m_HalfKnown(benchmark::State& state) {
  runHeapReference(state, halfKnown());
}
void BM_HeapDijkstraReference200m_FarCorner(benchmark::State& state) {
  runHeapReference(state, farCorner());
}

// What one scan costs the planner's map: a 60 x 60 m rectangle re-read from the mapping grid,
// costs and frontier flags recomputed there.
void BM_RefreshScanArea60m(benchmark::State& state) {
  lidar_active_slam::mapping::OccupancyGridConfig config;
  lidar_active_slam::mapping::OccupancyGrid2D grid(config);
  const sim::GroundTruthMap& t = truth200();
  for (int y = 0; y < t.height; ++y) {
    for (int x = 0; x < t.width; ++x) {
      const double wx = t.origin_x + (x + 0.5) * t.resolution;
      const double wy = t.origin_y + (y + 0.5) * t.resolution;
      if (std::fabs(wx) > 60.0 || std::fabs(wy) > 60.0) continue;
      const bool occupied = t.occupancy[static_cast<std::size_t>(y) * t.width + x] != 0;
      for (int n = 0; n < 3; ++n) grid.update(grid.cellOf(wx, wy), occupied);
    }
  }
  ex::PlanningGrid planning(0.2, ex::CostmapConfig{});
  planning.refreshAll(grid);
  const ex::CellRect rect{-150, -150, 149, 149};
  bool flip = false;
  for (auto _ : state) {
    // Change a wall in the middle so that the refresh has real work (and undo it next time).
    for (int x = -20; x < 20; ++x) grid.update({x, 0}, !flip);
    flip = !flip;
    planning.refresh(grid, rect);
    benchmark::DoNotOptimize(planning.frontierCells());
  }
  state.counters["cells"] = 300.0 * 300.0;
}

// The evaluate loop on env-1 (85 x 64 m): full VLP-16 simulation, mapping, planning and following
// for 20 s of sim time per iteration; sim_x_real is sim seconds per wall second.
void BM_EvaluateEnv1(benchmark::State& state) {
  sim::WorldSource source;
  source.type = "sdf";
  source.file = std::string(LAS_SOURCE_DIR) + "/worlds/env-1.world";
  static const std::shared_ptr<const sim::World> world = sim::loadWorld(source);
  lidar_active_slam::mapping::OccupancyMapperConfig mapper;
  mapper.octomap.enabled = false;
  static ex::HeadlessExploration env(sim::SimConfig{}, mapper);
  ex::FrontierAgent agent{ex::FrontierExplorerConfig{}};
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    env.reset(world, sim::Pose2{-13.8707, 0.0, -2.72881}, 1, 0.0);
    state.ResumeTiming();
    ex::RunRecord record;
    ex::EpisodeOptions options;
    options.time_limit = 20.0;
    const std::clock_t cpu_start = std::clock();
    const ex::EpisodeResult r = ex::runEpisode(&env, &agent, options, &record);
    cpu_seconds += static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    sim_seconds += r.time;
    wall_seconds += r.wall_s;
  }
  state.counters["sim_x_real"] = wall_seconds > 0.0 ? sim_seconds / wall_seconds : 0.0;
  // Issue 11's measure: sim seconds per CPU second of the process (>= 20; make bench's table
  // checks the CPU time against 1000 ms for these 20 s).
  state.counters["sim_per_cpu_s"] = cpu_seconds > 0.0 ? sim_seconds / cpu_seconds : 0.0;
}

}  // namespace

// policy_node's mask that follows the safety filter, every decision: the compact card's 81
// actions checked against a full VLP-16 scan (28,800 rays) in the 22 m procedural world of seed
// 3 (make demo's), from its start. Reference: limit() on each action, as the filter would;
// ours: keepsAtLeast, the same verdict over the shorter path (test
// KeepsAtLeastGivesLimitsVerdictOverAShorterPath).
const ex::SafetyFilter& filterInDemoWorld() {
  static const ex::SafetyFilter filter = [] {
    sim::ProceduralWorldConfig config;
    config.size_x = 22.0;
    config.size_y = 22.0;
    config.seed = 3;
    const sim::World world = sim::generateProceduralWorld(config);
    const sim::RayScene scene(world, 32);
    sim::LidarRayCaster lidar{sim::LidarConfig{}};
    const sim::Pose2 start = *world.start;
    const Eigen::Isometry3f sensor(
        Eigen::Translation3f(static_cast<float>(start.x), static_cast<float>(start.y), 0.32F) *
        Eigen::AngleAxisf(static_cast<float>(start.yaw), Eigen::Vector3f::UnitZ()));
    const std::vector<Eigen::Isometry3f, Eigen::aligned_allocator<Eigen::Isometry3f>> poses(1,
                                                                                            sensor);
    std::mt19937_64 rng(1);
    lidar_active_slam::common::LidarScan scan = lidar.emptyScan(0.0);
    for (int firing = 0; firing < lidar.firings(); ++firing) {
      lidar.castFirings(scene, poses.data(), firing, 1, &rng, &scan);
    }
    ex::SafetyFilter f{ex::SafetyFilterConfig{}};
    f.setScan(scan);
    return f;
  }();
  return filter;
}

const std::vector<double> kMaskLinear = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 1.8};
const std::vector<double> kMaskAngular = {-1.047, -0.785, -0.524, -0.262, 0.0,
                                          0.262,  0.524,  0.785,  1.047};

void BM_SafetyMaskCompact81(benchmark::State& state) {
  const ex::SafetyFilter& filter = filterInDemoWorld();
  std::vector<std::uint8_t> allowed;
  int masked = 0;
  for (auto _ : state) {
    allowed.assign(81, 1);
    masked = ex::maskWhatTheFilterLimits(filter, kMaskLinear, kMaskAngular, 0.5, &allowed);
    benchmark::DoNotOptimize(allowed.data());
  }
  state.counters["masked"] = masked;
  state.counters["obstacle_points"] = static_cast<double>(filter.obstacleCount());
}

void BM_SafetyMaskCompact81_LimitReference(benchmark::State& state) {
  const ex::SafetyFilter& filter = filterInDemoWorld();
  int masked = 0;
  for (auto _ : state) {
    masked = 0;
    for (double v : kMaskLinear) {
      for (double w : kMaskAngular) {
        const ex::SafeCommand safe = filter.limit(v, w);
        masked += (safe.stopped || (safe.limited && safe.scale < 0.5)) ? 1 : 0;
      }
    }
    benchmark::DoNotOptimize(masked);
  }
  state.counters["masked"] = masked;
}

BENCHMARK(BM_NearestFrontier200m_HalfKnown)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeapDijkstraReference200m_HalfKnown)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NearestFrontier200m_FarCorner)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeapDijkstraReference200m_FarCorner)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RefreshScanArea60m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SafetyMaskCompact81)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SafetyMaskCompact81_LimitReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluateEnv1)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
