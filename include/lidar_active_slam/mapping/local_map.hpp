#pragma once

#include <string>
#include <vector>

#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::mapping {

/// Cell values of the local map fed to the policy's map branch (sensor_msgs/Image 32FC1).
constexpr float kLocalMapFree = 0.0F;
constexpr float kLocalMapUnknown = 0.5F;
constexpr float kLocalMapOccupied = 1.0F;

/// A planar robot pose in the map frame (yaw about +z, counter-clockwise from +x).
struct RobotPose {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;
};

/// The paper's local map: size x size cells at `resolution`, centred on the robot, heading-up.
struct LocalMapConfig {
  int size = 256;
  double resolution = 0.4;
  std::string validate() const;
};

/// Row-major, row 0 = farthest ahead of the robot, column 0 = farthest to its left: an obstacle
/// straight ahead appears at the top centre whatever the heading. Pixel (r, c) is centred at
/// forward = (size/2 - 0.5 - r) res, left = (size/2 - 0.5 - c) res in the robot frame.
struct LocalMap {
  int size = 0;
  double resolution = 0.0;
  std::vector<float> cells;
  float at(int row, int col) const { return cells[static_cast<std::size_t>(row * size + col)]; }
};

/// Samples the grid's pooled level (a block is occupied if any of its cells is, else free if any
/// is, else unknown) at the centre of every local-map pixel, then marks the pixel under the centre
/// of every occupied block inside the map occupied, so that an obstacle shows whatever the heading
/// (centre sampling alone misses up to 17 % of the blocks at 20-45 deg). One hash lookup per tile
/// crossed: the last tile is cached.
void extractLocalMap(const OccupancyGrid2D& grid, const RobotPose& pose,
                     const LocalMapConfig& config, LocalMap* out);

/// The plain twin: one OccupancyGrid2D::pooledState() lookup per pixel and per block.
void extractLocalMapReference(const OccupancyGrid2D& grid, const RobotPose& pose,
                              const LocalMapConfig& config, LocalMap* out);

float localMapValue(CellState state);

}  // namespace lidar_active_slam::mapping
