#include "lidar_active_slam/lio/scan_matcher.hpp"

#include <array>

#include <ceres/solver.h>
#include <Eigen/Eigenvalues>

#include "lidar_active_slam/lio/factors/scan_factor.hpp"
#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

void toPoseBlock(const Eigen::Isometry3d& pose, double* block) {
  Eigen::Map<Eigen::Vector3d> position(block);
  Eigen::Map<Eigen::Quaterniond> rotation(block + 3);
  position = pose.translation();
  rotation = Eigen::Quaterniond(pose.linear()).normalized();
}

Eigen::Isometry3d fromPoseBlock(const double* block) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = poseRotation(block).normalized().toRotationMatrix();
  pose.translation() = posePosition(block);
  return pose;
}

ScanMatcher::ScanMatcher(const LioConfig& config) : config_(config) {}

ScanMatches ScanMatcher::associate(const LocalMaps& maps,
                                   const std::vector<Eigen::Vector3d>& plane_points,
                                   const std::vector<Eigen::Vector3d>& edge_points,
                                   const Eigen::Isometry3d& pose) const {
  ScanMatches matches;
  matches.planes.reserve(plane_points.size());
  std::array<Eigen::Vector3d, 20> near;
  std::array<double, 20> sq;
  const int k = config_.neighbours;
  const double max_sq = config_.max_plane_distance * config_.max_plane_distance;
  for (const Eigen::Vector3d& p : plane_points) {
    const Eigen::Vector3d w = pose * p;
    if (maps.planes.nearest(w, k, near.data(), sq.data()) < k || sq[k - 1] > max_sq) continue;
    PlaneFit fit;
    if (!fitPlane(near.data(), k, config_.plane_thickness, &fit)) continue;
    if (std::abs(fit.normal.dot(w) + fit.d) > config_.max_plane_residual) continue;
    matches.planes.push_back({p, fit.normal, fit.d});
  }
  for (const Eigen::Vector3d& p : edge_points) {
    const Eigen::Vector3d w = pose * p;
    if (maps.edges.nearest(w, k, near.data(), sq.data()) < k || sq[k - 1] > max_sq) continue;
    LineFit fit;
    if (!fitLine(near.data(), k, &fit)) continue;
    const Eigen::Vector3d off = w - fit.anchor;
    if ((off - fit.direction.dot(off) * fit.direction).norm() > config_.max_plane_residual)
      continue;
    matches.lines.push_back({p, fit.anchor, fit.direction});
  }
  return matches;
}

void ScanMatcher::addResiduals(const ScanMatches& matches, double* pose_block,
                               ceres::Problem* problem) const {
  if (matches.size() == 0) return;
  const double weight = 1.0 / config_.lidar_sigma;
  // Huber on the whitened residual: quadratic within huber_loss metres, folded into one block.
  problem->AddResidualBlock(ScanFactor::Create(matches, weight, config_.huber_loss * weight),
                            nullptr, pose_block);
}

Eigen::Matrix<double, 6, 1> ScanMatcher::normalEigenvalues(const ScanMatches& matches,
                                                           const Eigen::Isometry3d& pose) const {
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d r = pose.linear();
  for (const PlaneMatch& m : matches.planes) {
    Eigen::Matrix<double, 1, 6> j;
    j << m.normal.transpose(), -m.normal.transpose() * r * hat(m.point);
    h += j.transpose() * j;
  }
  for (const LineMatch& m : matches.lines) {
    const Eigen::Matrix3d proj =
        Eigen::Matrix3d::Identity() - m.direction * m.direction.transpose();
    Eigen::Matrix<double, 3, 6> j;
    j << proj, -proj * r * hat(m.point);
    h += j.transpose() * j;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> solver(h, Eigen::EigenvaluesOnly);
  return solver.eigenvalues();
}

Eigen::Isometry3d ScanMatcher::align(const LocalMaps& maps,
                                     const std::vector<Eigen::Vector3d>& plane_points,
                                     const std::vector<Eigen::Vector3d>& edge_points,
                                     const Eigen::Isometry3d& initial, int rounds) const {
  std::array<double, kPoseSize> block;
  toPoseBlock(initial, block.data());
  for (int round = 0; round < rounds; ++round) {
    const ScanMatches matches =
        associate(maps, plane_points, edge_points, fromPoseBlock(block.data()));
    if (matches.size() < 6) break;
    ceres::Problem problem;
    problem.AddParameterBlock(block.data(), kPoseSize, new PoseManifold);
    addResiduals(matches, block.data(), &problem);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = config_.solver_iterations;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
  }
  return fromPoseBlock(block.data());
}

}  // namespace lidar_active_slam::lio
