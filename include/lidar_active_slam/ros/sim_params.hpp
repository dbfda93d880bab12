#pragma once

#include <cstdint>
#include <string>

#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/sim/sim_config.hpp"
#include "lidar_active_slam/sim/types.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything sim_node reads from its parameters (config/sim.yaml).
struct SimNodeConfig {
  sim::SimConfig sim;
  sim::WorldSource world;
  bool use_world_start = true;  ///< start where the world says, when it says
  sim::Pose2 start;
  std::uint64_t seed = 1;
  double real_time_factor = 1.0;  ///< sim seconds per wall second; 0 = as fast as possible
  double odom_rate = 50.0;        ///< Hz of /ground_truth/odom (a divisor of physics_rate)
  std::string world_frame = "world";
  std::string base_frame = "base_link";
  std::string lidar_frame = "velodyne";
  std::string imu_frame = "imu_link";
  /// Broadcast world_frame -> base_frame on /tf (ground truth, at odom_rate) for nodes that need
  /// TF while no odometry node runs.
  bool publish_tf = false;
  std::string ground_truth_stem;  ///< when set, each reset writes <stem>_{occupancy,explorable}
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
SimNodeConfig loadSimNodeConfig(const ParamReader& params);

}  // namespace lidar_active_slam::ros_conversions
