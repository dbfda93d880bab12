#pragma once

#include <string>

#include <Eigen/Core>

#include "lidar_active_slam/lio/imu_preintegration.hpp"

namespace lidar_active_slam::lio {

/// Every setting of the odometry, with the defaults for the simulated Scout-mini and VLP-16.
struct LioConfig {
  // Preprocessing.
  double min_range = 1.0;    ///< m, blind zone around the sensor (the robot's own body)
  double max_range = 80.0;   ///< m
  double scan_period = 0.1;  ///< s per revolution, for azimuth-derived point times
  bool clockwise = true;     ///< spin direction seen from above, for azimuth-derived times
  int rings = 16;            ///< beams, for elevation-derived rings when the cloud has none
  double lowest_elevation = -0.261799387799;  ///< rad, ring 0
  double highest_elevation = 0.261799387799;  ///< rad, ring rings - 1
  double plane_voxel_size = 0.5;              ///< m, downsampling of the planar points
  double edge_voxel_size = 0.3;               ///< m, downsampling of the edge points

  // LOAM features.
  int sectors = 6;                ///< per ring
  int edges_per_sector = 4;       ///< sharpest points kept per sector
  double edge_curvature = 1.0;    ///< m^2, LOAM's c above which a point is an edge
  double plane_curvature = 0.1;   ///< m^2, c below which a point is planar
  bool all_points_planar = true;  ///< every downsampled point may give a plane (FAST-LIO)

  // Extrinsics: the estimated body frame is the IMU's.
  Eigen::Vector3d lidar_in_imu_xyz{0.0, 0.0, 0.17};  ///< m
  Eigen::Vector3d lidar_in_imu_rpy{0.0, 0.0, 0.0};   ///< rad
  Eigen::Vector3d imu_in_base_xyz{0.0, 0.0, 0.15};   ///< m
  Eigen::Vector3d imu_in_base_rpy{0.0, 0.0, 0.0};    ///< rad

  // IMU.
  bool use_imu = true;  ///< false: LiDAR-only with constant-velocity prediction
  ImuNoise imu_noise;
  double gravity = 9.80665;             ///< m/s^2
  double max_imu_gap = 0.05;            ///< s between readings before the IMU counts as dropped out
  double init_duration = 0.5;           ///< s of rest that initialisation averages
  double init_max_gyro = 0.05;          ///< rad/s, above it the robot is not at rest
  double init_max_accel_stddev = 0.3;   ///< m/s^2, above it the robot is not at rest
  double reintegrate_accel_bias = 0.1;  ///< m/s^2 of bias change before re-integration
  double reintegrate_gyro_bias = 0.01;  ///< rad/s

  // Sliding window.
  int window_size = 4;                   ///< frames, the oldest pose fixed
  double prior_velocity_sigma = 0.05;    ///< m/s, prior on the oldest frame's velocity
  double prior_accel_bias_sigma = 0.02;  ///< m/s^2, ... its accelerometer bias
  double prior_gyro_bias_sigma = 0.002;  ///< rad/s, ... its gyro bias
  int old_frame_matches = 300;          ///< LiDAR residuals kept for each older frame of the window
  int solver_iterations = 4;            ///< Ceres iterations per association round
  int association_rounds = 2;           ///< re-associations of the newest frame per scan
  double huber_loss = 0.1;              ///< m, robust loss scale of the LiDAR residuals
  double max_plane_distance = 1.0;      ///< m, farthest neighbour of a plane correspondence
  double max_plane_residual = 0.5;      ///< m, a point farther from its plane is not matched
  double plane_thickness = 0.1;         ///< m, largest plane-fit deviation accepted
  int neighbours = 5;                   ///< map points per correspondence
  double lidar_sigma = 0.05;            ///< m, LiDAR residual noise (weights against the IMU)
  bool ground_constraint = true;        ///< SE(2)-style soft planar-motion factor
  double ground_height_sigma = 0.02;    ///< m per frame
  double ground_tilt_sigma = 0.02;      ///< rad per frame
  double degeneracy_eigenvalue = 50.0;  ///< smallest normal-equation eigenvalue of a good scan

  // Recovery.
  double max_speed = 5.0;       ///< m/s; faster means the solution diverged
  double max_accel_bias = 1.0;  ///< m/s^2
  double max_gyro_bias = 0.2;   ///< rad/s

  // Local map.
  double map_voxel_size = 1.0;         ///< m, voxel of the hash map
  int map_points_per_voxel = 20;       ///< points kept per voxel
  double map_radius = 100.0;           ///< m, voxels farther from the robot are dropped
  double global_map_voxel_size = 0.2;  ///< m, downsampled global map saved as PCD

  /// "" when every value is usable, else which one is wrong and why.
  std::string validate() const;
};

}  // namespace lidar_active_slam::lio
