#pragma once

#include <cmath>

#include <geometry_msgs/Quaternion.h>

namespace lidar_active_slam::ros_conversions {

/// The rotation by `yaw` about +z: the one conversion every node uses for planar poses.
inline geometry_msgs::Quaternion yawToQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

/// The heading (rotation about +z, in (-pi, pi]) of a unit quaternion, whatever its roll and pitch.
inline double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace lidar_active_slam::ros_conversions
