#pragma once

#include <array>
#include <deque>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/lio/imu_preintegration.hpp"
#include "lidar_active_slam/lio/pose_manifold.hpp"
#include "lidar_active_slam/lio/scan_matcher.hpp"

namespace lidar_active_slam::lio {

/// One frame of the window: the body (IMU) state at a sweep's end time, as Ceres parameter blocks.
struct Frame {
  double stamp = 0.0;
  std::array<double, kPoseSize> pose{0, 0, 0, 0, 0, 0, 1};  ///< position, quaternion xyzw
  std::array<double, kSpeedBiasSize> speed_bias{};          ///< velocity, accel bias, gyro bias
  /// Readings from the previous frame to this one; null when the IMU was absent or dropped out.
  std::shared_ptr<ImuPreintegration> preintegration;
  std::vector<Eigen::Vector3d> plane_points;  ///< body frame, de-skewed
  std::vector<Eigen::Vector3d> edge_points;
  ScanMatches matches;  ///< its latest association

  Eigen::Isometry3d isometry() const { return fromPoseBlock(pose.data()); }
  Eigen::Map<Eigen::Vector3d> velocity() { return Eigen::Map<Eigen::Vector3d>(speed_bias.data()); }
  Eigen::Map<Eigen::Vector3d> accelBias() {
    return Eigen::Map<Eigen::Vector3d>(speed_bias.data() + 3);
  }
  Eigen::Map<Eigen::Vector3d> gyroBias() {
    return Eigen::Map<Eigen::Vector3d>(speed_bias.data() + 6);
  }
};

/// The estimator's whole state: the frames of the window, oldest first (a deque keeps the
/// addresses of the parameter blocks fixed while frames come and go at the ends).
struct SlidingWindow {
  std::deque<Frame> frames;
};

}  // namespace lidar_active_slam::lio
