#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/lio/so3.hpp"

// Shared by the de-skew tests: a box room and a robot driving and turning in it.
namespace lidar_active_slam::lio::test_support {

inline const common::BoxRoom kRoom{};

// Distance from a world point to the nearest surface of the room.
inline double surfaceDistance(const Eigen::Vector3d& p) {
  return std::min({std::abs(p.x() - kRoom.min_x), std::abs(p.x() - kRoom.max_x),
                   std::abs(p.y() - kRoom.min_y), std::abs(p.y() - kRoom.max_y), std::abs(p.z()),
                   std::abs(p.z() - kRoom.height)});
}

// The body (IMU) pose at t for a drive at v along its heading while yawing at w, from the origin.
inline Eigen::Isometry3d bodyAt(double t, double v, double w) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = expSo3(Eigen::Vector3d(0, 0, w * t));
  pose.translation() =
      w == 0.0 ? Eigen::Vector3d(v * t, 0, 1.0)
               : Eigen::Vector3d(v / w * std::sin(w * t), v / w * (1 - std::cos(w * t)), 1.0);
  return pose;
}

}  // namespace lidar_active_slam::lio::test_support
