#include "lidar_active_slam/ros/encoding_params.hpp"

#include <cmath>
#include <stdexcept>

namespace lidar_active_slam::ros_conversions {

DepthImageNodeConfig loadDepthImageNodeConfig(const ParamReader& params) {
  DepthImageNodeConfig config;
  params.get("input_topic", &config.input_topic);
  params.get("output_topic", &config.output_topic);
  encoding::DepthImageConfig& encoder = config.encoder;
  params.get("height", &encoder.height);
  params.get("width", &encoder.width);
  params.get("fov_up", &encoder.fov_up);
  params.get("fov_down", &encoder.fov_down);
  params.get("min_range", &encoder.min_range);
  params.get("max_range", &encoder.max_range);
  params.get("no_return_value", &encoder.no_return_value);
  std::string row_source = "auto";
  params.get("row_source", &row_source);
  encoder.row_source = encoding::parseRowSource(row_source);
  params.get("scan_period", &config.cloud.scan_period);
  params.get("clockwise", &config.cloud.clockwise);

  if (config.input_topic.empty()) throw std::invalid_argument("input_topic is empty");
  if (config.output_topic.empty()) throw std::invalid_argument("output_topic is empty");
  const std::string why = encoder.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  if (!std::isfinite(config.cloud.scan_period) || config.cloud.scan_period <= 0.0) {
    throw std::invalid_argument("scan_period = " + std::to_string(config.cloud.scan_period) +
                                ": must be > 0 seconds");
  }
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
