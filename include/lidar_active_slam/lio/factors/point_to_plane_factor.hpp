#pragma once

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "lidar_active_slam/lio/pose_manifold.hpp"

namespace lidar_active_slam::lio {

/// Distance of a body-frame point, moved into the world by the pose, to a world plane
/// n . x + d = 0 (|n| = 1), times weight (LOAM's planar residual).
class PointToPlaneFactor : public ceres::SizedCostFunction<1, kPoseSize> {
 public:
  PointToPlaneFactor(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double d,
                     double weight);
  static ceres::CostFunction* Create(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                     double d, double weight);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d point_;
  Eigen::Vector3d normal_;
  double d_;
  double weight_;
};

}  // namespace lidar_active_slam::lio
