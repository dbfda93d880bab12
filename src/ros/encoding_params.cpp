#include "lidar_active_slam/ros/encoding_params.hpp"

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/ros/cloud_conversion_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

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
  DepthDeskewParams& deskew = config.deskew;
  params.get("deskew", &deskew.mode);
  params.get("imu_topic", &deskew.imu_topic);
  params.get("odometry_topic", &deskew.odometry_topic);
  params.get("odometry_max_age", &deskew.odometry_max_age);
  params.get("max_imu_gap", &deskew.max_imu_gap);
  params.get("imu_buffer", &deskew.imu_buffer);
  static const char* const xyz[3] = {"x", "y", "z"};
  static const char* const rpy[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    params.get(std::string("lidar_in_imu_") + xyz[i], &deskew.lidar_in_imu_xyz[i]);
    params.get(std::string("lidar_in_imu_") + rpy[i], &deskew.lidar_in_imu_rpy[i]);
    params.get(std::string("imu_in_base_") + rpy[i], &deskew.imu_in_base_rpy[i]);
  }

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
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(deskew.lidar_in_imu_xyz[i]) || !std::isfinite(deskew.lidar_in_imu_rpy[i]) ||
        !std::isfinite(deskew.imu_in_base_rpy[i])) {
      throw std::invalid_argument("lidar_in_imu_* and imu_in_base_* must be finite");
    }
  }
  if (deskew.mode != "none" && deskew.mode != "imu") {
    throw std::invalid_argument("deskew = '" + deskew.mode + "': must be none or imu");
  }
  if (deskew.enabled() && deskew.imu_topic.empty()) {
    throw std::invalid_argument("imu_topic is empty (deskew: imu needs the IMU)");
  }
  if (!std::isfinite(deskew.odometry_max_age) || deskew.odometry_max_age <= 0.0) {
    throw std::invalid_argument(
        common::badValue("odometry_max_age", deskew.odometry_max_age, "must be > 0 s"));
  }
  if (!std::isfinite(deskew.max_imu_gap) || deskew.max_imu_gap <= 0.0 || deskew.max_imu_gap > 1.0) {
    throw std::invalid_argument(
        common::badValue("max_imu_gap", deskew.max_imu_gap, "must be in (0, 1] s"));
  }
  if (!std::isfinite(deskew.imu_buffer) || deskew.imu_buffer < 0.2 || deskew.imu_buffer > 60.0) {
    throw std::invalid_argument(
        common::badValue("imu_buffer", deskew.imu_buffer, "must be in [0.2, 60] s"));
  }
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
