#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// A map_server map: its YAML fields and the pixels as an occupancy class per cell.
struct MapImage {
  std::string image_path;    ///< resolved against the YAML's folder
  double resolution = 0.05;  ///< m per pixel
  double origin_x = 0.0;     ///< m, world position of the lower-left pixel's corner
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major, row 0 at the top, as in the image file

  /// map_server's trinary reading of pixel (col, row): occupied when p > occupied_thresh, where
  /// p = (255 - value) / 255 (or value / 255 when negate).
  bool occupied(int col, int row) const;
};

/// Reads a map_server YAML and its image (PGM, PNG, ... through OpenCV). Throws
/// std::invalid_argument naming the file and the bad field.
MapImage loadMapImage(const std::string& yaml_path);

/// Extrudes every occupied pixel into a wall of wall_height standing on z = 0; runs of pixels are
/// merged into rectangles first, so a 4000 x 4000 map stays a few thousand boxes.
World extrudeMapImage(const MapImage& map, double wall_height);

/// Writes a map_server map (trinary PGM plus YAML); cells: 0 free, 100 occupied, -1 unknown,
/// row 0 at the bottom (as nav_msgs/OccupancyGrid stores them). Throws std::runtime_error.
void writeMapImage(const std::string& yaml_path, const std::vector<std::int8_t>& cells, int width,
                   int height, double resolution, double origin_x, double origin_y);

}  // namespace lidar_active_slam::sim
