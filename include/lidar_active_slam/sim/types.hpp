#pragma once

#include <Eigen/Core>

namespace lidar_active_slam::sim {

/// A planar pose in the world frame: the robot drives on the z = 0 ground.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// A body-frame planar velocity, as cmd_vel carries it.
struct Twist2 {
  double linear = 0.0;   ///< m/s along the body x axis
  double angular = 0.0;  ///< rad/s about the body z axis
};

/// One IMU reading in the imu_link frame.
struct ImuSample {
  double stamp = 0.0;                                          ///< s, sim time
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();    ///< m/s^2, gravity included
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s
};

}  // namespace lidar_active_slam::sim
