#pragma once

#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include "lidar_active_slam/encoding/depth_image.hpp"

namespace lidar_active_slam::ros_conversions {

/// A depth image as sensor_msgs/Image 32FC1 (metres), row 0 first, host byte order.
sensor_msgs::Image toImageMsg(const encoding::DepthImage& image, const std_msgs::Header& header);

/// The inverse of toImageMsg; throws std::invalid_argument for another encoding or a short buffer.
encoding::DepthImage fromImageMsg(const sensor_msgs::Image& msg);

}  // namespace lidar_active_slam::ros_conversions
