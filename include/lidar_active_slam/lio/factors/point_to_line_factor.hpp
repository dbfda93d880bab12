#pragma once

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "lidar_active_slam/lio/pose_manifold.hpp"

namespace lidar_active_slam::lio {

/// The 3-vector from a world line (through anchor, unit direction) to a body-frame point moved into
/// the world by the pose, times weight (LOAM's edge residual).
class PointToLineFactor : public ceres::SizedCostFunction<3, kPoseSize> {
 public:
  PointToLineFactor(const Eigen::Vector3d& point, const Eigen::Vector3d& anchor,
                    const Eigen::Vector3d& direction, double weight);
  static ceres::CostFunction* Create(const Eigen::Vector3d& point, const Eigen::Vector3d& anchor,
                                     const Eigen::Vector3d& direction, double weight);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d point_;
  Eigen::Vector3d anchor_;
  Eigen::Matrix3d projector_;  ///< I - u u^T
  double weight_;
};

}  // namespace lidar_active_slam::lio
