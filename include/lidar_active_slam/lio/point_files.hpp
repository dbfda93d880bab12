#pragma once

#include <string>
#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"

namespace lidar_active_slam::lio {

/// A KITTI velodyne scan: float32 x, y, z, intensity per point, little-endian, nothing else (no
/// ring, no time). Throws std::runtime_error naming the file when it cannot be read or its size is
/// not a whole number of points.
common::LidarScan readKittiBin(const std::string& path, double stamp);
/// Writes points as a KITTI .bin (x, y, z, intensity). Throws std::runtime_error on failure.
void writeKittiBin(const std::string& path, const std::vector<common::LidarPoint>& points);

/// A binary little-endian PLY whose vertices are float properties starting with x, y, z (an
/// intensity property is kept when present; others are skipped), as CloudCompare writes them.
/// Throws std::runtime_error naming the file and the reason for anything else.
std::vector<common::LidarPoint> readPly(const std::string& path);

}  // namespace lidar_active_slam::lio
