#include "lidar_active_slam/lio/pose_manifold.hpp"

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<Eigen::Vector3d> p(x_plus_delta);
  Eigen::Map<Eigen::Quaterniond> q(x_plus_delta + 3);
  const Eigen::Map<const Eigen::Vector3d> dp(delta);
  const Eigen::Map<const Eigen::Vector3d> dphi(delta + 3);
  p = posePosition(x) + dp;
  q = (poseRotation(x) * Eigen::Quaterniond(expSo3(dphi))).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> j(jacobian);
  j.setZero();
  j.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Eigen::Vector3d> dp(y_minus_x);
  Eigen::Map<Eigen::Vector3d> dphi(y_minus_x + 3);
  dp = posePosition(y) - posePosition(x);
  dphi = logSo3((poseRotation(x).conjugate() * poseRotation(y)).toRotationMatrix());
  return true;
}

bool PoseManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> j(jacobian);
  j.setZero();
  j.leftCols<6>().setIdentity();
  return true;
}

}  // namespace lidar_active_slam::lio
