#include "lidar_active_slam/ros/cloud_conversion_params.hpp"

#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::ros_conversions {

CloudConversionConfig loadCloudConversionConfig(const ParamReader& params) {
  CloudConversionConfig config;
  params.get("scan_period", &config.scan_period);
  params.get("clockwise", &config.clockwise);
  if (!std::isfinite(config.scan_period) || config.scan_period <= 0.0) {
    throw std::invalid_argument(
        common::badValue("scan_period", config.scan_period, "must be > 0 seconds"));
  }
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
