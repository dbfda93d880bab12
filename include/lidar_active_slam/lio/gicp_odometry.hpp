#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lidar_active_slam::lio {

/// Settings of the reference odometry.
struct GicpOdometryConfig {
  double voxel_size = 0.5;          ///< m, downsampling of scans and map
  int map_scans = 10;               ///< recent scans that form the local map
  double max_correspondence = 1.5;  ///< m
  int max_iterations = 20;
  bool use_ndt = false;         ///< NDT instead of GICP
  double ndt_resolution = 1.0;  ///< m
};

/// The reference the issue measures against: PCL's Generalized-ICP, scan to a local map of the
/// latest scans (rebuilt each scan), constant-velocity initial guess, no IMU, no de-skew.
class GicpOdometry {
 public:
  explicit GicpOdometry(const GicpOdometryConfig& config);
  ~GicpOdometry();
  GicpOdometry(const GicpOdometry&) = delete;
  GicpOdometry& operator=(const GicpOdometry&) = delete;

  /// The sensor pose of this scan (sensor-frame points) in the frame of the first scan.
  Eigen::Isometry3d process(const std::vector<Eigen::Vector3d>& points);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lidar_active_slam::lio
