#pragma once

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "lidar_active_slam/lio/pose_manifold.hpp"

namespace lidar_active_slam::lio {

/// A soft prior on the velocity and biases of the window's oldest frame: what the window forgot
/// about it, kept as independent Gaussians around its last estimate (a cheap stand-in for
/// marginalisation that never lets a stale velocity pin the stiff IMU chain).
class SpeedBiasPriorFactor : public ceres::SizedCostFunction<kSpeedBiasSize, kSpeedBiasSize> {
 public:
  SpeedBiasPriorFactor(const Eigen::Matrix<double, kSpeedBiasSize, 1>& mean, double velocity_sigma,
                       double accel_bias_sigma, double gyro_bias_sigma);
  static ceres::CostFunction* Create(const Eigen::Matrix<double, kSpeedBiasSize, 1>& mean,
                                     double velocity_sigma, double accel_bias_sigma,
                                     double gyro_bias_sigma);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Matrix<double, kSpeedBiasSize, 1> mean_;
  Eigen::Matrix<double, kSpeedBiasSize, 1> weight_;
};

}  // namespace lidar_active_slam::lio
