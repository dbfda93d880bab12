#pragma once

namespace lidar_active_slam::common {

/// The obstacle band: heights above the ground under the robot where something blocks the
/// Scout-mini, from its ground clearance (107 mm: lower things pass under the body or are climbed
/// by the wheels) to the top of the VLP-16 on its 0.32 m mount. The one definition behind the
/// simulator's collision body (DriveConfig), the ground truth (GroundTruthMapConfig) and the
/// mapper's ground / obstacle / overhead split (ProjectionConfig): a table top at 0.7 m is free
/// in all three, a 0.3 m box blocks in all three.
constexpr double kObstacleBandLow = 0.10;   ///< m
constexpr double kObstacleBandHigh = 0.40;  ///< m

}  // namespace lidar_active_slam::common
