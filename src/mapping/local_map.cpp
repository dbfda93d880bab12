#include "lidar_active_slam/mapping/local_map.hpp"

#include <cmath>
#include <sstream>

namespace lidar_active_slam::mapping {

namespace {

constexpr float kValues[3] = {kLocalMapFree, kLocalMapUnknown, kLocalMapOccupied};

// World position of the centre of pixel (row, col): both extractors use exactly this arithmetic.
struct PixelGeometry {
  double x0, y0;          // centre of pixel (0, 0)
  double row_dx, row_dy;  // one row down = one cell backwards
  double col_dx, col_dy;  // one column right = one cell to the robot's right
  PixelGeometry(const RobotPose& pose, const LocalMapConfig& config) {
    const double c = std::cos(pose.yaw);
    const double s = std::sin(pose.yaw);
    const double half = (config.size / 2.0 - 0.5) * config.resolution;
    x0 = pose.x + c * half - s * half;
    y0 = pose.y + s * half + c * half;
    row_dx = -c * config.resolution;
    row_dy = -s * config.resolution;
    col_dx = s * config.resolution;
    col_dy = -c * config.resolution;
  }
  double x(int row, int col) const { return x0 + row * row_dx + col * col_dx; }
  double y(int row, int col) const { return y0 + row * row_dy + col * col_dy; }
};

double blockSize(const OccupancyGrid2D& grid) { return grid.resolution() * grid.config().pooling; }

}  // namespace

float localMapValue(CellState state) { return kValues[static_cast<int>(state)]; }

std::string LocalMapConfig::validate() const {
  std::ostringstream out;
  if (size < 2 || size > 4096 || size % 2 != 0) {
    out << "size = " << size << ": must be even, in [2, 4096]";
  } else if (!std::isfinite(resolution) || resolution <= 0.0 || resolution > 10.0) {
    out << "resolution = " << resolution << ": must be in (0, 10] m";
  }
  return out.str();
}

void extractLocalMap(const OccupancyGrid2D& grid, const RobotPose& pose,
                     const LocalMapConfig& config, LocalMap* out) {
  out->size = config.size;
  out->resolution = config.resolution;
  out->cells.resize(static_cast<std::size_t>(config.size) * config.size);
  const PixelGeometry geometry(pose, config);
  const double inverse_block = 1.0 / blockSize(grid);
  const int pooling = grid.config().pooling;
  const int blocks_per_tile = OccupancyGrid2D::kTileSize / pooling;
  int shift = 0;
  while ((1 << shift) < blocks_per_tile) ++shift;
  const std::int32_t mask = blocks_per_tile - 1;
  std::int32_t cached_x = 0;
  std::int32_t cached_y = 0;
  bool cached = false;
  const OccupancyGrid2D::Tile* tile = nullptr;
  float* cell = out->cells.data();
  for (int row = 0; row < config.size; ++row) {
    for (int col = 0; col < config.size; ++col) {
      const auto bx = static_cast<std::int32_t>(std::floor(geometry.x(row, col) * inverse_block));
      const auto by = static_cast<std::int32_t>(std::floor(geometry.y(row, col) * inverse_block));
      const std::int32_t tx = bx >> shift;
      const std::int32_t ty = by >> shift;
      if (!cached || tx != cached_x || ty != cached_y) {
        tile = grid.findTile(tx, ty);
        cached_x = tx;
        cached_y = ty;
        cached = true;
      }
      *cell++ =
          tile == nullptr
              ? kLocalMapUnknown
              : kValues[static_cast<int>(
                    tile->pooled[static_cast<std::size_t>(((by & mask) << shift) | (bx & mask))])];
    }
  }
}

void extractLocalMapReference(const OccupancyGrid2D& grid, const RobotPose& pose,
                              const LocalMapConfig& config, LocalMap* out) {
  out->size = config.size;
  out->resolution = config.resolution;
  out->cells.assign(static_cast<std::size_t>(config.size) * config.size, kLocalMapUnknown);
  const PixelGeometry geometry(pose, config);
  const double inverse_block = 1.0 / blockSize(grid);
  for (int row = 0; row < config.size; ++row) {
    for (int col = 0; col < config.size; ++col) {
      const auto bx = static_cast<std::int32_t>(std::floor(geometry.x(row, col) * inverse_block));
      const auto by = static_cast<std::int32_t>(std::floor(geometry.y(row, col) * inverse_block));
      out->cells[static_cast<std::size_t>(row * config.size + col)] =
          localMapValue(grid.pooledState(bx, by));
    }
  }
}

}  // namespace lidar_active_slam::mapping
