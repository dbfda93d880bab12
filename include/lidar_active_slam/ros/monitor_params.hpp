#pragma once

#include <string>

#include "lidar_active_slam/exploration/run_record.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything monitor_node reads from its parameters.
struct MonitorNodeConfig {
  std::string exploration_topic = "/active_slam/exploration";
  std::string odometry_topic = "/lio/odometry";
  std::string collision_topic = "/sim/collision";
  std::string map_topic = "/map";
  /// nav_msgs/Odometry of the true pose (simulator), written to ground_truth.tum; "" = none.
  std::string ground_truth_topic = "";
  double input_silence_warning = 3.0;  ///< s without an input before the node names it (> 0)
  std::string output_dir = "active_slam_run";  ///< relative to the node's cwd (~/.ros)
  double duration = 0.0;         ///< s of (sim) time after the first reading; 0 = until shutdown
  bool stop_on_success = false;  ///< end the run when rho reaches success_ratio
  exploration::RunRecordConfig record;
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
MonitorNodeConfig loadMonitorNodeConfig(const ParamReader& params);

}  // namespace lidar_active_slam::ros_conversions
