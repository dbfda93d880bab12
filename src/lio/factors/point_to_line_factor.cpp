#include "lidar_active_slam/lio/factors/point_to_line_factor.hpp"

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

PointToLineFactor::PointToLineFactor(const Eigen::Vector3d& point, const Eigen::Vector3d& anchor,
                                     const Eigen::Vector3d& direction, double weight)
    : point_(point),
      anchor_(anchor),
      projector_(Eigen::Matrix3d::Identity() -
                 direction.normalized() * direction.normalized().transpose()),
      weight_(weight) {}

ceres::CostFunction* PointToLineFactor::Create(const Eigen::Vector3d& point,
                                               const Eigen::Vector3d& anchor,
                                               const Eigen::Vector3d& direction, double weight) {
  return new PointToLineFactor(point, anchor, direction, weight);
}

bool PointToLineFactor::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const Eigen::Matrix3d r = poseRotation(parameters[0]).toRotationMatrix();
  const Eigen::Vector3d world = r * point_ + posePosition(parameters[0]);
  Eigen::Map<Eigen::Vector3d> res(residuals);
  res = weight_ * projector_ * (world - anchor_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor>> j(jacobians[0]);
    j.setZero();
    j.leftCols<3>() = weight_ * projector_;
    j.middleCols<3>(3) = -weight_ * projector_ * r * hat(point_);
  }
  return true;
}

}  // namespace lidar_active_slam::lio
