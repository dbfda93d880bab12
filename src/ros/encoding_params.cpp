#include "lidar_active_slam/ros/encoding_params.hpp"

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/ros/cloud_conversion_params.hpp"

#include <cmath>
#include <stdexcept>

namespace lidar_active_slam::ros_conversions {

DepthImageNodeConfig loadDepthImageNodeConfig(const ParamReader& params) {
  DepthImageNodeConfig config;
  params.get("input_topic", &config.input_topic);
  params.get("output_topic", &config.output_topic);
  params.get("view_topic", &config.view_topic);
  params.get("view_near_range", &config.view.near_range);
  params.get("view_far_range", &config.view.far_range);
  params.get("view_row_scale", &config.view.row_scale);
  params.get("input_silence_warning", &config.input_silence_warning);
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
  config.cloud = loadCloudConversionConfig(params);

  if (config.input_topic.empty()) throw std::invalid_argument("input_topic is empty");
  if (config.output_topic.empty()) throw std::invalid_argument("output_topic is empty");
  const std::string why = encoder.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  const std::string view_why = config.view.validate();
  if (!view_why.empty()) throw std::invalid_argument(view_why);
  if (!std::isfinite(config.input_silence_warning) || config.input_silence_warning <= 0.0) {
    throw std::invalid_argument(
        common::badValue("input_silence_warning", config.input_silence_warning, "must be > 0 s"));
  }
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
