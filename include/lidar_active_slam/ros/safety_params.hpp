#pragma once

#include <string>

#include "lidar_active_slam/exploration/safety_filter.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything safety_filter_node reads: it sits between any planner and the base.
struct SafetyFilterNodeConfig {
  std::string input_topic = "/cmd_vel_raw";  ///< the planner's geometry_msgs/Twist
  std::string output_topic = "/cmd_vel";     ///< to the base
  std::string cloud_topic = "/velodyne_points";
  double max_scan_age = 0.3;               ///< s; an older scan (or none) stops the robot
  double max_command_age = 0.5;            ///< s; a planner that goes quiet gets the robot stopped
  exploration::SafetyFilterConfig safety;  ///< its parameters without a prefix
};

/// Reads and validates safety_filter_node's parameters; throws std::invalid_argument naming the bad
/// one.
SafetyFilterNodeConfig loadSafetyFilterNodeConfig(const ParamReader& params);

/// Reads the safety filter's parameters, each named `<prefix><field>` (policy_node and
/// frontier_node use the prefix "safety_"), into `config` and validates it; throws
/// std::invalid_argument naming the bad parameter.
void loadSafetyFilterConfig(const ParamReader& params, const std::string& prefix,
                            exploration::SafetyFilterConfig* config);

}  // namespace lidar_active_slam::ros_conversions
