#include "lidar_active_slam/lio/imu_preintegration.hpp"

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& accel_bias,
                                     const Eigen::Vector3d& gyro_bias, const ImuNoise& noise)
    : noise_(noise), accel_bias_(accel_bias), gyro_bias_(gyro_bias) {}

void ImuPreintegration::integrate(double dt, const Eigen::Vector3d& accel,
                                  const Eigen::Vector3d& gyro) {
  if (!(dt > 0.0)) return;
  steps_.push_back({dt, accel, gyro});
  propagate(steps_.back());
}

void ImuPreintegration::reintegrate(const Eigen::Vector3d& accel_bias,
                                    const Eigen::Vector3d& gyro_bias) {
  accel_bias_ = accel_bias;
  gyro_bias_ = gyro_bias;
  clear();
  for (const Step& step : steps_) propagate(step);
}

void ImuPreintegration::clear() {
  delta_time_ = 0.0;
  delta_rotation_.setIdentity();
  delta_velocity_.setZero();
  delta_position_.setZero();
  covariance_.setZero();
  jacobian_.setIdentity();
}

void ImuPreintegration::propagate(const Step& step) {
  const double dt = step.dt;
  const Eigen::Vector3d accel = step.accel - accel_bias_;
  const Eigen::Vector3d omega = step.gyro - gyro_bias_;
  const Eigen::Matrix3d half = expSo3(0.5 * dt * omega);
  const Eigen::Matrix3d full = expSo3(dt * omega);
  const Eigen::Matrix3d mid = delta_rotation_ * half;
  const Eigen::Matrix3d accel_hat = hat(accel);

  // Error-state transition A and noise input B (Forster et al., eq. 62-63), order
  // (position, rotation, velocity, accel bias, gyro bias) and noise (accel, gyro, bias walks).
  Matrix15 a = Matrix15::Identity();
  Eigen::Matrix<double, 15, 12> b = Eigen::Matrix<double, 15, 12>::Zero();
  const Eigen::Matrix3d rotation_to_velocity = -mid * accel_hat * half.transpose() * dt;
  a.block<3, 3>(0, 3) = 0.5 * dt * rotation_to_velocity;
  a.block<3, 3>(0, 6) = Eigen::Matrix3d::Identity() * dt;
  a.block<3, 3>(0, 9) = -0.5 * mid * dt * dt;
  a.block<3, 3>(3, 3) = full.transpose();
  a.block<3, 3>(3, 12) = -rightJacobian(dt * omega) * dt;
  a.block<3, 3>(6, 3) = rotation_to_velocity;
  a.block<3, 3>(6, 9) = -mid * dt;
  b.block<3, 3>(0, 0) = -0.5 * mid * dt * dt;
  b.block<3, 3>(3, 3) = -rightJacobian(dt * omega) * dt;
  b.block<3, 3>(6, 0) = -mid * dt;
  b.block<3, 3>(9, 6).setIdentity();
  b.block<3, 3>(12, 9).setIdentity();
  Eigen::Matrix<double, 12, 1> q;
  q << Eigen::Vector3d::Constant(noise_.accel_noise_density * noise_.accel_noise_density / dt),
      Eigen::Vector3d::Constant(noise_.gyro_noise_density * noise_.gyro_noise_density / dt),
      Eigen::Vector3d::Constant(noise_.accel_bias_random_walk * noise_.accel_bias_random_walk * dt),
      Eigen::Vector3d::Constant(noise_.gyro_bias_random_walk * noise_.gyro_bias_random_walk * dt);
  covariance_ = a * covariance_ * a.transpose() + b * q.asDiagonal() * b.transpose();
  jacobian_ = a * jacobian_;

  delta_position_ += delta_velocity_ * dt + 0.5 * mid * accel * dt * dt;
  delta_velocity_ += mid * accel * dt;
  delta_rotation_ = delta_rotation_ * full;
  // Keep the rotation orthonormal over long integrations.
  delta_rotation_ = Eigen::Quaterniond(delta_rotation_).normalized().toRotationMatrix();
  delta_time_ += dt;
}

Eigen::Matrix3d ImuPreintegration::correctedRotation(const Eigen::Vector3d& gyro_bias) const {
  return delta_rotation_ * expSo3(jacobian_.block<3, 3>(3, 12) * (gyro_bias - gyro_bias_));
}

Eigen::Vector3d ImuPreintegration::correctedVelocity(const Eigen::Vector3d& accel_bias,
                                                     const Eigen::Vector3d& gyro_bias) const {
  return delta_velocity_ + jacobian_.block<3, 3>(6, 9) * (accel_bias - accel_bias_) +
         jacobian_.block<3, 3>(6, 12) * (gyro_bias - gyro_bias_);
}

Eigen::Vector3d ImuPreintegration::correctedPosition(const Eigen::Vector3d& accel_bias,
                                                     const Eigen::Vector3d& gyro_bias) const {
  return delta_position_ + jacobian_.block<3, 3>(0, 9) * (accel_bias - accel_bias_) +
         jacobian_.block<3, 3>(0, 12) * (gyro_bias - gyro_bias_);
}

}  // namespace lidar_active_slam::lio
