#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/sim/sim_config.hpp"
#include "lidar_active_slam/sim/types.hpp"

namespace lidar_active_slam::sim {

/// The true motion of base_link at one instant, in the base_link frame (the ground is level, so
/// gravity points along -z of base_link).
struct BodyMotion {
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();   ///< m/s^2
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      ///< rad/s
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  ///< rad/s^2
};

/// A strapdown MEMS IMU mounted on the robot: it measures the specific force and angular rate at
/// its mounting point, in its own axes, plus a bias that random-walks and white noise.
/// Discretisation follows Kalibr: sigma_d = density / sqrt(dt), bias step = walk * sqrt(dt) * n.
class ImuModel {
 public:
  explicit ImuModel(const ImuConfig& config);

  /// Draws the initial biases and restarts the noise stream.
  void reset(std::uint64_t seed);

  /// The noise-free reading for the motion at stamp.
  ImuSample trueSample(double stamp, const BodyMotion& motion) const;
  /// The reading the sensor reports: trueSample plus the biases (advanced by dt) plus noise.
  ImuSample measure(double stamp, const BodyMotion& motion, double dt);

  /// The noise-free reading of a chassis that is not level: base_link's orientation in the world,
  /// the world-frame acceleration of the IMU's mounting point and base_link's angular velocity
  /// (in base_link).
  ImuSample trueSampleTilted(double stamp, const Eigen::Matrix3d& base_in_world,
                             const Eigen::Vector3d& mount_acceleration_world,
                             const Eigen::Vector3d& angular_velocity) const;
  /// trueSampleTilted plus biases and noise, as measure().
  ImuSample measureTilted(double stamp, const Eigen::Matrix3d& base_in_world,
                          const Eigen::Vector3d& mount_acceleration_world,
                          const Eigen::Vector3d& angular_velocity, double dt);

  const Eigen::Vector3d& accelBias() const { return accel_bias_; }
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
  /// imu_link in base_link.
  const Eigen::Isometry3d& mount() const { return mount_; }

 private:
  Eigen::Vector3d gaussian3();
  ImuSample corrupt(const ImuSample& truth, double sqrt_dt);

  ImuConfig config_;
  Eigen::Isometry3d mount_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace lidar_active_slam::sim
