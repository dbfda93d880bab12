#include "lidar_active_slam/ros/frontier_params.hpp"

#include <cmath>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/ros/safety_params.hpp"

namespace lidar_active_slam::ros_conversions {

FrontierNodeConfig loadFrontierNodeConfig(const ParamReader& params) {
  FrontierNodeConfig config;
  params.get("map_topic", &config.map_topic);
  params.get("odometry_topic", &config.odometry_topic);
  params.get("cloud_topic", &config.cloud_topic);
  params.get("cmd_vel_topic", &config.cmd_vel_topic);
  params.get("plan_topic", &config.plan_topic);
  params.get("drive", &config.drive);
  params.get("sensor_offset_x", &config.sensor_offset_x);
  params.get("sensor_offset_y", &config.sensor_offset_y);
  params.get("sensor_offset_z", &config.sensor_offset_z);
  params.get("control_rate", &config.control_rate);
  params.get("max_input_age", &config.max_input_age);
  params.get("watchdog_rate", &config.watchdog_rate);
  params.get("occupied_threshold", &config.occupied_threshold);
  params.get("warn_period", &config.warn_period);
  exploration::FrontierExplorerConfig& e = config.explorer;
  params.get("planner_frequency", &e.planner_frequency);
  params.get("progress_timeout", &e.progress_timeout);
  params.get("progress_distance", &e.progress_distance);
  params.get("progress_area", &e.progress_area);
  params.get("stuck_timeout", &e.stuck_timeout);
  params.get("stuck_distance", &e.stuck_distance);
  params.get("blocked_timeout", &e.blocked_timeout);
  params.get("blacklist_retries", &e.blacklist_retries);
  params.get("unreachable_patience", &e.unreachable_patience);
  params.get("recovery_rotate_time", &e.recovery_rotate_time);
  params.get("recovery_backoff_time", &e.recovery_backoff_time);
  params.get("recovery_backoff_speed", &e.recovery_backoff_speed);
  params.get("obstacle_min_height", &e.obstacle_min_height);
  params.get("obstacle_max_height", &e.obstacle_max_height);
  params.get("obstacle_range", &e.obstacle_range);
  params.get("robot_radius", &e.costmap.robot_radius);
  params.get("inflation_radius", &e.costmap.inflation_radius);
  params.get("inflation_cost", &e.costmap.inflation_cost);
  params.get("min_frontier_size", &e.planner.min_frontier_size);
  params.get("min_unknown_area", &e.planner.min_unknown_area);
  params.get("potential_scale", &e.planner.potential_scale);
  params.get("gain_scale", &e.planner.gain_scale);
  params.get("unknown_cost", &e.planner.unknown_cost);
  params.get("min_goal_distance", &e.planner.min_goal_distance);
  params.get("blacklist_radius", &e.planner.blacklist_radius);
  params.get("goal_hysteresis", &e.planner.goal_hysteresis);
  params.get("goal_commit_radius", &e.planner.goal_commit_radius);
  exploration::FollowerConfig& f = e.follower;
  params.get("max_linear_speed", &f.max_linear_speed);
  params.get("max_angular_speed", &f.max_angular_speed);
  params.get("lookahead_distance", &f.lookahead_distance);
  params.get("rotate_in_place_angle", &f.rotate_in_place_angle);
  params.get("heading_gain", &f.heading_gain);
  params.get("goal_tolerance", &f.goal_tolerance);
  params.get("slow_distance", &f.slow_distance);
  params.get("slow_distance_side", &f.slow_distance_side);
  params.get("slow_distance_side_people", &f.slow_distance_side_people);
  params.get("side_band", &f.side_band);
  params.get("min_speed", &f.min_speed);
  params.get("body_length", &f.body_length);
  params.get("body_width", &f.body_width);
  params.get("safety_margin", &f.safety_margin);
  params.get("deceleration", &f.deceleration);
  params.get("reaction_time", &f.reaction_time);
  params.get("path_check_distance", &f.path_check_distance);
  params.get("path_clearance", &f.path_clearance);
  params.get("person_speed", &f.person_speed);
  exploration::PersonAvoidanceConfig& a = e.avoidance;
  params.get("avoid_people", &a.enabled);
  params.get("person_radius", &a.person_radius);
  params.get("moving_speed", &a.moving_speed);
  params.get("moving_distance", &a.moving_distance);
  params.get("avoid_horizon", &a.horizon);
  params.get("avoid_clearance", &a.clearance);
  params.get("avoid_slow_speed", &a.slow_speed);
  params.get("avoid_slow_radius", &a.slow_radius);
  params.get("people_memory", &a.people_memory);
  params.get("people_confirm_scans", &a.people_confirm_scans);
  params.get("avoid_dodge_min_safety_scale", &a.dodge_min_safety_scale);
  // On the robot the safety filter is on unless switched off (evaluate leaves it off).
  e.safety.enabled = true;
  loadSafetyFilterConfig(params, "safety_", &e.safety);

  for (const auto& [name, topic] :
       {std::pair<const char*, const std::string*>{"map_topic", &config.map_topic},
        {"odometry_topic", &config.odometry_topic},
        {"cloud_topic", &config.cloud_topic},
        {"cmd_vel_topic", &config.cmd_vel_topic},
        {"plan_topic", &config.plan_topic}}) {
    if (topic->empty()) throw std::invalid_argument(std::string(name) + " is empty");
  }
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"sensor_offset_x", config.sensor_offset_x},
        {"sensor_offset_y", config.sensor_offset_y},
        {"sensor_offset_z", config.sensor_offset_z}}) {
    if (!std::isfinite(value))
      throw std::invalid_argument(common::badValue(name, value, "must be finite"));
  }
  if (!std::isfinite(config.control_rate) || config.control_rate <= 0.0 ||
      config.control_rate > 100.0) {
    throw std::invalid_argument(
        common::badValue("control_rate", config.control_rate, "must be in (0, 100] Hz"));
  }
  if (!std::isfinite(config.max_input_age) || config.max_input_age <= 0.0) {
    throw std::invalid_argument(
        common::badValue("max_input_age", config.max_input_age, "must be > 0 s"));
  }
  if (!std::isfinite(config.watchdog_rate) || config.watchdog_rate <= 0.0 ||
      config.watchdog_rate > 1000.0) {
    throw std::invalid_argument(
        common::badValue("watchdog_rate", config.watchdog_rate, "must be in (0, 1000] Hz"));
  }
  if (config.occupied_threshold < 1 || config.occupied_threshold > 100) {
    throw std::invalid_argument(common::badValue("occupied_threshold", config.occupied_threshold,
                                                 "must be in [1, 100] percent"));
  }
  if (!std::isfinite(config.warn_period) || config.warn_period < 0.0) {
    throw std::invalid_argument(
        common::badValue("warn_period", config.warn_period, "must be >= 0 s"));
  }
  // The avoidance's horizon and clearance are avoid_horizon and avoid_clearance here.
  const std::string avoidance = e.avoidance.validate();
  if (avoidance.rfind("horizon", 0) == 0 || avoidance.rfind("clearance", 0) == 0) {
    throw std::invalid_argument("avoid_" + avoidance);
  }
  const std::string why = e.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return config;
}

}  // namespace lidar_active_slam::ros_conversions
