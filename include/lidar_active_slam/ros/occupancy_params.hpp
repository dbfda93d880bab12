#pragma once

#include <string>

#include "lidar_active_slam/mapping/occupancy_mapper.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything occupancy_node reads from its parameters (config/occupancy.yaml documents each).
struct OccupancyNodeConfig {
  std::string cloud_topic = "/lio/cloud_registered";
  std::string odometry_topic = "/lio/odometry";
  /// "odometry": the cloud is already in map_frame and the robot pose comes from odometry_topic;
  /// "tf": the cloud is in its sensor frame and TF gives map_frame <- cloud frame and <-
  /// base_frame.
  std::string pose_source = "odometry";
  std::string map_frame = "odom";
  std::string base_frame = "base_link";
  std::string map_topic = "/map";
  std::string local_map_topic = "/active_slam/local_map";
  std::string local_map_grid_topic = "/active_slam/local_map_grid";
  std::string exploration_topic = "/active_slam/exploration";
  std::string octomap_cloud_topic = "/active_slam/octomap_occupied";
  double map_publish_period = 1.0;      ///< s between /map messages (it is the largest message)
  double octomap_publish_period = 2.0;  ///< s between occupied-voxel clouds
  double max_odometry_age = 0.1;        ///< s between a cloud's stamp and the nearest odometry
  double tf_timeout = 0.1;              ///< s to wait for a transform in tf mode
  double sensor_offset_x = 0.0;         ///< m, LiDAR in base_frame (odometry mode: rays start here)
  double sensor_offset_y = 0.0;
  double sensor_offset_z = 0.3;
  std::string map_save_path = "occupancy_map.yaml";  ///< relative paths: the node's cwd (~/.ros)
  std::string octomap_save_path = "occupancy_map.bt";
  bool save_on_shutdown = true;
  /// s of wall time between saves of the 2D map to map_save_path while scans arrive; 0: none. A
  /// node killed and restarted by roslaunch (respawn) reloads the last one.
  double autosave_period = 10.0;
  /// On a restart by the same roslaunch (respawn), reload map_save_path instead of starting empty.
  bool resume_after_respawn = true;
  /// A global parameter where the simulator puts the world's explorable area (m^2); it overrides
  /// explorable_area when set. Empty: never looked up.
  std::string explorable_area_param = "/sim/explorable_area";
  /// A ground-truth map_server YAML; its free area is the explorable area. Empty: none.
  std::string explorable_map = "";
  /// The simulator's episode reset (std_msgs/Header): the maps restart on it, as on ~reset.
  /// Empty: not subscribed.
  std::string episode_reset_topic = "/sim/episode_reset";
  mapping::OccupancyMapperConfig mapper;
  CloudConversionConfig cloud;
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
OccupancyNodeConfig loadOccupancyNodeConfig(const ParamReader& params);

}  // namespace lidar_active_slam::ros_conversions
