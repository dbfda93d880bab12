#pragma once

#include <ceres/manifold.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lidar_active_slam::lio {

/// Size of a pose parameter block: position x y z, then quaternion x y z w (Eigen's order).
constexpr int kPoseSize = 7;
/// Size of a velocity-and-bias block: velocity (world), accelerometer bias, gyro bias.
constexpr int kSpeedBiasSize = 9;

/// The manifold of a pose block: tangent (dp, dphi) with p + dp in the world and R Exp(dphi)
/// (a right perturbation). The factors return their Jacobian with respect to that tangent in the
/// first six columns of the ambient one (the last column zero), so PlusJacobian is [I6; 0], as in
/// VINS-Mono's PoseLocalParameterization.
class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseSize; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

/// Views of a pose block.
inline Eigen::Map<const Eigen::Vector3d> posePosition(const double* pose) {
  return Eigen::Map<const Eigen::Vector3d>(pose);
}
inline Eigen::Map<const Eigen::Quaterniond> poseRotation(const double* pose) {
  return Eigen::Map<const Eigen::Quaterniond>(pose + 3);
}

}  // namespace lidar_active_slam::lio
