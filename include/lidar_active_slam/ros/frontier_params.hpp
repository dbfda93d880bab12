#pragma once

#include <string>

#include "lidar_active_slam/exploration/frontier_explorer.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything frontier_node reads from its parameters (explore_lite's names where they mean the
/// same: planner_frequency, min_frontier_size, potential_scale, gain_scale, progress_timeout).
struct FrontierNodeConfig {
  std::string map_topic = "/map";
  std::string odometry_topic = "/lio/odometry";
  std::string cloud_topic = "/velodyne_points";  ///< in the sensor frame
  std::string cmd_vel_topic = "/cmd_vel";
  std::string plan_topic = "~plan";
  /// false: the node only guides (a guided policy card draws its plan into the local map): it
  /// plans and publishes the plan at every decision, but never publishes on cmd_vel_topic.
  bool drive = true;
  double sensor_offset_x = 0.0;  ///< m, the cloud's frame in base_link (axes aligned)
  double sensor_offset_y = 0.0;
  double sensor_offset_z = 0.32;
  double control_rate = 10.0;   ///< Hz of /cmd_vel
  double max_input_age = 0.15;  ///< s; an older scan or pose (or no map) stops the robot
  double watchdog_rate = 50.0;  ///< Hz of the stale-input check between commands
  int occupied_threshold = 60;  ///< percent of /map at and above which a cell is occupied
  double warn_period = 2.0;     ///< s between repeated warnings of one kind
  exploration::FrontierExplorerConfig explorer;
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
FrontierNodeConfig loadFrontierNodeConfig(const ParamReader& params);

}  // namespace lidar_active_slam::ros_conversions
