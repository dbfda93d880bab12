#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lidar_active_slam::common {

/// What a cell of a 2D map is.
enum class CellState : std::uint8_t { kFree = 0, kUnknown = 1, kOccupied = 2 };

/// A trinary 2D map as map_server stores it: cells row-major from the lower-left corner (as in
/// nav_msgs/OccupancyGrid; the image itself is stored top row first).
struct MapServerMap {
  int width = 0;
  int height = 0;
  double resolution = 0.0;
  double origin_x = 0.0;  ///< m, lower-left corner of cell (0, 0)
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  std::vector<CellState> cells;
  CellState at(int x, int y) const { return cells[static_cast<std::size_t>(y) * width + x]; }
};

/// A map from cells as nav_msgs/OccupancyGrid holds them (-1 unknown, else the occupancy in
/// percent, occupied from `occupied_percent`), row 0 at the bottom. Throws std::invalid_argument
/// when the cells do not match width x height.
MapServerMap mapServerMapOf(const std::vector<std::int8_t>& cells, int width, int height,
                            double resolution, double origin_x, double origin_y,
                            int occupied_percent = 50);

/// Writes `<yaml_path>` and the PGM beside it (same name, .pgm): occupied 0, free 254, unknown
/// 205, mode trinary, occupied_thresh 0.65, free_thresh 0.196, as map_saver writes them; numbers
/// with 17 significant digits, so that they read back exactly. Both files are replaced atomically.
/// Throws std::runtime_error when the map is inconsistent or a file cannot be written.
void saveMapServer(const MapServerMap& map, const std::string& yaml_path);

/// Reads a map_server YAML and its image (binary PGM, or any format OpenCV reads, e.g. PNG) with
/// the thresholds, negate and mode (trinary, scale or raw) of the YAML, as map_server classifies
/// pixels. Throws std::runtime_error naming the file and the fault.
MapServerMap loadMapServer(const std::string& yaml_path);

}  // namespace lidar_active_slam::common
