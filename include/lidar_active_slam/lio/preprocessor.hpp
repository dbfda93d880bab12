#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/lio/lio_config.hpp"

namespace lidar_active_slam::lio {

/// The points of one sweep that odometry uses, each with a ring and a time after the stamp.
struct PreprocessedScan {
  double stamp = 0.0;     ///< s, LidarScan::stamp
  double end_time = 0.0;  ///< s, stamp + the latest point time: the frame the sweep is moved to
  std::vector<common::LidarPoint> points;  ///< sensor frame, kept in input (firing) order
  std::size_t dropped_nonfinite = 0;
  std::size_t dropped_range = 0;
  std::size_t dropped_ring = 0;  ///< elevation outside the beam fan
};

/// Range and blind-zone filter, and the ring and time of every point: from the cloud's fields when
/// present, else from the elevation (for the configured beam fan) and the azimuth (the fraction of
/// a revolution swept since the first point).
class ScanPreprocessor {
 public:
  explicit ScanPreprocessor(const LioConfig& config);
  PreprocessedScan process(const common::LidarScan& scan) const;

 private:
  LioConfig config_;
};

/// One point per occupied voxel of size: the one nearest the voxel centre.
std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points,
                                             double size);

}  // namespace lidar_active_slam::lio
