#include "lidar_active_slam/lio/factors/scan_factor.hpp"

#include <cmath>

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

void huberRowScale(double s, double huber_sq, double* f, double* df_ds) {
  if (s <= huber_sq) {
    *f = 1.0;
    *df_ds = 0.0;
    return;
  }
  // rho(s) = 2 c sqrt(s) - c^2 (Ceres' HuberLoss), g = rho / s, f = sqrt(g).
  const double c = std::sqrt(huber_sq);
  const double root = std::sqrt(s);
  const double g = (2.0 * c * root - huber_sq) / s;
  const double dg_ds = (huber_sq - c * root) / (s * s);
  *f = std::sqrt(g);
  *df_ds = dg_ds / (2.0 * *f);
}

ScanFactor::ScanFactor(const ScanMatches& matches, double weight, double huber_scale)
    : planes_(matches.planes), weight_(weight), huber_sq_(huber_scale * huber_scale) {
  line_points_.reserve(matches.lines.size());
  line_anchors_.reserve(matches.lines.size());
  line_projectors_.reserve(matches.lines.size());
  for (const LineMatch& m : matches.lines) {
    const Eigen::Vector3d u = m.direction.normalized();
    line_points_.push_back(m.point);
    line_anchors_.push_back(m.anchor);
    line_projectors_.push_back(Eigen::Matrix3d::Identity() - u * u.transpose());
  }
  set_num_residuals(static_cast<int>(planes_.size() + 3 * line_points_.size()));
  mutable_parameter_block_sizes()->push_back(kPoseSize);
}

ceres::CostFunction* ScanFactor::Create(const ScanMatches& matches, double weight,
                                        double huber_scale) {
  return new ScanFactor(matches, weight, huber_scale);
}

bool ScanFactor::Evaluate(double const* const* parameters, double* residuals,
                          double** jacobians) const {
  const Eigen::Matrix3d r = poseRotation(parameters[0]).toRotationMatrix();
  const Eigen::Vector3d t = posePosition(parameters[0]);
  double* jac = jacobians != nullptr ? jacobians[0] : nullptr;
  using Row = Eigen::Matrix<double, 1, kPoseSize>;
  double f = 1.0;
  double df_ds = 0.0;
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    const PlaneMatch& m = planes_[i];
    const double e = weight_ * (m.normal.dot(r * m.point + t) + m.d);
    huberRowScale(e * e, huber_sq_, &f, &df_ds);
    residuals[i] = f * e;
    if (jac == nullptr) continue;
    // d(f e)/de = f + 2 s df/ds.
    const double scale = weight_ * (f + 2.0 * e * e * df_ds);
    Eigen::Map<Row> j(jac + kPoseSize * i);
    j.leftCols<3>() = scale * m.normal.transpose();
    j.middleCols<3>(3) = -scale * m.normal.transpose() * r * hat(m.point);
    j(6) = 0.0;
  }
  const std::size_t offset = planes_.size();
  for (std::size_t i = 0; i < line_points_.size(); ++i) {
    const Eigen::Matrix3d& p = line_projectors_[i];
    const Eigen::Vector3d e = weight_ * p * (r * line_points_[i] + t - line_anchors_[i]);
    const double s = e.squaredNorm();
    huberRowScale(s, huber_sq_, &f, &df_ds);
    Eigen::Map<Eigen::Vector3d>(residuals + offset + 3 * i) = f * e;
    if (jac == nullptr) continue;
    // d(f e) = f de + e (df/ds) 2 e^T de, with de = weight P [I, -R hat(point)] dtangent.
    Eigen::Matrix<double, 3, 6> de;
    de.leftCols<3>() = weight_ * p;
    de.rightCols<3>() = -weight_ * p * r * hat(line_points_[i]);
    Eigen::Map<Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor>> j(jac + kPoseSize *
                                                                                 (offset + 3 * i));
    j.leftCols<6>() = f * de + (2.0 * df_ds) * e * (e.transpose() * de);
    j.col(6).setZero();
  }
  return true;
}

}  // namespace lidar_active_slam::lio
