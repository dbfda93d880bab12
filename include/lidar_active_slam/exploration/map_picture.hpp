#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidar_active_slam/exploration/run_record.hpp"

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

/// Writes the picture as a PNG; throws std::runtime_error naming the file on failure.
void writePng(const cv::Mat& picture, const std::string& path);

}  // namespace lidar_active_slam::exploration
