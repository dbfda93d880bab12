#include "lidar_active_slam/sim/map_image_world.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace lidar_active_slam::sim {

World extrudeMapImage(const common::MapServerMap& map, double wall_height,
                      const std::string& name) {
  World world;
  world.name = name;
  world.addGroundPlane();
  // Greedy rectangles: take a row run, grow it upwards while the rows above have the same run.
  std::vector<bool> used(map.cells.size(), false);
  const auto free_cell = [&](int col, int row) {
    return map.at(col, row) != common::CellState::kOccupied ||
           used[static_cast<std::size_t>(row) * map.width + col];
  };
  const double c = std::cos(map.origin_yaw);
  const double s = std::sin(map.origin_yaw);
  int boxes = 0;
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      if (free_cell(col, row)) continue;
      int end = col;
      while (end + 1 < map.width && !free_cell(end + 1, row)) ++end;
      int top = row;
      const auto row_matches = [&](int r) {
        for (int k = col; k <= end; ++k) {
          if (free_cell(k, r)) return false;
        }
        return true;
      };
      while (top + 1 < map.height && row_matches(top + 1)) ++top;
      for (int r = row; r <= top; ++r) {
        for (int k = col; k <= end; ++k) used[static_cast<std::size_t>(r) * map.width + k] = true;
      }
      // Row 0 is the map's lower edge (y = origin_y), as in nav_msgs/OccupancyGrid.
      const double local_x = (0.5 * (col + end) + 0.5) * map.resolution;
      const double local_y = (0.5 * (row + top) + 0.5) * map.resolution;
      world.addBox("map_" + std::to_string(boxes++), map.origin_x + c * local_x - s * local_y,
                   map.origin_y + s * local_x + c * local_y, map.origin_yaw,
                   (end - col + 1) * map.resolution, (top - row + 1) * map.resolution, wall_height);
      col = end;
    }
  }
  return world;
}

}  // namespace lidar_active_slam::sim
