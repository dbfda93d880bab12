#pragma once

#include <string>

#include "lidar_active_slam/encoding/depth_image.hpp"
#include "lidar_active_slam/encoding/depth_image_view.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything depth_image_node reads from its parameters.
struct DepthImageNodeConfig {
  std::string input_topic = "/velodyne_points";
  std::string output_topic = "/active_slam/depth_image";
  /// mono8 picture of the image for people (rviz); "" = not published.
  std::string view_topic = "/active_slam/depth_image_view";
  encoding::DepthViewConfig view;
  double input_silence_warning = 3.0;  ///< s without a cloud before the node says so
  encoding::DepthImageConfig encoder;
  CloudConversionConfig cloud;
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
DepthImageNodeConfig loadDepthImageNodeConfig(const ParamReader& params);

}  // namespace lidar_active_slam::ros_conversions
