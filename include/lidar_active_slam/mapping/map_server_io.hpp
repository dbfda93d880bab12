#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lidar_active_slam/common/map_server_io.hpp"
#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::mapping {

/// The map_server file reader and writer are common's (the simulator's world loader reads the
/// same files); this header adds what joins them to the grid.
using common::loadMapServer;
using common::MapServerMap;
using common::saveMapServer;

/// The grid's allocated tiles as a trinary map.
MapServerMap toMapServerMap(const OccupancyGrid2D& grid);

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
