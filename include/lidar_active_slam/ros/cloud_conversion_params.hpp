#pragma once

#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam::ros_conversions {

/// The cloud-conversion settings every node that reads PointCloud2 shares (`scan_period`,
/// `clockwise`), read and validated in one place. Throws std::invalid_argument naming a bad value.
CloudConversionConfig loadCloudConversionConfig(const ParamReader& params);

}  // namespace lidar_active_slam::ros_conversions
