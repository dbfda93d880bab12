#include "lidar_active_slam/lio/factors/point_to_plane_factor.hpp"

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

PointToPlaneFactor::PointToPlaneFactor(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                       double d, double weight)
    : point_(point), normal_(normal), d_(d), weight_(weight) {}

ceres::CostFunction* PointToPlaneFactor::Create(const Eigen::Vector3d& point,
                                                const Eigen::Vector3d& normal, double d,
                                                double weight) {
  return new PointToPlaneFactor(point, normal, d, weight);
}

bool PointToPlaneFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const Eigen::Matrix3d r = poseRotation(parameters[0]).toRotationMatrix();
  const Eigen::Vector3d world = r * point_ + posePosition(parameters[0]);
  residuals[0] = weight_ * (normal_.dot(world) + d_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, kPoseSize, Eigen::RowMajor>> j(jacobians[0]);
    j.setZero();
    j.leftCols<3>() = weight_ * normal_.transpose();
    j.middleCols<3>(3) = -weight_ * normal_.transpose() * r * hat(point_);
  }
  return true;
}

}  // namespace lidar_active_slam::lio
