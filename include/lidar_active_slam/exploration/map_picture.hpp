#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidar_active_slam/exploration/run_record.hpp"
#include "lidar_active_slam/mapping/map_server_io.hpp"

namespace lidar_active_slam::exploration {

/// A 2D occupancy grid in nav_msgs/OccupancyGrid's layout (row 0 at origin_y, -1 unknown, else
/// occupancy in percent), without ROS.
struct GridPicture {
  int width = 0;
  int height = 0;
  double resolution = 0.0;  ///< m per cell
  double origin_x = 0.0;    ///< m, the corner of cell (0, 0)
  double origin_y = 0.0;
  std::vector<std::int8_t> cells;
};

/// The map as a person reads it: unknown grey, free white, occupied black, north (+y) up, the path
/// in red with its start as a green dot and collisions as blue crosses. Throws
/// std::invalid_argument for a grid whose cells do not fill width x height.
cv::Mat drawExplorationMap(const GridPicture& grid, const std::vector<PathPoint>& path,
                           const std::vector<PathPoint>& collision_places);

/// The trinary map as a picture (free 0, occupied 100, unknown -1), and back (cells at and above
/// occupied_percent are occupied, as occupancy_node thresholds /map): evaluate and monitor_node
/// share these.
GridPicture toGridPicture(const mapping::MapServerMap& map);
mapping::MapServerMap toMapServerMap(const GridPicture& picture, int occupied_percent = 60);

/// Writes the picture as a PNG; throws std::runtime_error naming the file on failure.
void writePng(const cv::Mat& picture, const std::string& path);

}  // namespace lidar_active_slam::exploration
