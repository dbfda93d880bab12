#include "lidar_active_slam/ros/policy_params.hpp"

#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/exploration/stall_watch.hpp"
#include "lidar_active_slam/policy/policy_controller.hpp"
#include "lidar_active_slam/ros/image_conversion.hpp"
#include "lidar_active_slam/ros/safety_params.hpp"

namespace lidar_active_slam::ros_conversions {

PolicyNodeConfig loadPolicyNodeConfig(const ParamReader& params) {
  PolicyNodeConfig config;
  params.get("depth_topic", &config.depth_topic);
  params.get("map_topic", &config.map_topic);
  params.get("cmd_vel_topic", &config.cmd_vel_topic);
  params.get("decision_topic", &config.decision_topic);
  policy::PolicyConfig& p = config.policy;
  params.get("model_card", &p.model_card);
  params.get("weights", &p.weights);
  params.get("beta", &p.beta);
  params.get("noisy", &p.noisy);
  params.get("noise_seed", &p.noise_seed);
  params.get("max_linear_speed", &p.max_linear_speed);
  params.get("linear_precision", &p.linear_precision);
  params.get("max_input_age", &config.max_input_age);
  params.get("watchdog_rate", &config.watchdog_rate);
  params.get("warn_period", &config.warn_period);
  params.get("input_silence_warning", &config.input_silence_warning);
  params.get("cloud_topic", &config.cloud_topic);
  params.get("max_scan_age", &config.max_scan_age);
  loadSafetyFilterConfig(params, "safety_", &config.safety);
  params.get("action_mask", &config.action_mask);
  params.get("action_mask_map_resolution", &config.action_mask_map_resolution);
  params.get("action_mask_follows_safety", &config.action_mask_follows_safety);
  params.get("action_mask_safety_min_scale", &config.action_mask_safety_min_scale);
  params.get("guide_topic", &config.guide_topic);
  params.get("odometry_topic", &config.odometry_topic);
  params.get("max_guide_age", &config.max_guide_age);
  params.get("max_guide_pose_age", &config.max_guide_pose_age);
  params.get("people_guard", &config.people_guard);
  params.get("stall_fallback", &config.stall_fallback);
  params.get("stall_window", &config.stall_window);
  params.get("stall_distance", &config.stall_distance);
  params.get("stall_takeover", &config.stall_takeover);
  params.get("advice_topic", &config.advice_topic);
  params.get("max_advice_age", &config.max_advice_age);
  if (config.action_mask != "card" && config.action_mask != "on" && config.action_mask != "off") {
    throw std::invalid_argument("action_mask = '" + config.action_mask +
                                "': must be card, on or off");
  }
  if (!std::isfinite(config.action_mask_map_resolution) ||
      config.action_mask_map_resolution <= 0.0) {
    throw std::invalid_argument(common::badValue(
        "action_mask_map_resolution", config.action_mask_map_resolution, "must be > 0 m"));
  }
  if (!(config.action_mask_safety_min_scale >= 0.0 && config.action_mask_safety_min_scale <= 1.0)) {
    throw std::invalid_argument(common::badValue(
        "action_mask_safety_min_scale", config.action_mask_safety_min_scale, "must be in [0, 1]"));
  }
  exploration::SafetyFilterConfig& f = config.mask.filter;
  f.sensor_offset_x = config.safety.sensor_offset_x;
  f.sensor_offset_y = config.safety.sensor_offset_y;
  f.sensor_offset_z = config.safety.sensor_offset_z;
  f.base_link_height = config.safety.base_link_height;
  f.min_obstacle_height = config.safety.min_obstacle_height;
  f.max_obstacle_height = config.safety.max_obstacle_height;

  for (const auto& [name, topic] :
       {std::pair<const char*, const std::string*>{"depth_topic", &config.depth_topic},
        {"map_topic", &config.map_topic},
        {"cmd_vel_topic", &config.cmd_vel_topic},
        {"decision_topic", &config.decision_topic},
        {"cloud_topic", &config.cloud_topic},
        {"guide_topic", &config.guide_topic},
        {"odometry_topic", &config.odometry_topic},
        {"advice_topic", &config.advice_topic}}) {
    if (topic->empty()) throw std::invalid_argument(std::string(name) + " is empty");
  }
  std::string why = p.validate();
  if (why.empty()) why = policy::validateMaxInputAge(config.max_input_age);
  if (!why.empty()) throw std::invalid_argument(why);
  if (!std::isfinite(config.watchdog_rate) || config.watchdog_rate <= 0.0) {
    throw std::invalid_argument(
        common::badValue("watchdog_rate", config.watchdog_rate, "must be > 0 Hz"));
  }
  if (!std::isfinite(config.warn_period) || config.warn_period < 0.0) {
    throw std::invalid_argument(
        common::badValue("warn_period", config.warn_period, "must be >= 0 s"));
  }
  if (!std::isfinite(config.input_silence_warning) || config.input_silence_warning <= 0.0) {
    throw std::invalid_argument(
        common::badValue("input_silence_warning", config.input_silence_warning, "must be > 0 s"));
  }
  if (!std::isfinite(config.max_scan_age) || config.max_scan_age <= 0.0) {
    throw std::invalid_argument(
        common::badValue("max_scan_age", config.max_scan_age, "must be > 0 s"));
  }
  if (!std::isfinite(config.max_guide_age) || config.max_guide_age <= 0.0) {
    throw std::invalid_argument(
        common::badValue("max_guide_age", config.max_guide_age, "must be > 0 s"));
  }
  if (!std::isfinite(config.max_guide_pose_age) || config.max_guide_pose_age <= 0.0) {
    throw std::invalid_argument(
        common::badValue("max_guide_pose_age", config.max_guide_pose_age, "must be > 0 s"));
  }
  {
    exploration::StallFallbackConfig stall;
    stall.window = config.stall_window;
    stall.distance = config.stall_distance;
    stall.takeover = config.stall_takeover;
    const std::string bad = stall.validate();
    if (!bad.empty()) throw std::invalid_argument("stall_" + bad);
  }
  if (!std::isfinite(config.max_advice_age) || config.max_advice_age <= 0.0) {
    throw std::invalid_argument(
        common::badValue("max_advice_age", config.max_advice_age, "must be > 0 s"));
  }
  return config;
}

policy::Frame frameFromImageMsg(const sensor_msgs::Image& msg) {
  encoding::DepthImage image = fromImageMsg(msg);
  policy::Frame frame;
  frame.height = image.height;
  frame.width = image.width;
  frame.values = std::move(image.range);
  return frame;
}

}  // namespace lidar_active_slam::ros_conversions
