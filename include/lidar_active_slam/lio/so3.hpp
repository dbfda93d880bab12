#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lidar_active_slam::lio {

/// The skew-symmetric matrix of v: hat(v) * w = v x w.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// The exponential map of SO(3) (Rodrigues), exact near zero.
inline Eigen::Matrix3d expSo3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-9) return Eigen::Matrix3d::Identity() + hat(phi);
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

/// The logarithm of SO(3): the rotation vector of r.
inline Eigen::Vector3d logSo3(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  double angle = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (angle > M_PI) {
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  return angle * axis;
}

/// The right Jacobian of SO(3): Exp(phi + d) ~ Exp(phi) Exp(Jr(phi) d) (Forster et al., eq. 8).
inline Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d h = hat(phi);
  if (angle < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * h;
  const double a2 = angle * angle;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(angle)) / a2 * h +
         (angle - std::sin(angle)) / (a2 * angle) * h * h;
}

/// The inverse of rightJacobian(phi) (Forster et al., eq. 9).
inline Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d h = hat(phi);
  if (angle < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * h;
  const double a2 = angle * angle;
  return Eigen::Matrix3d::Identity() + 0.5 * h +
         (1.0 / a2 - (1.0 + std::cos(angle)) / (2.0 * angle * std::sin(angle))) * h * h;
}

}  // namespace lidar_active_slam::lio
