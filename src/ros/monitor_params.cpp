#include "lidar_active_slam/ros/monitor_params.hpp"

#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::ros_conversions {

MonitorNodeConfig loadMonitorNodeConfig(const ParamReader& params) {
  MonitorNodeConfig config;
  params.get("exploration_topic", &config.exploration_topic);
  params.get("odometry_topic", &config.odometry_topic);
  params.get("collision_topic", &config.collision_topic);
  params.get("map_topic", &config.map_topic);
  params.get("ground_truth_topic", &config.ground_truth_topic);
  params.get("input_silence_warning", &config.input_silence_warning);
  params.get("output_dir", &config.output_dir);
  params.get("duration", &config.duration);
  params.get("stop_on_success", &config.stop_on_success);
  params.get("success_ratio", &config.record.success_ratio);
  params.get("min_pose_spacing", &config.record.min_pose_spacing);
  for (const auto& [name, value] :
       {std::pair<const char*, const std::string&>{"exploration_topic", config.exploration_topic},
        {"odometry_topic", config.odometry_topic},
        {"map_topic", config.map_topic},
        {"output_dir", config.output_dir}}) {
    if (value.empty()) throw std::invalid_argument(std::string(name) + " is empty");
  }
  if (!std::isfinite(config.input_silence_warning) || config.input_silence_warning <= 0.0) {
    throw std::invalid_argument(
        common::badValue("input_silence_warning", config.input_silence_warning, "must be > 0 s"));
  }
  if (!std::isfinite(config.duration) || config.duration < 0.0) {
    throw std::invalid_argument(
        common::badValue("duration", config.duration, "must be >= 0 seconds (0 = until shutdown)"));
  }
  const std::string why = config.record.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
