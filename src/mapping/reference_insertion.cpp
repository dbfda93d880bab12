// The plain version of ScanInserter::insert, kept as the oracle for its tests and benchmarks.
#include <cmath>
#include <set>
#include <utility>

#include "lidar_active_slam/mapping/ray_line.hpp"
#include "lidar_active_slam/mapping/scan_inserter.hpp"

namespace lidar_active_slam::mapping {

namespace {

using Cell = std::pair<std::int32_t, std::int32_t>;

// Every cell of the ray, each column computed on its own (no running sums): the body's into
// `body`, the protected tail's (the last `tail_columns` columns and, with a tail, the end cell)
// into `tail`.
void rayCells(const RayLine& line, bool has_tail, int tail_columns, std::int32_t sensor_x,
              std::int32_t sensor_y, std::set<Cell>* body, std::set<Cell>* tail) {
  body->insert({sensor_x + line.start_x, sensor_y + line.start_y});
  (has_tail ? tail : body)->insert({sensor_x + line.end_x, sensor_y + line.end_y});
  for (int k = 0; k < line.columns; ++k) {
    const std::int32_t major = line.first + k * line.step;
    const std::int32_t minor = RayLine::cellOf(line.minor + k * line.slope);
    std::set<Cell>* cells = k < line.columns - tail_columns ? body : tail;
    if (line.x_major) {
      cells->insert({sensor_x + major, sensor_y + minor});
    } else {
      cells->insert({sensor_x + minor, sensor_y + major});
    }
  }
}

std::int32_t cellOf(double coordinate, double resolution) {
  return floorToInt(coordinate / resolution);
}

}  // namespace

InsertStats insertScanReference(const ProjectionConfig& config,
                                const std::vector<common::LidarPoint>& points,
                                const SensorOrigin& origin, OccupancyGrid2D* grid) {
  InsertStats stats;
  stats.rejection = checkOrigin(config, origin);
  if (!stats.rejection.empty()) {
    stats.accepted = false;
    stats.points = points.size();
    return stats;
  }
  ScanClassifier classifier(config);
  std::vector<ClassifiedPoint> classified;
  classifier.classify(points, origin, &classified, &stats);
  const double r = grid->resolution();
  const std::int32_t sx = cellOf(origin.x, r);
  const std::int32_t sy = cellOf(origin.y, r);
  const bool has_tail = config.hasProtectedTail();
  std::set<Cell> body;
  std::set<Cell> tail;
  std::set<Cell> occupied;
  for (const ClassifiedPoint& c : classified) {
    const RayLine line(origin.x / r - sx, origin.y / r - sy, (origin.x + c.free_dx) / r - sx,
                       (origin.y + c.free_dy) / r - sy);
    rayCells(line, has_tail, protectedTailColumns(config, r, c.free_dx, c.free_dy, line), sx, sy,
             &body, &tail);
    if (c.kind == PointKind::kObstacle) {
      occupied.insert({cellOf(origin.x + c.dx, r), cellOf(origin.y + c.dy, r)});
    }
  }
  // A tail cell the map holds occupied before this scan keeps its value, unless a body passed it.
  std::set<Cell> free = body;
  for (const Cell& cell : tail) {
    if (body.count(cell) != 0) continue;
    free.insert(cell);
    if (grid->state({cell.first, cell.second}) == CellState::kOccupied) continue;
    body.insert(cell);
  }
  for (const Cell& cell : occupied) grid->update({cell.first, cell.second}, true);
  for (const Cell& cell : body) {
    if (occupied.count(cell) != 0) continue;
    grid->update({cell.first, cell.second}, false);
  }
  stats.occupied_cells = occupied.size();
  stats.free_cells = free.size();
  for (const Cell& cell : occupied) stats.free_cells -= free.count(cell);
  return stats;
}

}  // namespace lidar_active_slam::mapping
