#include "lidar_active_slam/exploration/frontier_guide.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lidar_active_slam/nn/model_card.hpp"

namespace lidar_active_slam::exploration {

namespace {

/// Local-map cells at least this high are occupied (the pooling's occupied level).
constexpr float kOccupied = 0.75F;

/// The index of the path's point nearest to `at` (the first on ties); the path is not empty.
std::size_t nearestPoint(const std::vector<Point2>& path, const Pose2D& at) {
  std::size_t first = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d = std::hypot(path[i].x - at.x, path[i].y - at.y);
    if (d < nearest) {
      nearest = d;
      first = i;
    }
  }
  return first;
}

}  // namespace

void drawGuidePath(const std::vector<Point2>& path, const Pose2D& pose, int block,
                   mapping::LocalMap* map) {
  const int size = map->size;
  if (path.empty() || size <= 0 || block <= 0 || size % block != 0 || !(map->resolution > 0.0)) {
    return;
  }
  // From the path's point nearest the robot on: the part behind the robot is history.
  const std::size_t first = nearestPoint(path, pose);
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  const double res = map->resolution;
  const int blocks = size / block;
  std::vector<char> marked(static_cast<std::size_t>(blocks) * blocks, 0);
  const auto mark = [&](double wx, double wy) {
    const double dx = wx - pose.x;
    const double dy = wy - pose.y;
    const double forward = c * dx + s * dy;
    const double left = -s * dx + c * dy;
    // Pixel (r, c) is centred at forward = (size/2 - 0.5 - r) res, left = (size/2 - 0.5 - c) res.
    const double r = std::floor(size / 2.0 - forward / res);
    const double col = std::floor(size / 2.0 - left / res);
    if (r < 0.0 || col < 0.0 || r >= size || col >= size) return;
    const int br = static_cast<int>(r) / block;
    const int bc = static_cast<int>(col) / block;
    marked[static_cast<std::size_t>(br) * blocks + bc] = 1;
  };
  const double step = 0.5 * res;
  Point2 from{pose.x, pose.y};
  for (std::size_t i = first; i < path.size(); ++i) {
    const Point2& to = path[i];
    const double length = std::hypot(to.x - from.x, to.y - from.y);
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      mark(from.x + t * (to.x - from.x), from.y + t * (to.y - from.y));
    }
    from = to;
  }
  for (int br = 0; br < blocks; ++br) {
    for (int bc = 0; bc < blocks; ++bc) {
      if (!marked[static_cast<std::size_t>(br) * blocks + bc]) continue;
      for (int r = br * block; r < (br + 1) * block; ++r) {
        float* row = map->cells.data() + static_cast<std::size_t>(r) * size;
        for (int col = bc * block; col < (bc + 1) * block; ++col) {
          if (row[col] < kOccupied) row[col] = nn::kGuidePathValue;
        }
      }
    }
  }
}

void drawGuideBearing(const std::vector<Point2>& path, const Pose2D& sensor, float value, int width,
                      float* row, double near, double far) {
  if (path.empty() || width <= 0 || row == nullptr) return;
  const std::size_t first = nearestPoint(path, sensor);
  const auto mark = [&](double wx, double wy) {
    const double azimuth = std::atan2(wy - sensor.y, wx - sensor.x) - sensor.yaw;
    const int column = static_cast<int>(std::floor(0.5 * (1.0 - azimuth / M_PI) * width));
    for (int k = -1; k <= 1; ++k) row[(((column + k) % width) + width) % width] = value;
  };
  // Walk the path from its nearest point, sampling every 0.1 m between near and far.
  double along = 0.0;
  Point2 from{sensor.x, sensor.y};
  constexpr double kStep = 0.1;
  for (std::size_t i = first; i < path.size() && along <= far; ++i) {
    const Point2& to = path[i];
    const double length = std::hypot(to.x - from.x, to.y - from.y);
    const int n = std::max(1, static_cast<int>(std::ceil(length / kStep)));
    for (int k = 1; k <= n; ++k) {
      const double s = along + length * k / n;
      if (s < near || s > far) continue;
      const double t = static_cast<double>(k) / n;
      mark(from.x + t * (to.x - from.x), from.y + t * (to.y - from.y));
    }
    along += length;
    from = to;
  }
}

FrontierGuide::FrontierGuide(const FrontierExplorerConfig& config)
    : config_(config), explorer_(config) {}

void FrontierGuide::reset() {
  explorer_.reset();
  grid_.reset();
  decision_ = ExplorerDecision{};
}

const ExplorerDecision& FrontierGuide::update(double now, const Pose2D& pose,
                                              const mapping::OccupancyGrid2D& grid,
                                              const CellRect* changed,
                                              const std::vector<Point2>& scan_obstacles) {
  if (!grid_) {
    grid_ = std::make_unique<PlanningGrid>(grid.resolution(), config_.costmap);
    changed = nullptr;  // a new grid reads everything once
  }
  if (changed == nullptr) {
    grid_->refreshAll(grid);
  } else {
    grid_->refresh(grid, *changed);
  }
  decision_ = explorer_.decide(now, pose, *grid_, scan_obstacles);
  return decision_;
}

void FrontierGuide::draw(const Pose2D& pose, int block, mapping::LocalMap* map) const {
  const PlannedPath& plan = explorer_.plan();
  if (!plan.found || explorer_.done()) return;
  drawGuidePath(plan.points, pose, block, map);
}

}  // namespace lidar_active_slam::exploration

namespace lidar_active_slam::exploration {

void FrontierGuide::drawBearing(const Pose2D& sensor, float value, int width, float* row) const {
  const PlannedPath& plan = explorer_.plan();
  if (!plan.found || explorer_.done()) return;
  drawGuideBearing(plan.points, sensor, value, width, row);
}

}  // namespace lidar_active_slam::exploration
