#pragma once

#include <string>

#include <sensor_msgs/Imu.h>

#include "lidar_active_slam/lio/imu_preintegration.hpp"
#include "lidar_active_slam/lio/lio_config.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything lio_node reads from its parameters (config/lio.yaml documents each).
struct LioNodeConfig {
  std::string cloud_topic = "/velodyne_points";
  std::string imu_topic = "/imu/data";  ///< "" = LiDAR-only
  std::string reset_topic = "/sim/episode_reset";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  bool publish_tf = true;
  double map_publish_period = 2.0;  ///< s between /lio/map messages
  int path_max_poses = 20000;       ///< /lio/path keeps the latest ones
  double imu_wait = 0.1;  ///< s a sweep waits for IMU readings past its end before going on
  /// Behind live input (a newer sweep already complete when one is due), the older sweep is
  /// skipped (counted): the pose stays current instead of lagging ever more. Off for bag replays
  /// that must register every sweep.
  bool skip_when_behind = true;
  std::string map_save_path = "lio_map.pcd";  ///< ~save_map writes the global map here
  std::string trajectory_path;                ///< TUM trajectory written on shutdown when set
  lio::LioConfig lio;
  CloudConversionConfig cloud;
};

/// Reads the estimator's settings (the keys of config/lio.yaml) into config; throws
/// std::invalid_argument naming the bad value.
void loadLioConfig(const ParamReader& params, lio::LioConfig* config);
/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
LioNodeConfig loadLioNodeConfig(const ParamReader& params);

/// The reading of an Imu message (stamp, linear acceleration, angular velocity).
lio::ImuSample fromImuMessage(const sensor_msgs::Imu& msg);

}  // namespace lidar_active_slam::ros_conversions
