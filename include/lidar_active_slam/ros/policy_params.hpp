#pragma once

#include <string>

#include <sensor_msgs/Image.h>

#include "lidar_active_slam/policy/observation_stack.hpp"
#include "lidar_active_slam/policy/policy.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything policy_node reads from its parameters.
struct PolicyNodeConfig {
  std::string depth_topic = "/active_slam/depth_image";
  std::string map_topic = "/active_slam/local_map";
  std::string cmd_vel_topic = "/cmd_vel";
  std::string decision_topic = "/active_slam/decision";
  policy::PolicyConfig policy;
  double max_input_age = 0.5;   ///< s; older depth images or maps stop the robot
  double watchdog_rate = 10.0;  ///< Hz of the check that publishes zero while inputs are missing
  double warn_period = 2.0;     ///< s between repeated warnings of the same kind
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
PolicyNodeConfig loadPolicyNodeConfig(const ParamReader& params);

/// A 32FC1 sensor_msgs/Image as a policy frame; throws std::invalid_argument otherwise.
policy::Frame frameFromImageMsg(const sensor_msgs::Image& msg);

}  // namespace lidar_active_slam::ros_conversions
