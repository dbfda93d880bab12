#include "lidar_active_slam/ros/safety_params.hpp"

#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::ros_conversions {

void loadSafetyFilterConfig(const ParamReader& params, const std::string& prefix,
                            exploration::SafetyFilterConfig* config) {
  exploration::SafetyFilterConfig& c = *config;
  params.get(prefix + "enabled", &c.enabled);
  for (const auto& [name, value] :
       {std::pair<const char*, double*>{"footprint_front", &c.footprint_front},
        {"footprint_rear", &c.footprint_rear},
        {"footprint_left", &c.footprint_left},
        {"footprint_right", &c.footprint_right},
        {"stop_margin", &c.stop_margin},
        {"linear_deceleration", &c.linear_deceleration},
        {"angular_deceleration", &c.angular_deceleration},
        {"reaction_time", &c.reaction_time},
        {"obstacle_speed", &c.obstacle_speed},
        {"min_obstacle_height", &c.min_obstacle_height},
        {"max_obstacle_height", &c.max_obstacle_height},
        {"base_link_height", &c.base_link_height},
        {"sensor_offset_x", &c.sensor_offset_x},
        {"sensor_offset_y", &c.sensor_offset_y},
        {"sensor_offset_z", &c.sensor_offset_z},
        {"path_step", &c.path_step}}) {
    params.get(prefix + name, value);
  }
  const std::string why = c.validate();
  if (!why.empty()) throw std::invalid_argument(prefix + why);
}

SafetyFilterNodeConfig loadSafetyFilterNodeConfig(const ParamReader& params) {
  SafetyFilterNodeConfig config;
  params.get("input_topic", &config.input_topic);
  params.get("output_topic", &config.output_topic);
  params.get("cloud_topic", &config.cloud_topic);
  params.get("max_scan_age", &config.max_scan_age);
  params.get("max_command_age", &config.max_command_age);
  for (const auto& [name, topic] :
       {std::pair<const char*, const std::string*>{"input_topic", &config.input_topic},
        {"output_topic", &config.output_topic},
        {"cloud_topic", &config.cloud_topic}}) {
    if (topic->empty()) throw std::invalid_argument(std::string(name) + " is empty");
  }
  if (config.input_topic == config.output_topic) {
    throw std::invalid_argument("input_topic and output_topic are both " + config.input_topic);
  }
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"max_scan_age", config.max_scan_age},
        {"max_command_age", config.max_command_age}}) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw std::invalid_argument(common::badValue(name, value, "must be > 0 s"));
    }
  }
  loadSafetyFilterConfig(params, "", &config.safety);
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
