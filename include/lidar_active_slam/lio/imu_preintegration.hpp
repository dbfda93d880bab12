#pragma once

#include <vector>

#include <Eigen/Core>

namespace lidar_active_slam::lio {

/// One IMU reading in the IMU frame.
struct ImuSample {
  double stamp = 0.0;                               ///< s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< specific force, m/s^2
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< rad/s
};

/// Continuous-time noise densities (Kalibr convention).
struct ImuNoise {
  double accel_noise_density = 2.0e-3;     ///< m/s^2/sqrt(Hz)
  double gyro_noise_density = 1.7e-4;      ///< rad/s/sqrt(Hz)
  double accel_bias_random_walk = 3.0e-3;  ///< m/s^3/sqrt(Hz)
  double gyro_bias_random_walk = 2.0e-5;   ///< rad/s^2/sqrt(Hz)
};

/// IMU preintegration on the manifold (Forster et al., "On-Manifold Preintegration", sec. V-VI):
/// delta rotation, velocity and position between two frames, their 15 x 15 covariance in the error
/// order (position, rotation, velocity, accel bias, gyro bias) and the first-order Jacobians of the
/// deltas with respect to the biases. Steps use the rotation at mid-step, so a constant-rate turn
/// is integrated to second order.
class ImuPreintegration {
 public:
  using Matrix15 = Eigen::Matrix<double, 15, 15>;

  ImuPreintegration(const Eigen::Vector3d& accel_bias, const Eigen::Vector3d& gyro_bias,
                    const ImuNoise& noise);

  /// One step of dt seconds with the reading held constant over it.
  void integrate(double dt, const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro);
  /// Integrates again from the stored readings with new linearisation biases (when the estimate
  /// moved too far for the first-order correction).
  void reintegrate(const Eigen::Vector3d& accel_bias, const Eigen::Vector3d& gyro_bias);

  double deltaTime() const { return delta_time_; }
  const Eigen::Matrix3d& deltaRotation() const { return delta_rotation_; }
  const Eigen::Vector3d& deltaVelocity() const { return delta_velocity_; }
  const Eigen::Vector3d& deltaPosition() const { return delta_position_; }
  const Matrix15& covariance() const { return covariance_; }
  /// d(delta)/d(state at start) propagated; blocks (0|3|6, 9|12) are the bias Jacobians.
  const Matrix15& jacobian() const { return jacobian_; }
  const Eigen::Vector3d& linearisedAccelBias() const { return accel_bias_; }
  const Eigen::Vector3d& linearisedGyroBias() const { return gyro_bias_; }

  /// The deltas for other biases, to first order (Forster et al., eq. 44).
  Eigen::Matrix3d correctedRotation(const Eigen::Vector3d& gyro_bias) const;
  Eigen::Vector3d correctedVelocity(const Eigen::Vector3d& accel_bias,
                                    const Eigen::Vector3d& gyro_bias) const;
  Eigen::Vector3d correctedPosition(const Eigen::Vector3d& accel_bias,
                                    const Eigen::Vector3d& gyro_bias) const;

 private:
  struct Step {
    double dt;
    Eigen::Vector3d accel;
    Eigen::Vector3d gyro;
  };
  void propagate(const Step& step);
  void clear();

  ImuNoise noise_;
  Eigen::Vector3d accel_bias_;
  Eigen::Vector3d gyro_bias_;
  std::vector<Step> steps_;
  double delta_time_ = 0.0;
  Eigen::Matrix3d delta_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d delta_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_position_ = Eigen::Vector3d::Zero();
  Matrix15 covariance_ = Matrix15::Zero();
  Matrix15 jacobian_ = Matrix15::Identity();
};

}  // namespace lidar_active_slam::lio
