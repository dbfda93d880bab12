#include "lidar_active_slam/mapping/scan_inserter.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "lidar_active_slam/common/fast_math.hpp"
#include "lidar_active_slam/mapping/ray_line.hpp"

namespace lidar_active_slam::mapping {

namespace {

constexpr std::uint8_t kRay = 1;
constexpr std::uint8_t kReturn = 2;
constexpr std::uint8_t kTail = 4;
constexpr int kTile = OccupancyGrid2D::kTileSize;
constexpr int kTileBits = OccupancyGrid2D::kTileBits;

std::int32_t cellOf(double coordinate, double resolution) {
  return floorToInt(coordinate / resolution);
}

}  // namespace

std::string checkOrigin(const ProjectionConfig& config, const SensorOrigin& origin) {
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.z) ||
      !std::isfinite(origin.ground_z)) {
    return "the sensor pose is not finite";
  }
  if (std::fabs(origin.x) > config.max_coordinate || std::fabs(origin.y) > config.max_coordinate) {
    std::ostringstream out;
    out << "the sensor pose (" << origin.x << ", " << origin.y << ") is beyond max_coordinate "
        << config.max_coordinate << " m";
    return out.str();
  }
  return "";
}

ScanInserter::ScanInserter(const ProjectionConfig& config, double grid_resolution)
    : config_(config), resolution_(grid_resolution), classifier_(config) {
  reach_ = static_cast<int>(std::ceil(config.max_range / grid_resolution)) + 2;
  window_tiles_ = (2 * reach_ + 1) / kTile + 2;
  window_side_ = window_tiles_ * kTile;
  window_.assign(static_cast<std::size_t>(window_side_) * window_side_, 0);
}

int protectedTailColumns(const ProjectionConfig& config, double resolution, double free_dx,
                         double free_dy, const RayLine& line) {
  if (!config.hasProtectedTail()) return 0;
  const double length = std::sqrt(free_dx * free_dx + free_dy * free_dy);
  if (length <= 0.0) return 0;
  const double tail = std::max(config.protected_tail_min, config.protected_tail_fraction * length);
  // The tail's extent along the major axis, in columns.
  const double major = std::max(std::fabs(free_dx), std::fabs(free_dy));
  const double columns = std::ceil(tail * major / length / resolution);
  return columns >= line.columns ? line.columns : static_cast<int>(columns);
}

void ScanInserter::traceFree(const RayLine& line, int tail_columns, std::int64_t sensor_index,
                             std::uint8_t* window) const {
  const std::int64_t side = window_side_;
  window[sensor_index + line.start_y * side + line.start_x] |= kRay;
  // The end cell belongs to the tail whenever there is one (a tail of 0 columns still ends there).
  window[sensor_index + line.end_y * side + line.end_x] |=
      config_.hasProtectedTail() ? kTail : kRay;
  const int body = line.columns - tail_columns;
  std::int64_t minor = line.minor;
  if (line.x_major) {
    std::int64_t column = sensor_index + line.first;
    for (int k = 0; k < line.columns; ++k) {
      window[column + RayLine::cellOf(minor) * side] |= k < body ? kRay : kTail;
      column += line.step;
      minor += line.slope;
    }
  } else {
    std::int64_t row = sensor_index + line.first * side;
    const std::int64_t row_step = line.step * side;
    for (int k = 0; k < line.columns; ++k) {
      window[row + RayLine::cellOf(minor)] |= k < body ? kRay : kTail;
      row += row_step;
      minor += line.slope;
    }
  }
}

InsertStats ScanInserter::insert(const std::vector<common::LidarPoint>& points,
                                 const SensorOrigin& origin, OccupancyGrid2D* grid) {
  InsertStats stats;
  stats.rejection = checkOrigin(config_, origin);
  if (!stats.rejection.empty()) {
    stats.accepted = false;
    stats.points = points.size();
    return stats;
  }
  classifier_.classify(points, origin, &classified_, &stats);
  if (classified_.empty()) return stats;

  const std::int32_t sensor_x = cellOf(origin.x, resolution_);
  const std::int32_t sensor_y = cellOf(origin.y, resolution_);
  const std::int32_t first_tile_x = (sensor_x - reach_) >> kTileBits;
  const std::int32_t first_tile_y = (sensor_y - reach_) >> kTileBits;
  const std::int32_t origin_x = first_tile_x * kTile;
  const std::int32_t origin_y = first_tile_y * kTile;
  std::uint8_t* window = window_.data();
  const auto window_index = [&](std::int32_t x, std::int32_t y) {
    return static_cast<std::int64_t>(y - origin_y) * window_side_ + (x - origin_x);
  };
  const std::int64_t start = window_index(sensor_x, sensor_y);

  // Returns: obstacle cells. Free rays: one per run of consecutive returns of one azimuth, to the
  // farthest free end of the run (every return's own ray when ray_merge_angle = 0).
  // Ray geometry in cells relative to the sensor's cell, exactly as insertScanReference does it.
  const double start_x = origin.x / resolution_ - sensor_x;
  const double start_y = origin.y / resolution_ - sensor_y;
  // Cells written, relative to the sensor's cell: the window is applied only inside this box.
  std::int32_t touched_x0 = 0;
  std::int32_t touched_y0 = 0;
  std::int32_t touched_x1 = 0;
  std::int32_t touched_y1 = 0;
  const auto touch = [&](std::int32_t x, std::int32_t y) {
    touched_x0 = std::min(touched_x0, x);
    touched_y0 = std::min(touched_y0, y);
    touched_x1 = std::max(touched_x1, x);
    touched_y1 = std::max(touched_y1, y);
  };
  const auto trace = [&](const ClassifiedPoint& c) {
    const RayLine line(start_x, start_y, (origin.x + c.free_dx) / resolution_ - sensor_x,
                       (origin.y + c.free_dy) / resolution_ - sensor_y);
    // A line stays in the box of its end cells (the start is the sensor's cell), give or take the
    // one cell its fixed-point minor coordinate can round across: the box is widened by one below.
    touch(line.end_x, line.end_y);
    traceFree(line, protectedTailColumns(config_, resolution_, c.free_dx, c.free_dy, line), start,
              window);
  };
  const bool merge = config_.ray_merge_angle > 0.0;
  const auto merge_angle = static_cast<float>(config_.ray_merge_angle);
  float run_azimuth = 0.0F;
  double run_reach = -1.0;
  std::size_t run_point = 0;
  for (std::size_t i = 0; i < classified_.size(); ++i) {
    const ClassifiedPoint& c = classified_[i];
    if (c.kind == PointKind::kObstacle) {
      const std::int32_t x = cellOf(origin.x + c.dx, resolution_);
      const std::int32_t y = cellOf(origin.y + c.dy, resolution_);
      touch(x - sensor_x, y - sensor_y);
      window[window_index(x, y)] |= kReturn;
    }
    if (!merge) {
      trace(c);
      continue;
    }
    const float azimuth = common::fastAtan2(static_cast<float>(c.dy), static_cast<float>(c.dx));
    const double reach = c.free_dx * c.free_dx + c.free_dy * c.free_dy;
    if (run_reach >= 0.0 && std::fabs(azimuth - run_azimuth) <= merge_angle) {
      if (reach > run_reach) {
        run_reach = reach;
        run_point = i;
      }
      continue;
    }
    if (run_reach >= 0.0) trace(classified_[run_point]);
    run_azimuth = azimuth;
    run_reach = reach;
    run_point = i;
  }
  if (run_reach >= 0.0) trace(classified_[run_point]);

  // Apply the window tile by tile, one hash lookup per touched tile, eight flags at a time, over
  // the tiles of the touched box only (in the same order as over the whole window, so tiles are
  // allocated in the same order): the rest of the window is all zero.
  const auto window_tile = [&](std::int32_t relative_cell, std::int32_t sensor_cell,
                               std::int32_t window_origin) {
    const std::int32_t tile = (sensor_cell + relative_cell - window_origin) >> kTileBits;
    return std::clamp(tile, 0, window_tiles_ - 1);
  };
  const int tile_x0 = window_tile(touched_x0 - 1, sensor_x, origin_x);
  const int tile_x1 = window_tile(touched_x1 + 1, sensor_x, origin_x);
  const int tile_y0 = window_tile(touched_y0 - 1, sensor_y, origin_y);
  const int tile_y1 = window_tile(touched_y1 + 1, sensor_y, origin_y);
  std::size_t occupied_cells = 0;
  std::size_t updated_cells = 0;
  constexpr std::uint64_t kLowBits = 0x0101010101010101ULL;
  for (int ty = tile_y0; ty <= tile_y1; ++ty) {
    for (int tx = tile_x0; tx <= tile_x1; ++tx) {
      OccupancyGrid2D::Tile* tile = nullptr;
      for (int row = 0; row < kTile; ++row) {
        std::uint8_t* flags =
            window + static_cast<std::int64_t>(ty * kTile + row) * window_side_ + tx * kTile;
        for (int word_index = 0; word_index < kTile / 8; ++word_index) {
          std::uint64_t word;
          std::memcpy(&word, flags + word_index * 8, sizeof(word));
          if (word == 0) continue;
          if (tile == nullptr) tile = grid->tile(first_tile_x + tx, first_tile_y + ty);
          std::memset(flags + word_index * 8, 0, sizeof(word));
          grid->applyFlags8(tile, (row << kTileBits) | (word_index * 8), word);
          // One bit per byte at bit 0: a multiply sums the bytes into the top byte.
          updated_cells += (((word | (word >> 1) | (word >> 2)) & kLowBits) * kLowBits) >> 56;
          occupied_cells += (((word >> 1) & kLowBits) * kLowBits) >> 56;
        }
      }
    }
  }
  stats.occupied_cells = occupied_cells;
  stats.free_cells = updated_cells - occupied_cells;
  return stats;
}

}  // namespace lidar_active_slam::mapping
