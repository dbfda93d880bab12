#include "lidar_active_slam/mapping/map_server_io.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::mapping {

MapServerMap toMapServerMap(const OccupancyGrid2D& grid) {
  MapServerMap map;
  map.resolution = grid.resolution();
  CellIndex min_cell;
  CellIndex max_cell;
  if (!grid.bounds(&min_cell, &max_cell)) return map;
  map.width = max_cell.x - min_cell.x + 1;
  map.height = max_cell.y - min_cell.y + 1;
  map.origin_x = min_cell.x * grid.resolution();
  map.origin_y = min_cell.y * grid.resolution();
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, CellState::kUnknown);
  constexpr int kSize = OccupancyGrid2D::kTileSize;
  grid.forEachTile([&](const OccupancyGrid2D::Tile& tile) {
    const int x0 = tile.tile_x * kSize - min_cell.x;
    const int y0 = tile.tile_y * kSize - min_cell.y;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        map.cells[static_cast<std::size_t>((y0 + y) * map.width + x0 + x)] =
            grid.stateOf(tile.log_odds[static_cast<std::size_t>(y * kSize + x)]);
      }
    }
  });
  return map;
}

void loadIntoGrid(const MapServerMap& map, OccupancyGrid2D* grid) {
  if (std::fabs(map.resolution - grid->resolution()) > 1e-9 * grid->resolution()) {
    throw std::invalid_argument("map resolution " + std::to_string(map.resolution) +
                                " differs from the grid's " + std::to_string(grid->resolution()));
  }
  if (map.origin_yaw != 0.0) throw std::invalid_argument("rotated maps are not supported");
  const CellIndex corner =
      grid->cellOf(map.origin_x + 0.5 * map.resolution, map.origin_y + 0.5 * map.resolution);
  const float free = logOddsOf(grid->config().min_probability);
  const float occupied = logOddsOf(grid->config().max_probability);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const CellState state = map.at(x, y);
      if (state == CellState::kUnknown) continue;
      grid->setLogOdds({corner.x + x, corner.y + y}, state == CellState::kFree ? free : occupied);
    }
  }
}

double freeArea(const MapServerMap& map) {
  std::size_t free = 0;
  for (const CellState s : map.cells) free += s == CellState::kFree;
  return static_cast<double>(free) * map.resolution * map.resolution;
}

std::shared_ptr<const ExplorableRegion> explorableRegionOf(const MapServerMap& map,
                                                           double grid_resolution) {
  if (!(grid_resolution > 0.0) || !std::isfinite(grid_resolution)) {
    throw std::invalid_argument("explorable region: grid resolution " +
                                std::to_string(grid_resolution) + " must be > 0");
  }
  if (map.origin_yaw != 0.0) {
    throw std::invalid_argument("explorable region: the map is rotated (origin yaw " +
                                std::to_string(map.origin_yaw) + ")");
  }
  auto region = std::make_shared<ExplorableRegion>();
  region->min_x = static_cast<std::int32_t>(std::floor(map.origin_x / grid_resolution));
  region->min_y = static_cast<std::int32_t>(std::floor(map.origin_y / grid_resolution));
  const auto max_x = static_cast<std::int32_t>(
      std::floor((map.origin_x + map.width * map.resolution) / grid_resolution));
  const auto max_y = static_cast<std::int32_t>(
      std::floor((map.origin_y + map.height * map.resolution) / grid_resolution));
  region->width = std::max(0, max_x - region->min_x + 1);
  region->height = std::max(0, max_y - region->min_y + 1);
  region->cells.assign(static_cast<std::size_t>(region->width) * region->height, 0);
  for (int j = 0; j < region->height; ++j) {
    for (int i = 0; i < region->width; ++i) {
      const double x = (region->min_x + i + 0.5) * grid_resolution;
      const double y = (region->min_y + j + 0.5) * grid_resolution;
      const auto c = static_cast<int>(std::floor((x - map.origin_x) / map.resolution));
      const auto r = static_cast<int>(std::floor((y - map.origin_y) / map.resolution));
      if (c < 0 || r < 0 || c >= map.width || r >= map.height) continue;
      if (map.at(c, r) != CellState::kFree) continue;
      region->cells[static_cast<std::size_t>(j) * region->width + i] = 1;
      ++region->count;
    }
  }
  return region;
}

}  // namespace lidar_active_slam::mapping
