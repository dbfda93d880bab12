#include "lidar_active_slam/exploration/frontier_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::exploration {

namespace {

// Neighbours: four straight, then four diagonal.
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
constexpr std::uint8_t kEscaping = 0x80;
constexpr std::uint32_t kStraight = 10;  // cost units of a free straight step
constexpr std::uint32_t kEscapeCost = 100;

// Cost of entering a cell (straight step), 0 when it cannot be entered at all.
std::uint32_t enterCost(const PlanningGrid& grid, int index, std::uint32_t unknown_base) {
  const PlanningGrid::State s = grid.state(index);
  if (s == PlanningGrid::kOccupied) return 0;
  const std::uint32_t base = s == PlanningGrid::kUnknown ? unknown_base : kStraight;
  if (base == 0) return 0;
  const std::uint8_t c = grid.cost(index);
  return base + (c == PlanningGrid::kLethal ? kEscapeCost : c);
}

/// Dial's algorithm (a bucket queue on integer costs) from `start`: Dijkstra with h = 0, A*
/// otherwise. `accept(index, cost)` returns true to stop at that settled cell. Returns it or -1.
template <typename Accept, typename Heuristic>
int search(const PlanningGrid& grid, int start, const FrontierPlannerConfig& config,
           SearchWorkspace* ws, Accept&& accept, Heuristic&& heuristic, std::size_t* expanded) {
  const std::uint32_t unknown_base =
      static_cast<std::uint32_t>(std::lround(kStraight * config.unknown_cost));
  const std::uint32_t max_enter = std::max(unknown_base, kStraight) + 254;
  const std::size_t bucket_count = (max_enter * 14) / 10 + 2 * kStraight + 2;
  if (ws->buckets.size() != bucket_count) ws->buckets.assign(bucket_count, {});
  for (auto& b : ws->buckets) b.clear();
  const std::uint32_t g = ws->generation;
  const int w = grid.width();
  const int h = grid.height();
  ws->visit[static_cast<std::size_t>(start)] = g;
  ws->cost[static_cast<std::size_t>(start)] = 0;
  ws->parent[static_cast<std::size_t>(start)] =
      grid.cost(start) == PlanningGrid::kLethal ? kEscaping : 0;
  std::uint64_t current = heuristic(start);
  ws->buckets[current % bucket_count].push_back(start);
  std::size_t pending = 1;
  *expanded = 0;
  while (pending > 0) {
    std::vector<int>& bucket = ws->buckets[current % bucket_count];
    if (bucket.empty()) {
      ++current;
      continue;
    }
    const int u = bucket.back();
    bucket.pop_back();
    --pending;
    const std::uint32_t cu = ws->cost[static_cast<std::size_t>(u)];
    if (cu + heuristic(u) != current) continue;  // a stale entry
    ++*expanded;
    if (accept(u, cu)) return u;
    const bool escaping = (ws->parent[static_cast<std::size_t>(u)] & kEscaping) != 0;
    const int ux = u % w;
    const int uy = u / w;
    bool open[4] = {false, false, false, false};  // straight neighbours passable (for corners)
    for (int k = 0; k < 8; ++k) {
      const int vx = ux + kDx[k];
      const int vy = uy + kDy[k];
      if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
      const int v = vy * w + vx;
      if (k >= 4) {
        const int kx = kDx[k] > 0 ? 0 : 1;
        const int ky = kDy[k] > 0 ? 2 : 3;
        if (!open[kx] || !open[ky]) continue;  // no corner cutting
      }
      const std::uint32_t enter = enterCost(grid, v, unknown_base);
      const bool lethal = grid.cost(v) == PlanningGrid::kLethal;
      const bool passable = enter != 0 && (!lethal || escaping);
      if (k < 4) open[k] = passable;
      if (!passable) continue;
      const std::uint32_t step = k < 4 ? enter : (enter * 14 + 5) / 10;
      const std::uint32_t cv = cu + step;
      const auto vi = static_cast<std::size_t>(v);
      if (ws->visit[vi] == g && ws->cost[vi] <= cv) continue;
      ws->visit[vi] = g;
      ws->cost[vi] = cv;
      ws->parent[vi] = static_cast<std::uint8_t>(k | (escaping && lethal ? kEscaping : 0));
      ws->buckets[(cv + heuristic(v)) % bucket_count].push_back(v);
      ++pending;
    }
  }
  return -1;
}

PlannedPath tracePath(const PlanningGrid& grid, const SearchWorkspace& ws, int start, int goal) {
  PlannedPath out;
  out.found = true;
  const int w = grid.width();
  std::vector<int> cells;
  for (int v = goal; v != start;) {
    cells.push_back(v);
    const int k = ws.parent[static_cast<std::size_t>(v)] & 0x7;
    v -= kDy[k] * w + kDx[k];
  }
  cells.push_back(start);
  std::reverse(cells.begin(), cells.end());
  // Keep the cells where the direction changes.
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0 && i + 1 < cells.size() && cells[i] - cells[i - 1] == cells[i + 1] - cells[i]) {
      continue;
    }
    const int c = cells[i];
    out.points.push_back(grid.centreOf(grid.originX() + c % w, grid.originY() + c / w));
  }
  for (std::size_t i = 1; i < out.points.size(); ++i) {
    out.length +=
        std::hypot(out.points[i].x - out.points[i - 1].x, out.points[i].y - out.points[i - 1].y);
  }
  out.goal = out.points.back();
  return out;
}

// The robot's cell as a window index, or -1 with the reason.
int startIndex(const PlanningGrid& grid, double x, double y, std::string* why) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    *why = "the robot pose is not finite";
    return -1;
  }
  const mapping::CellIndex c = grid.cellOf(x, y);
  if (!grid.contains(c.x, c.y)) {
    *why = "the robot is outside the map";
    return -1;
  }
  return grid.indexOf(c.x, c.y);
}

}  // namespace

std::string FrontierPlannerConfig::validate() const {
  if (!std::isfinite(min_frontier_size) || min_frontier_size < 0.0) {
    return common::badValue("min_frontier_size", min_frontier_size, "must be >= 0 m");
  }
  if (!std::isfinite(potential_scale) || potential_scale < 0.0) {
    return common::badValue("potential_scale", potential_scale, "must be >= 0");
  }
  if (!std::isfinite(min_unknown_area) || min_unknown_area < 0.0 || min_unknown_area > 1.0e4) {
    return common::badValue("min_unknown_area", min_unknown_area, "must be in [0, 1e4] m^2");
  }
  if (!std::isfinite(gain_scale) || gain_scale < 0.0) {
    return common::badValue("gain_scale", gain_scale, "must be >= 0");
  }
  if (potential_scale == 0.0 && gain_scale == 0.0) {
    return "potential_scale and gain_scale are both 0: every frontier would cost the same";
  }
  if (!std::isfinite(unknown_cost) || unknown_cost < 0.0 || unknown_cost > 20.0 ||
      (unknown_cost > 0.0 && unknown_cost < 1.0)) {
    return common::badValue("unknown_cost", unknown_cost, "must be 0 (never) or in [1, 20]");
  }
  if (std::isnan(bounds_min_x) || std::isnan(bounds_max_x) || !(bounds_min_x < bounds_max_x)) {
    return common::badValue("bounds_max_x", bounds_max_x, "must be above bounds_min_x");
  }
  if (std::isnan(bounds_min_y) || std::isnan(bounds_max_y) || !(bounds_min_y < bounds_max_y)) {
    return common::badValue("bounds_max_y", bounds_max_y, "must be above bounds_min_y");
  }
  if (!std::isfinite(min_goal_distance) || min_goal_distance < 0.0) {
    return common::badValue("min_goal_distance", min_goal_distance, "must be >= 0 m");
  }
  if (!std::isfinite(blacklist_radius) || blacklist_radius < 0.0) {
    return common::badValue("blacklist_radius", blacklist_radius, "must be >= 0 m");
  }
  if (!std::isfinite(goal_hysteresis) || goal_hysteresis < 1.0 || goal_hysteresis > 100.0) {
    return common::badValue("goal_hysteresis", goal_hysteresis, "must be in [1, 100]");
  }
  if (!std::isfinite(goal_commit_radius) || goal_commit_radius < 0.0) {
    return common::badValue("goal_commit_radius", goal_commit_radius, "must be >= 0 m");
  }
  return "";
}

void SearchWorkspace::prepare(std::size_t cells) {
  if (cost.size() != cells) {
    cost.assign(cells, 0);
    visit.assign(cells, 0);
    parent.assign(cells, 0);
    label.assign(cells, -1);
    label_visit.assign(cells, 0);
    generation = 0;
    pocket_visit.assign(cells, 0);
    pocket_generation = 0;
  }
  ++generation;
}

int maxPocketCells(const FrontierPlannerConfig& config, double resolution) {
  return static_cast<int>(std::ceil(config.min_unknown_area / (resolution * resolution) - 1e-9));
}

bool enclosedUnknownPocket(const PlanningGrid& grid, const std::vector<int>& frontier_cells,
                           int max_cells, SearchWorkspace* ws) {
  const int w = grid.width();
  const int h = grid.height();
  if (ws->pocket_visit.size() != static_cast<std::size_t>(w) * h) {
    ws->pocket_visit.assign(static_cast<std::size_t>(w) * h, 0);
    ws->pocket_generation = 0;
  }
  if (++ws->pocket_generation == 0) {  // wrapped: old marks could match again
    std::fill(ws->pocket_visit.begin(), ws->pocket_visit.end(), 0);
    ws->pocket_generation = 1;
  }
  const std::uint32_t g = ws->pocket_generation;
  std::vector<int>& queue = ws->pocket_queue;
  queue.clear();
  // Breadth-first over the unknown cells, from the frontier cells' unknown neighbours.
  const auto expand = [&](int u) {
    const int ux = u % w;
    const int uy = u / w;
    for (int k = 0; k < 8; ++k) {
      const int vx = ux + kDx[k];
      const int vy = uy + kDy[k];
      if (vx < 0 || vy < 0 || vx >= w || vy >= h) return false;  // the edge: open
      const int v = vy * w + vx;
      const auto vi = static_cast<std::size_t>(v);
      if (grid.state(v) != PlanningGrid::kUnknown || ws->pocket_visit[vi] == g) continue;
      ws->pocket_visit[vi] = g;
      queue.push_back(v);
      if (static_cast<int>(queue.size()) >= max_cells) return false;  // large enough: open
    }
    return true;
  };
  for (const int u : frontier_cells) {
    if (!expand(u)) return false;
  }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    if (!expand(queue[q])) return false;
  }
  return true;
}

std::vector<FrontierCluster> findFrontierClusters(const PlanningGrid& grid, int min_cells,
                                                  const std::vector<Point2>& blacklist,
                                                  double blacklist_radius, SearchWorkspace* ws,
                                                  int max_pocket_cells) {
  ws->prepare(static_cast<std::size_t>(grid.width()) * grid.height());
  const std::uint32_t g = ws->generation;
  std::vector<FrontierCluster> clusters;
  const int w = grid.width();
  const int h = grid.height();
  const int blocks_x = w / PlanningGrid::kTile;
  const double r2 = blacklist_radius * blacklist_radius;
  const std::vector<std::int32_t>& blocks = grid.frontierBlocks();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b] == 0) continue;
    const int bx = static_cast<int>(b) % blocks_x * PlanningGrid::kTile;
    const int by = static_cast<int>(b) / blocks_x * PlanningGrid::kTile;
    for (int y = by; y < by + PlanningGrid::kTile; ++y) {
      for (int x = bx; x < bx + PlanningGrid::kTile; ++x) {
        const int seed = y * w + x;
        if (!grid.frontier(seed) || ws->label_visit[static_cast<std::size_t>(seed)] == g) continue;
        // Breadth-first over 8-connected frontier cells.
        ws->queue.clear();
        ws->queue.push_back(seed);
        ws->label_visit[static_cast<std::size_t>(seed)] = g;
        FrontierCluster cluster;
        double sx = 0.0;
        double sy = 0.0;
        for (std::size_t q = 0; q < ws->queue.size(); ++q) {
          const int u = ws->queue[q];
          const int ux = u % w;
          const int uy = u / w;
          const Point2 p = grid.centreOf(grid.originX() + ux, grid.originY() + uy);
          sx += p.x;
          sy += p.y;
          for (const Point2& bad : blacklist) {
            const double dx = p.x - bad.x;
            const double dy = p.y - bad.y;
            if (dx * dx + dy * dy <= r2) cluster.blacklisted = true;
          }
          for (int k = 0; k < 8; ++k) {
            const int vx = ux + kDx[k];
            const int vy = uy + kDy[k];
            if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
            const int v = vy * w + vx;
            if (!grid.frontier(v) || ws->label_visit[static_cast<std::size_t>(v)] == g) continue;
            ws->label_visit[static_cast<std::size_t>(v)] = g;
            ws->queue.push_back(v);
          }
        }
        cluster.cells = static_cast<int>(ws->queue.size());
        cluster.centroid = {sx / cluster.cells, sy / cluster.cells};
        int id = -1;
        if (cluster.cells >= min_cells &&
            (max_pocket_cells <= 0 ||
             !enclosedUnknownPocket(grid, ws->queue, max_pocket_cells, ws))) {
          id = static_cast<int>(clusters.size());
          clusters.push_back(cluster);
        }
        for (const int u : ws->queue) ws->label[static_cast<std::size_t>(u)] = id;
      }
    }
  }
  return clusters;
}

PlannedPath planToFrontier(const PlanningGrid& grid, const Pose2D& robot,
                           const FrontierPlannerConfig& config,
                           const std::vector<Point2>& blacklist, SearchWorkspace* ws,
                           const Point2* current_goal) {
  PlannedPath none;
  const int start = startIndex(grid, robot.x, robot.y, &none.reason);
  if (start < 0) return none;
  const int min_cells =
      std::max(1, static_cast<int>(std::ceil(config.min_frontier_size / grid.resolution() - 1e-9)));
  const int max_pocket_cells = maxPocketCells(config, grid.resolution());
  std::vector<FrontierCluster> clusters = findFrontierClusters(
      grid, min_cells, blacklist, config.blacklist_radius, ws, max_pocket_cells);
  int usable = 0;
  double largest = 0.0;
  for (FrontierCluster& c : clusters) {
    c.outside = !(c.centroid.x >= config.bounds_min_x && c.centroid.x <= config.bounds_max_x &&
                  c.centroid.y >= config.bounds_min_y && c.centroid.y <= config.bounds_max_y);
    if (c.outside) continue;
    if (c.blacklisted) {
      ++none.blacklisted;
      continue;
    }
    ++usable;
    largest = std::max(largest, c.cells * grid.resolution());
  }
  none.clusters = usable;
  if (usable == 0) {
    const bool all_outside = std::all_of(clusters.begin(), clusters.end(),
                                         [](const FrontierCluster& c) { return c.outside; });
    none.reason = all_outside ? "no frontier left" : "every frontier is blacklisted";
    return none;
  }
  // Path cost in metres: cost units / 10 per cell.
  const double metres_per_unit = grid.resolution() / kStraight;
  const auto min_goal_units =
      static_cast<std::uint32_t>(config.min_goal_distance / metres_per_unit);
  double best = std::numeric_limits<double>::infinity();
  int best_cell = -1;
  int best_cells = 0;
  const std::uint32_t g = ws->generation;
  // Committed cells (near the current goal) pay their path cost, others goal_hysteresis times it.
  const bool committed_search = current_goal != nullptr && config.goal_hysteresis > 1.0;
  const double commit_r2 = config.goal_commit_radius * config.goal_commit_radius;
  const auto accept = [&](int u, std::uint32_t cost) {
    const double potential = config.potential_scale * cost * metres_per_unit;
    // No cluster reached from here on can beat the best one found (committed cells pay the
    // least, so they bound what is left).
    if (best_cell >= 0 && potential - config.gain_scale * largest >= best) return true;
    if (cost < min_goal_units || !grid.frontier(u)) return false;
    const auto ui = static_cast<std::size_t>(u);
    if (ws->label_visit[ui] != g || ws->label[ui] < 0) return false;
    const FrontierCluster& c = clusters[static_cast<std::size_t>(ws->label[ui])];
    if (c.blacklisted || c.outside) return false;
    bool committed = true;
    if (committed_search) {
      const int w = grid.width();
      const Point2 p = grid.centreOf(grid.originX() + u % w, grid.originY() + u / w);
      const double dx = p.x - current_goal->x;
      const double dy = p.y - current_goal->y;
      committed = dx * dx + dy * dy <= commit_r2;
    }
    const double weight = committed ? 1.0 : config.goal_hysteresis;
    const double objective = weight * potential - config.gain_scale * c.cells * grid.resolution();
    if (objective < best) {
      best = objective;
      best_cell = u;
      best_cells = c.cells;
    }
    // The plain nearest frontier: the first one reached wins, unless a committed one farther on
    // may still beat it.
    return config.gain_scale == 0.0 && committed;
  };
  std::size_t expanded = 0;
  search(
      grid, start, config, ws, accept, [](int) { return std::uint32_t{0}; }, &expanded);
  if (best_cell < 0) {
    none.reason = "no frontier is reachable";
    none.expanded = expanded;
    return none;
  }
  PlannedPath out = tracePath(grid, *ws, start, best_cell);
  out.cost = best;
  out.path_cost = ws->cost[static_cast<std::size_t>(best_cell)] * metres_per_unit;
  out.goal_cells = best_cells;
  out.clusters = usable;
  out.expanded = expanded;
  return out;
}

PlannedPath planPath(const PlanningGrid& grid, const Point2& start, const Point2& goal,
                     const FrontierPlannerConfig& config, SearchWorkspace* ws, double max_cost) {
  PlannedPath none;
  ws->prepare(static_cast<std::size_t>(grid.width()) * grid.height());
  const int s = startIndex(grid, start.x, start.y, &none.reason);
  if (s < 0) return none;
  std::string why;
  const int t = startIndex(grid, goal.x, goal.y, &why);
  if (t < 0) {
    none.reason = "the goal is outside the map";
    return none;
  }
  const int w = grid.width();
  const int tx = t % w;
  const int ty = t / w;
  const auto octile = [&](int v) {
    const auto dx = static_cast<std::uint32_t>(std::abs(v % w - tx));
    const auto dy = static_cast<std::uint32_t>(std::abs(v / w - ty));
    return kStraight * std::max(dx, dy) + 4 * std::min(dx, dy);
  };
  if (t != s &&
      (grid.state(t) == PlanningGrid::kOccupied || grid.cost(t) == PlanningGrid::kLethal)) {
    none.reason = "the goal is not reachable (in the lethal zone)";
    return none;
  }
  // Cost units per metre of path cost: a free straight step of one cell costs kStraight.
  const double units = max_cost * kStraight / grid.resolution();
  const std::uint32_t limit = !(units < 4.0e9) ? std::numeric_limits<std::uint32_t>::max()
                                               : static_cast<std::uint32_t>(std::max(0.0, units));
  std::size_t expanded = 0;
  const int reached = search(
      grid, s, config, ws, [t, limit](int u, std::uint32_t cost) { return u == t || cost > limit; },
      octile, &expanded);
  if (reached != t) {
    none.reason = reached < 0 ? "the goal is not reachable" : "the goal costs more than the bound";
    none.expanded = expanded;
    return none;
  }
  PlannedPath out = tracePath(grid, *ws, s, t);
  out.cost = ws->cost[static_cast<std::size_t>(t)] * grid.resolution() / kStraight;
  out.path_cost = out.cost;
  out.expanded = expanded;
  return out;
}

}  // namespace lidar_active_slam::exploration
