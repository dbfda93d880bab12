#pragma once

#include <ceres/sized_cost_function.h>

#include "lidar_active_slam/lio/pose_manifold.hpp"

namespace lidar_active_slam::lio {

/// The soft planar-motion constraint of a ground vehicle between consecutive frames i and j: the
/// height change in frame i's axes and the roll and pitch parts of the relative rotation should be
/// zero, each within its sigma. Relative, so a constant slope costs nothing: only a change of slope
/// (a bump, the start of a ramp) is penalised, and softly.
class GroundFactor : public ceres::SizedCostFunction<3, kPoseSize, kPoseSize> {
 public:
  GroundFactor(double height_sigma, double tilt_sigma);
  static ceres::CostFunction* Create(double height_sigma, double tilt_sigma);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double height_weight_;
  double tilt_weight_;
};

}  // namespace lidar_active_slam::lio
