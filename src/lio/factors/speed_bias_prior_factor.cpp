#include "lidar_active_slam/lio/factors/speed_bias_prior_factor.hpp"

namespace lidar_active_slam::lio {

SpeedBiasPriorFactor::SpeedBiasPriorFactor(const Eigen::Matrix<double, kSpeedBiasSize, 1>& mean,
                                           double velocity_sigma, double accel_bias_sigma,
                                           double gyro_bias_sigma)
    : mean_(mean) {
  weight_ << Eigen::Vector3d::Constant(1.0 / velocity_sigma),
      Eigen::Vector3d::Constant(1.0 / accel_bias_sigma),
      Eigen::Vector3d::Constant(1.0 / gyro_bias_sigma);
}

ceres::CostFunction* SpeedBiasPriorFactor::Create(
    const Eigen::Matrix<double, kSpeedBiasSize, 1>& mean, double velocity_sigma,
    double accel_bias_sigma, double gyro_bias_sigma) {
  return new SpeedBiasPriorFactor(mean, velocity_sigma, accel_bias_sigma, gyro_bias_sigma);
}

bool SpeedBiasPriorFactor::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  const Eigen::Map<const Eigen::Matrix<double, kSpeedBiasSize, 1>> x(parameters[0]);
  Eigen::Map<Eigen::Matrix<double, kSpeedBiasSize, 1>> r(residuals);
  r = weight_.cwiseProduct(x - mean_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, kSpeedBiasSize, kSpeedBiasSize, Eigen::RowMajor>> j(
        jacobians[0]);
    j = weight_.asDiagonal();
  }
  return true;
}

}  // namespace lidar_active_slam::lio
