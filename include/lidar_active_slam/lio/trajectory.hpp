#pragma once

#include <string>
#include <vector>

#include "lidar_active_slam/lio/deskew.hpp"

namespace lidar_active_slam::lio {

/// A trajectory: stamped poses, in time order.
using Trajectory = std::vector<TimedPose>;

/// TUM format: "stamp x y z qx qy qz qw" per line, '#' comments. Throws std::runtime_error naming
/// the file and line on a malformed line or a missing file.
Trajectory readTum(const std::string& path);
/// False when the file cannot be written.
bool writeTum(const std::string& path, const Trajectory& trajectory);
/// KITTI format: the first three rows of the 4 x 4 pose, row-major, per line (no stamps).
bool writeKitti(const std::string& path, const Trajectory& trajectory);

/// Length of the polyline through the positions.
double pathLength(const Trajectory& trajectory);

/// The reference pose at t, interpolated between its neighbours; false when t lies outside it or
/// its neighbours are more than max_gap apart.
bool interpolate(const Trajectory& reference, double t, double max_gap, Eigen::Isometry3d* pose);

/// What trajectory_eval reports (the JSON keys).
struct TrajectoryErrors {
  double ate_rmse_m = 0.0;                ///< after Umeyama (SE(3)) alignment
  double ate_rmse_percent_of_path = 0.0;  ///< of the reference path over the matched poses
  double rpe_trans_percent = 0.0;         ///< mean over 10 m segments
  double rpe_rot_deg_per_m = 0.0;
  /// At the last pose, both started at the same position and heading (position + yaw, as
  /// rpg_trajectory_evaluation aligns VIO: roll and pitch are observable through gravity, so an
  /// odometry's z axis is its estimate of up and a tilt of its frame is a height error).
  double final_height_error_m = 0.0;
  /// The same with the full start pose aligned (an initial roll/pitch error then tilts the whole
  /// estimate).
  double final_height_error_6dof_start_m = 0.0;
  double path_length_m = 0.0;
  std::size_t matched_poses = 0;
};

/// Errors of estimate against reference; poses are matched by stamp (max_gap between reference
/// poses). Throws std::invalid_argument when fewer than three poses match.
TrajectoryErrors evaluateTrajectory(const Trajectory& estimate, const Trajectory& reference,
                                    double segment_length = 10.0, double max_gap = 0.1);

}  // namespace lidar_active_slam::lio
