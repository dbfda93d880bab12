#include "lidar_active_slam/lio/factors/imu_factor.hpp"

#include <utility>

#include <Eigen/Cholesky>

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

ImuFactor::ImuFactor(std::shared_ptr<const ImuPreintegration> preintegration,
                     const Eigen::Vector3d& gravity)
    : preintegration_(std::move(preintegration)), gravity_(gravity) {
  // Whitening: r^T P^-1 r = |L^T r|^2 with P^-1 = L L^T.
  const ImuPreintegration::Matrix15 information = preintegration_->covariance().inverse();
  sqrt_information_ =
      Eigen::LLT<ImuPreintegration::Matrix15>(0.5 * (information + information.transpose()))
          .matrixL()
          .transpose();
}

ceres::CostFunction* ImuFactor::Create(std::shared_ptr<const ImuPreintegration> preintegration,
                                       const Eigen::Vector3d& gravity) {
  return new ImuFactor(std::move(preintegration), gravity);
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const Eigen::Vector3d pi = posePosition(parameters[0]);
  const Eigen::Matrix3d ri = poseRotation(parameters[0]).toRotationMatrix();
  const Eigen::Map<const Eigen::Vector3d> vi(parameters[1]);
  const Eigen::Map<const Eigen::Vector3d> bai(parameters[1] + 3);
  const Eigen::Map<const Eigen::Vector3d> bgi(parameters[1] + 6);
  const Eigen::Vector3d pj = posePosition(parameters[2]);
  const Eigen::Matrix3d rj = poseRotation(parameters[2]).toRotationMatrix();
  const Eigen::Map<const Eigen::Vector3d> vj(parameters[3]);
  const Eigen::Map<const Eigen::Vector3d> baj(parameters[3] + 3);
  const Eigen::Map<const Eigen::Vector3d> bgj(parameters[3] + 6);

  const ImuPreintegration& pre = *preintegration_;
  const double dt = pre.deltaTime();
  const Eigen::Vector3d dbg = bgi - pre.linearisedGyroBias();
  const ImuPreintegration::Matrix15& jac = pre.jacobian();
  const Eigen::Matrix3d j_r_bg = jac.block<3, 3>(3, 12);
  const Eigen::Matrix3d corrected_rotation = pre.correctedRotation(bgi);

  // Forster et al., eq. 45.
  const Eigen::Vector3d position_term =
      ri.transpose() * (pj - pi - vi * dt - 0.5 * gravity_ * dt * dt);
  const Eigen::Vector3d velocity_term = ri.transpose() * (vj - vi - gravity_ * dt);
  Eigen::Matrix<double, 15, 1> r;
  r.segment<3>(0) = position_term - pre.correctedPosition(bai, bgi);
  r.segment<3>(3) = logSo3(corrected_rotation.transpose() * ri.transpose() * rj);
  r.segment<3>(6) = velocity_term - pre.correctedVelocity(bai, bgi);
  r.segment<3>(9) = baj - bai;
  r.segment<3>(12) = bgj - bgi;
  Eigen::Map<Eigen::Matrix<double, 15, 1>> out(residuals);
  out = sqrt_information_ * r;
  if (jacobians == nullptr) return true;

  const Eigen::Vector3d r_rot = r.segment<3>(3);
  const Eigen::Matrix3d jr_inv = rightJacobianInverse(r_rot);
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 15, kPoseSize, Eigen::RowMajor>> j(jacobians[0]);
    Eigen::Matrix<double, 15, kPoseSize> raw = Eigen::Matrix<double, 15, kPoseSize>::Zero();
    raw.block<3, 3>(0, 0) = -ri.transpose();
    raw.block<3, 3>(0, 3) = hat(position_term);
    raw.block<3, 3>(3, 3) = -jr_inv * rj.transpose() * ri;
    raw.block<3, 3>(6, 3) = hat(velocity_term);
    j = sqrt_information_ * raw;
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 15, kSpeedBiasSize, Eigen::RowMajor>> j(jacobians[1]);
    Eigen::Matrix<double, 15, kSpeedBiasSize> raw =
        Eigen::Matrix<double, 15, kSpeedBiasSize>::Zero();
    raw.block<3, 3>(0, 0) = -ri.transpose() * dt;
    raw.block<3, 3>(0, 3) = -jac.block<3, 3>(0, 9);
    raw.block<3, 3>(0, 6) = -jac.block<3, 3>(0, 12);
    raw.block<3, 3>(3, 6) =
        -jr_inv * expSo3(r_rot).transpose() * rightJacobian(j_r_bg * dbg) * j_r_bg;
    raw.block<3, 3>(6, 0) = -ri.transpose();
    raw.block<3, 3>(6, 3) = -jac.block<3, 3>(6, 9);
    raw.block<3, 3>(6, 6) = -jac.block<3, 3>(6, 12);
    raw.block<3, 3>(9, 3) = -Eigen::Matrix3d::Identity();
    raw.block<3, 3>(12, 6) = -Eigen::Matrix3d::Identity();
    j = sqrt_information_ * raw;
  }
  if (jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 15, kPoseSize, Eigen::RowMajor>> j(jacobians[2]);
    Eigen::Matrix<double, 15, kPoseSize> raw = Eigen::Matrix<double, 15, kPoseSize>::Zero();
    raw.block<3, 3>(0, 0) = ri.transpose();
    raw.block<3, 3>(3, 3) = jr_inv;
    j = sqrt_information_ * raw;
  }
  if (jacobians[3] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 15, kSpeedBiasSize, Eigen::RowMajor>> j(jacobians[3]);
    Eigen::Matrix<double, 15, kSpeedBiasSize> raw =
        Eigen::Matrix<double, 15, kSpeedBiasSize>::Zero();
    raw.block<3, 3>(6, 0) = ri.transpose();
    raw.block<3, 3>(9, 3) = Eigen::Matrix3d::Identity();
    raw.block<3, 3>(12, 6) = Eigen::Matrix3d::Identity();
    j = sqrt_information_ * raw;
  }
  return true;
}

}  // namespace lidar_active_slam::lio
