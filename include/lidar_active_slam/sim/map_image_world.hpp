#pragma once

#include "lidar_active_slam/common/map_server_io.hpp"
#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// Extrudes every occupied cell of a map_server map (common::loadMapServer: map_server's trinary
/// rule, negate honoured) into a wall of wall_height standing on z = 0; runs of cells are merged
/// into rectangles first, so a 4000 x 4000 map stays a few thousand boxes. `name` names the world.
World extrudeMapImage(const common::MapServerMap& map, double wall_height,
                      const std::string& name = "map");

}  // namespace lidar_active_slam::sim
