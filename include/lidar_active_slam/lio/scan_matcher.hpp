#pragma once

#include <vector>

#include <ceres/problem.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/lio/lio_config.hpp"
#include "lidar_active_slam/lio/voxel_map.hpp"

namespace lidar_active_slam::lio {

/// A body-frame point and the world plane it lies on.
struct PlaneMatch {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
  double d;
};
/// A body-frame point and the world line (edge) it lies on.
struct LineMatch {
  Eigen::Vector3d point;
  Eigen::Vector3d anchor;
  Eigen::Vector3d direction;
};
struct ScanMatches {
  std::vector<PlaneMatch> planes;
  std::vector<LineMatch> lines;
  std::size_t size() const { return planes.size() + lines.size(); }
};

/// The two local maps LOAM keeps: planar points and edge points, in the world frame.
struct LocalMaps {
  VoxelMap planes;
  VoxelMap edges;
  explicit LocalMaps(const LioConfig& config)
      : planes(config.map_voxel_size, config.map_points_per_voxel),
        edges(config.map_voxel_size, config.map_points_per_voxel) {}
};

/// Scan-to-map data association and the LiDAR residuals of one pose (the "register" step of the
/// kiss-icp pipeline, with LOAM's point-to-plane and point-to-line residuals).
class ScanMatcher {
 public:
  explicit ScanMatcher(const LioConfig& config);

  /// Planes and lines of the maps near each body point moved into the world by pose.
  ScanMatches associate(const LocalMaps& maps, const std::vector<Eigen::Vector3d>& plane_points,
                        const std::vector<Eigen::Vector3d>& edge_points,
                        const Eigen::Isometry3d& pose) const;
  /// The matches as residuals on pose_block (see PoseManifold), each under a Huber loss, all in
  /// one Ceres block (ScanFactor); nothing is added when there are none.
  void addResiduals(const ScanMatches& matches, double* pose_block, ceres::Problem* problem) const;
  /// Eigenvalues (ascending) of J^T J of the unweighted residuals with respect to the pose's
  /// tangent (translation, rotation): small ones mark directions the scan does not constrain.
  Eigen::Matrix<double, 6, 1> normalEigenvalues(const ScanMatches& matches,
                                                const Eigen::Isometry3d& pose) const;
  /// LiDAR-only registration of a scan to the maps from initial (rounds of association, each
  /// followed by a Ceres solve).
  Eigen::Isometry3d align(const LocalMaps& maps, const std::vector<Eigen::Vector3d>& plane_points,
                          const std::vector<Eigen::Vector3d>& edge_points,
                          const Eigen::Isometry3d& initial, int rounds) const;

 private:
  LioConfig config_;
};

/// A pose block (x y z qx qy qz qw) from an isometry and back.
void toPoseBlock(const Eigen::Isometry3d& pose, double* block);
Eigen::Isometry3d fromPoseBlock(const double* block);

}  // namespace lidar_active_slam::lio
