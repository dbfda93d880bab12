#pragma once

#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "lidar_active_slam/lio/pose_manifold.hpp"
#include "lidar_active_slam/lio/scan_matcher.hpp"

namespace lidar_active_slam::lio {

/// Every LiDAR residual of one frame in one Ceres block: the point-to-plane rows (one each) and
/// point-to-line rows (three each) of PointToPlaneFactor and PointToLineFactor, each match under
/// its own Huber loss. Ceres applies a loss to a whole block, so the loss is folded into the rows:
/// a match with whitened residual r and s = |r|^2 returns sqrt(rho(s) / s) r, whose squared norm
/// is Huber's rho(s) (the same cost as one HuberLoss block per match), with the exact Jacobian of
/// that. One block instead of thousands removes Ceres' per-block cost (problem construction, the
/// evaluation loop, the block-sparse Jacobian), which was most of the solve.
class ScanFactor : public ceres::CostFunction {
 public:
  ScanFactor(const ScanMatches& matches, double weight, double huber_scale);
  static ceres::CostFunction* Create(const ScanMatches& matches, double weight, double huber_scale);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::vector<PlaneMatch> planes_;
  std::vector<Eigen::Vector3d> line_points_;
  std::vector<Eigen::Vector3d> line_anchors_;
  std::vector<Eigen::Matrix3d> line_projectors_;  ///< I - u u^T
  double weight_;
  double huber_sq_;  ///< Huber's scale squared (whitened units)
};

/// Huber's rho(s) folded into a residual: the factor f = sqrt(rho(s) / s) and df/ds, for a
/// whitened squared norm s (f = 1, df/ds = 0 inside the quadratic region).
void huberRowScale(double s, double huber_sq, double* f, double* df_ds);

}  // namespace lidar_active_slam::lio
