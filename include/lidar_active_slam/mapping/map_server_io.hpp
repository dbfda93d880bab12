#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::mapping {

/// A trinary 2D map as map_server stores it: cells row-major from the lower-left corner (as in
/// nav_msgs/OccupancyGrid; the PGM itself is written top row first).
struct MapServerMap {
  int width = 0;
  int height = 0;
  double resolution = 0.0;
  double origin_x = 0.0;  ///< m, lower-left corner of cell (0, 0)
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  std::vector<CellState> cells;
  CellState at(int x, int y) const { return cells[static_cast<std::size_t>(y * width + x)]; }
};

/// The grid's allocated tiles as a trinary map.
MapServerMap toMapServerMap(const OccupancyGrid2D& grid);

/// Writes `<yaml_path>` and the PGM beside it (same name, .pgm): occupied 0, free 254, unknown
/// 205, mode trinary, occupied_thresh 0.65, free_thresh 0.196, as map_saver writes them. Throws
/// std::runtime_error when a file cannot be written.
void saveMapServer(const MapServerMap& map, const std::string& yaml_path);

/// Reads a map_server YAML and its image (binary PGM, P5, 8 bit) with the thresholds, negate and
/// mode (trinary, scale or raw) of the YAML. Throws std::runtime_error naming the file and the
/// fault.
MapServerMap loadMapServer(const std::string& yaml_path);

/// Writes a loaded map into the grid: free cells at the free clamp, occupied at the occupied clamp.
/// The map must have the grid's resolution and no rotation (std::invalid_argument otherwise).
void loadIntoGrid(const MapServerMap& map, OccupancyGrid2D* grid);

/// m^2 of free cells: the explorable area of a ground-truth map.
double freeArea(const MapServerMap& map);

/// A ground-truth map's free cells as the explorable region of a grid of `grid_resolution`: a grid
/// cell belongs when the map cell under its centre is free. std::invalid_argument for a rotated
/// map or a bad resolution.
std::shared_ptr<const ExplorableRegion> explorableRegionOf(const MapServerMap& map,
                                                           double grid_resolution);

}  // namespace lidar_active_slam::mapping
