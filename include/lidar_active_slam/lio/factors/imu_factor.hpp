#pragma once

#include <memory>

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "lidar_active_slam/lio/imu_preintegration.hpp"
#include "lidar_active_slam/lio/pose_manifold.hpp"

namespace lidar_active_slam::lio {

/// The preintegrated IMU residual between frames i and j (Forster et al., eq. 37-45), bias
/// corrected to first order, whitened by the preintegration covariance. Rows: position, rotation,
/// velocity, accel-bias change, gyro-bias change.
class ImuFactor
    : public ceres::SizedCostFunction<15, kPoseSize, kSpeedBiasSize, kPoseSize, kSpeedBiasSize> {
 public:
  ImuFactor(std::shared_ptr<const ImuPreintegration> preintegration,
            const Eigen::Vector3d& gravity);
  static ceres::CostFunction* Create(std::shared_ptr<const ImuPreintegration> preintegration,
                                     const Eigen::Vector3d& gravity);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::shared_ptr<const ImuPreintegration> preintegration_;
  Eigen::Vector3d gravity_;
  Eigen::Matrix<double, 15, 15> sqrt_information_;
};

}  // namespace lidar_active_slam::lio
