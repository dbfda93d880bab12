#pragma once

#include <string>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <Eigen/Geometry>

#include "lidar_active_slam/sim/sim_config.hpp"
#include "lidar_active_slam/sim/types.hpp"

namespace lidar_active_slam::ros_conversions {

/// An IMU reading as sensor_msgs/Imu: no orientation (covariance[0] = -1), covariances from the
/// configured white-noise densities at the sample rate.
sensor_msgs::Imu toImuMsg(const sim::ImuSample& sample, double stamp, const sim::ImuConfig& config,
                          const std::string& frame_id);

/// The ground truth as nav_msgs/Odometry: pose in world_frame, twist in base_frame.
nav_msgs::Odometry toOdometryMsg(const sim::Pose2& pose, const sim::Twist2& twist, double stamp,
                                 const std::string& world_frame, const std::string& base_frame);

/// The same for a full 3D pose (the chassis' height, roll and pitch); the twist stays planar.
nav_msgs::Odometry toOdometryMsg(const Eigen::Isometry3d& pose, const sim::Twist2& twist,
                                 double stamp, const std::string& world_frame,
                                 const std::string& base_frame);

/// The odometry's pose as the TF transform header.frame_id -> child_frame_id, with its stamp.
geometry_msgs::TransformStamped toTransformMsg(const nav_msgs::Odometry& odom);

}  // namespace lidar_active_slam::ros_conversions
