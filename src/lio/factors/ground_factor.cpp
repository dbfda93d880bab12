#include "lidar_active_slam/lio/factors/ground_factor.hpp"

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

GroundFactor::GroundFactor(double height_sigma, double tilt_sigma)
    : height_weight_(1.0 / height_sigma), tilt_weight_(1.0 / tilt_sigma) {}

ceres::CostFunction* GroundFactor::Create(double height_sigma, double tilt_sigma) {
  return new GroundFactor(height_sigma, tilt_sigma);
}

bool GroundFactor::Evaluate(double const* const* parameters, double* residuals,
                            double** jacobians) const {
  const Eigen::Matrix3d ri = poseRotation(parameters[0]).toRotationMatrix();
  const Eigen::Matrix3d rj = poseRotation(parameters[1]).toRotationMatrix();
  const Eigen::Vector3d step =
      ri.transpose() * (posePosition(parameters[1]) - posePosition(parameters[0]));
  const Eigen::Vector3d relative = logSo3(ri.transpose() * rj);
  residuals[0] = height_weight_ * step.z();
  residuals[1] = tilt_weight_ * relative.x();
  residuals[2] = tilt_weight_ * relative.y();
  if (jacobians == nullptr) return true;
  const Eigen::Matrix3d jr_inv = rightJacobianInverse(relative);
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor>> j(jacobians[0]);
    j.setZero();
    j.block<1, 3>(0, 0) = -height_weight_ * e3.transpose() * ri.transpose();
    j.block<1, 3>(0, 3) = height_weight_ * e3.transpose() * hat(step);
    j.block<2, 3>(1, 3) = -tilt_weight_ * (jr_inv * rj.transpose() * ri).topRows<2>();
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor>> j(jacobians[1]);
    j.setZero();
    j.block<1, 3>(0, 0) = height_weight_ * e3.transpose() * ri.transpose();
    j.block<2, 3>(1, 3) = tilt_weight_ * jr_inv.topRows<2>();
  }
  return true;
}

}  // namespace lidar_active_slam::lio
