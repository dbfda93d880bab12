#pragma once

#include <array>
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <lidar_active_slam/ExplorationStatus.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/mapping/exploration.hpp"
#include "lidar_active_slam/mapping/local_map.hpp"
#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::ros_conversions {

/// The global grid over its allocated tiles: -1 unknown, else round(100 p) (so free <= 45, occupied
/// >= 60 with the default thresholds), origin at the lower-left tile corner, no rotation.
nav_msgs::OccupancyGrid toOccupancyGridMsg(const mapping::OccupancyGrid2D& grid,
                                           const std_msgs::Header& header);

/// The policy's local map as 32FC1, row 0 = ahead (free 0.0, unknown 0.5, occupied 1.0).
sensor_msgs::Image localMapToImageMsg(const mapping::LocalMap& map, const std_msgs::Header& header);
/// The inverse, for tests and consumers; throws std::invalid_argument for another encoding or a
/// buffer that is not size x size floats.
mapping::LocalMap localMapFromImageMsg(const sensor_msgs::Image& msg, double resolution);

/// The local map as an OccupancyGrid for rviz, in the map frame: its x axis is the robot's heading
/// and the values are 0 free, -1 unknown, 100 occupied.
nav_msgs::OccupancyGrid localMapToOccupancyGridMsg(const mapping::LocalMap& map,
                                                   const mapping::RobotPose& robot,
                                                   const std_msgs::Header& header);

/// Voxel centres as a PointCloud2 (the velodyne layout of toPointCloud2, intensity 0).
sensor_msgs::PointCloud2 voxelsToPointCloud2(const std::vector<std::array<float, 3>>& voxels,
                                             const std_msgs::Header& header);

lidar_active_slam::ExplorationStatus toExplorationMsg(const mapping::ExplorationStats& stats,
                                                      double trajectory_length, double elapsed,
                                                      const std_msgs::Header& header);

/// Planar pose (x, y, z, yaw about z) of a ROS pose; false when it is not finite or its quaternion
/// is not a rotation (norm far from 1).
bool toRobotPose(const geometry_msgs::Pose& pose, mapping::RobotPose* out);

/// Applies a TF transform to every point of a scan in place.
void transformPoints(const geometry_msgs::Transform& transform,
                     std::vector<common::LidarPoint>* points);

}  // namespace lidar_active_slam::ros_conversions
