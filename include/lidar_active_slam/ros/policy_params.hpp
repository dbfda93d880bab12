#pragma once

#include <string>

#include <sensor_msgs/Image.h>

#include "lidar_active_slam/exploration/action_mask.hpp"
#include "lidar_active_slam/exploration/safety_filter.hpp"
#include "lidar_active_slam/policy/observation_stack.hpp"
#include "lidar_active_slam/policy/policy.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam::ros_conversions {

/// Everything policy_node reads from its parameters.
struct PolicyNodeConfig {
  std::string depth_topic = "/active_slam/depth_image";
  std::string map_topic = "/active_slam/local_map";
  std::string cmd_vel_topic = "/cmd_vel";
  std::string decision_topic = "/active_slam/decision";
  policy::PolicyConfig policy;
  /// s; older depth images or maps stop the robot. Inputs come at 10 Hz, so a stop comes within
  /// 0.2 s of the last one.
  double max_input_age = 0.15;
  double watchdog_rate = 50.0;  ///< Hz of the check that publishes zero while inputs are missing
  double warn_period = 2.0;     ///< s between repeated warnings of the same kind
  double input_silence_warning = 3.0;  ///< s without an input before the node names it (> 0)
  /// The safety filter (on by default on the robot): limits every command to what the latest scan
  /// on cloud_topic allows; a scan older than max_scan_age stops the robot.
  exploration::SafetyFilterConfig safety;
  std::string cloud_topic = "/velodyne_points";
  double max_scan_age = 0.3;
  CloudConversionConfig cloud;
  /// The safety action mask (exploration/action_mask.hpp) on the policy's decisions: "card" (the
  /// default: as the model card's action_mask says), "on" or "off". Its obstacles: the occupied
  /// cells of the local map (map_resolution m each) and the latest scan on cloud_topic; its
  /// footprint, margin and braking the training's (ActionMaskConfig's defaults), its sensor offset
  /// and obstacle heights the safety filter's.
  std::string action_mask = "card";
  double action_mask_map_resolution = 0.4;  ///< m per local-map cell (occupancy_node's)
  /// With the safety filter on, the mask (even a card's without one) also leaves out the actions
  /// the filter would stop or slow below action_mask_safety_min_scale of themselves
  /// (exploration::maskWhatTheFilterLimits): otherwise a policy trained with the looser mask keeps
  /// choosing a command the filter stops, and the robot stands at a wall (make demo, 2026-12-18).
  bool action_mask_follows_safety = true;
  double action_mask_safety_min_scale = 0.5;  ///< in [0, 1]
  /// The mask's settings as used (built from the above by loadPolicyNodeConfig).
  exploration::ActionMaskConfig mask;
  /// A card with `inputs.map.guide: frontier_path` or `inputs.depth.guide: frontier_bearing`
  /// only (otherwise neither topic is subscribed): the explorer's plan (frontier_node with drive:
  /// false) and the robot's odometry, in one frame; the plan is drawn around the latest pose into
  /// every local map (frontier_path) and its bearing from the LiDAR (the pose plus the safety
  /// filter's sensor_offset_x/y, the LiDAR's mount) into every depth image's top row
  /// (frontier_bearing). A plan older than max_guide_age s, or a pose older than
  /// max_guide_pose_age s, is not drawn (the frame goes without).
  std::string guide_topic = "/frontier_node/plan";
  std::string odometry_topic = "/lio/odometry";  ///< frontier_node's default
  double max_guide_age = 2.0;
  /// Looser than max_input_age (0.15 s): on a loaded machine a frame now and then comes just
  /// before the odometry sent beside it and finds the previous one over 0.15 s old.
  double max_guide_pose_age = 0.5;
  /// A guided card only (beyond the paper): when the odometry has not moved stall_distance m for
  /// stall_window s under the policy, frontier_node's own command (advice_topic, its ~advice)
  /// drives for stall_takeover s (exploration::StallWatch, as `evaluate --stall-fallback on`).
  /// Advice older than max_advice_age s is not driven (the policy goes on, and the node says so).
  /// A guided card only (beyond the paper): people walking in the scan are tracked (the frontier
  /// explorer's tracker, with the odometry and the local map), and every command is slowed near
  /// them and replaced by a step out of their way when one would come too near
  /// (exploration::PeopleGuard, as `evaluate --people-guard on`).
  bool people_guard = true;
  bool stall_fallback = true;
  double stall_window = 15.0;
  double stall_distance = 0.5;
  double stall_takeover = 10.0;
  std::string advice_topic = "/frontier_node/advice";
  double max_advice_age = 0.3;
};

/// Reads and validates the node's parameters; throws std::invalid_argument naming the bad one.
PolicyNodeConfig loadPolicyNodeConfig(const ParamReader& params);

/// A 32FC1 sensor_msgs/Image as a policy frame; throws std::invalid_argument otherwise.
policy::Frame frameFromImageMsg(const sensor_msgs::Image& msg);

}  // namespace lidar_active_slam::ros_conversions
