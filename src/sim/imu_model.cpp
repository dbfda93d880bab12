#include "lidar_active_slam/sim/imu_model.hpp"

#include <cmath>

namespace lidar_active_slam::sim {

ImuModel::ImuModel(const ImuConfig& config) : config_(config) {
  mount_ = Eigen::Translation3d(config.mount_xyz) *
           Eigen::AngleAxisd(config.mount_rpy.z(), Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(config.mount_rpy.y(), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(config.mount_rpy.x(), Eigen::Vector3d::UnitX());
  reset(0);
}

Eigen::Vector3d ImuModel::gaussian3() {
  const double x = normal_(rng_);
  const double y = normal_(rng_);
  const double z = normal_(rng_);
  return Eigen::Vector3d(x, y, z);
}

void ImuModel::reset(std::uint64_t seed) {
  rng_.seed(seed);
  normal_.reset();
  accel_bias_ = config_.accel_bias_initial_stddev * gaussian3();
  gyro_bias_ = config_.gyro_bias_initial_stddev * gaussian3();
}

ImuSample ImuModel::trueSample(double stamp, const BodyMotion& motion) const {
  const Eigen::Vector3d r = mount_.translation();
  const Eigen::Vector3d& w = motion.angular_velocity;
  // Acceleration of the mounting point of a rigid body, minus gravity: a + alpha x r + w x (w x r)
  // - g.
  const Eigen::Vector3d point_acceleration =
      motion.linear_acceleration + motion.angular_acceleration.cross(r) + w.cross(w.cross(r));
  const Eigen::Vector3d specific_force =
      point_acceleration + Eigen::Vector3d(0, 0, config_.gravity);
  const Eigen::Matrix3d to_imu = mount_.rotation().transpose();
  ImuSample sample;
  sample.stamp = stamp;
  sample.specific_force = to_imu * specific_force;
  sample.angular_velocity = to_imu * w;
  return sample;
}

ImuSample ImuModel::trueSampleTilted(double stamp, const Eigen::Matrix3d& base_in_world,
                                     const Eigen::Vector3d& mount_acceleration_world,
                                     const Eigen::Vector3d& angular_velocity) const {
  const Eigen::Vector3d specific_force_world =
      mount_acceleration_world + Eigen::Vector3d(0, 0, config_.gravity);
  const Eigen::Matrix3d to_imu = mount_.rotation().transpose();
  ImuSample sample;
  sample.stamp = stamp;
  sample.specific_force = to_imu * (base_in_world.transpose() * specific_force_world);
  sample.angular_velocity = to_imu * angular_velocity;
  return sample;
}

ImuSample ImuModel::corrupt(const ImuSample& truth, double sqrt_dt) {
  ImuSample sample = truth;
  sample.specific_force += accel_bias_ + config_.accel_noise_density / sqrt_dt * gaussian3();
  sample.angular_velocity += gyro_bias_ + config_.gyro_noise_density / sqrt_dt * gaussian3();
  return sample;
}

ImuSample ImuModel::measure(double stamp, const BodyMotion& motion, double dt) {
  const double sqrt_dt = std::sqrt(dt);
  accel_bias_ += config_.accel_bias_random_walk * sqrt_dt * gaussian3();
  gyro_bias_ += config_.gyro_bias_random_walk * sqrt_dt * gaussian3();
  return corrupt(trueSample(stamp, motion), sqrt_dt);
}

ImuSample ImuModel::measureTilted(double stamp, const Eigen::Matrix3d& base_in_world,
                                  const Eigen::Vector3d& mount_acceleration_world,
                                  const Eigen::Vector3d& angular_velocity, double dt) {
  const double sqrt_dt = std::sqrt(dt);
  accel_bias_ += config_.accel_bias_random_walk * sqrt_dt * gaussian3();
  gyro_bias_ += config_.gyro_bias_random_walk * sqrt_dt * gaussian3();
  return corrupt(trueSampleTilted(stamp, base_in_world, mount_acceleration_world, angular_velocity),
                 sqrt_dt);
}

}  // namespace lidar_active_slam::sim
