#include "lidar_active_slam/ros/image_conversion.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include <sensor_msgs/image_encodings.h>

namespace lidar_active_slam::ros_conversions {

sensor_msgs::Image toImageMsg(const encoding::DepthImage& image, const std_msgs::Header& header) {
  sensor_msgs::Image msg;
  msg.header = header;
  msg.height = static_cast<std::uint32_t>(image.height);
  msg.width = static_cast<std::uint32_t>(image.width);
  msg.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
  msg.is_bigendian = 0;
  msg.step = msg.width * sizeof(float);
  msg.data.resize(image.range.size() * sizeof(float));
  // memcpy from an empty vector's null data() is undefined even for 0 bytes (found by fuzzing).
  if (!msg.data.empty()) std::memcpy(msg.data.data(), image.range.data(), msg.data.size());
  return msg;
}

encoding::DepthImage fromImageMsg(const sensor_msgs::Image& msg) {
  if (msg.encoding != sensor_msgs::image_encodings::TYPE_32FC1) {
    throw std::invalid_argument("image encoding '" + msg.encoding + "', expected 32FC1");
  }
  if (msg.step < msg.width * sizeof(float) ||
      msg.data.size() < static_cast<std::size_t>(msg.step) * msg.height) {
    throw std::invalid_argument("image of " + std::to_string(msg.width) + " x " +
                                std::to_string(msg.height) + " has step " +
                                std::to_string(msg.step) + " and " +
                                std::to_string(msg.data.size()) + " bytes: too short");
  }
  encoding::DepthImage image;
  image.height = static_cast<int>(msg.height);
  image.width = static_cast<int>(msg.width);
  image.range.resize(static_cast<std::size_t>(msg.height) * msg.width);
  // No pixels: nothing to copy (and no memcpy to a null data(), no loop over 4e9 empty rows).
  if (image.range.empty()) return image;
  for (std::uint32_t row = 0; row < msg.height; ++row) {
    std::memcpy(image.range.data() + static_cast<std::size_t>(row) * msg.width,
                msg.data.data() + static_cast<std::size_t>(row) * msg.step,
                msg.width * sizeof(float));
  }
  return image;
}

}  // namespace lidar_active_slam::ros_conversions
