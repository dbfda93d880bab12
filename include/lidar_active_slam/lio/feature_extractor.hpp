#pragma once

#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/lio/lio_config.hpp"

namespace lidar_active_slam::lio {

/// The LOAM features of one sweep (indices into the preprocessed points).
struct ScanFeatures {
  std::vector<std::size_t> edges;
  std::vector<std::size_t> planes;
};

/// LOAM feature selection (Zhang and Singh, sec. V-A): per ring, the curvature c of every point
/// from its five neighbours on each side; per sector the sharpest points above edge_curvature
/// become edges and the flattest below plane_curvature planar points, with neighbours of a chosen
/// point suppressed, and points on an occluded side of a depth jump or on a surface nearly parallel
/// to the beam rejected.
class FeatureExtractor {
 public:
  explicit FeatureExtractor(const LioConfig& config);
  ScanFeatures extract(const std::vector<common::LidarPoint>& points) const;

 private:
  void extractRing(const std::vector<common::LidarPoint>& points,
                   const std::vector<std::size_t>& ring, ScanFeatures* features) const;

  LioConfig config_;
};

}  // namespace lidar_active_slam::lio
