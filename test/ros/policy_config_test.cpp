// Loads config/policy.yaml through the loader policy_node uses, without a ROS master.
#include <cstring>
#include <stdexcept>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/ros/policy_params.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

const std::string kConfig = std::string(LAS_SOURCE_DIR) + "/config/policy.yaml";

std::string message(const std::string& extra) {
  YAML::Node root = YAML::LoadFile(kConfig);
  root["model_card"] = "models/compact.yaml";
  const YAML::Node more = YAML::Load(extra);
  for (const auto& item : more) root[item.first.as<std::string>()] = item.second;
  try {
    loadPolicyNodeConfig(YamlParamReader(root));
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no error";
}

TEST(PolicyConfig, ShippedFileHoldsThePaperDefaults) {
  YAML::Node root = YAML::LoadFile(kConfig);
  root["model_card"] = "models/compact.yaml";  // the launch file passes the absolute path
  const PolicyNodeConfig config = loadPolicyNodeConfig(YamlParamReader(root));
  EXPECT_EQ(config.depth_topic, "/active_slam/depth_image");
  EXPECT_EQ(config.map_topic, "/active_slam/local_map");
  EXPECT_EQ(config.cmd_vel_topic, "/cmd_vel");
  EXPECT_EQ(config.decision_topic, "/active_slam/decision");
  EXPECT_DOUBLE_EQ(config.policy.beta, 0.05);
  EXPECT_DOUBLE_EQ(config.policy.max_linear_speed, 0.0);  // no cap: the card's full table
  EXPECT_FALSE(config.policy.noisy);
  EXPECT_EQ(config.policy.linear_precision, "fp32");
  EXPECT_DOUBLE_EQ(config.max_input_age, 0.15);
  EXPECT_DOUBLE_EQ(config.watchdog_rate, 50.0);
  // The safety filter is on for the robot, with the struct's defaults written out in the file.
  const exploration::SafetyFilterConfig defaults;
  EXPECT_TRUE(config.safety.enabled);
  EXPECT_EQ(config.cloud_topic, "/velodyne_points");
  EXPECT_DOUBLE_EQ(config.safety.footprint_front, defaults.footprint_front);
  EXPECT_DOUBLE_EQ(config.safety.stop_margin, defaults.stop_margin);
  EXPECT_DOUBLE_EQ(config.safety.linear_deceleration, defaults.linear_deceleration);
  EXPECT_DOUBLE_EQ(config.safety.obstacle_speed, defaults.obstacle_speed);
  EXPECT_DOUBLE_EQ(config.safety.sensor_offset_z, defaults.sensor_offset_z);
}

TEST(PolicyConfig, TheFileAloneLacksTheModelCard) {
  EXPECT_THROW(loadPolicyNodeConfig(YamlParamReader::fromFile(kConfig)), std::invalid_argument);
}

TEST(PolicyConfig, BadValuesAreNamed) {
  EXPECT_EQ(message(""), "no error");
  EXPECT_NE(message("beta: -0.1").find("beta = -0.1"), std::string::npos);
  EXPECT_NE(message("beta: high").find("beta"), std::string::npos);
  EXPECT_NE(message("max_linear_speed: -0.5").find("max_linear_speed"), std::string::npos);
  EXPECT_NE(message("max_input_age: -1").find("max_input_age = -1"), std::string::npos);
  EXPECT_NE(message("watchdog_rate: 0").find("watchdog_rate"), std::string::npos);
  EXPECT_NE(message("linear_precision: fp16").find("linear_precision = 'fp16'"), std::string::npos);
  EXPECT_NE(message("map_topic: ''").find("map_topic is empty"), std::string::npos);
  EXPECT_NE(message("noisy: 3").find("noisy"), std::string::npos);
  EXPECT_NE(message("safety_stop_margin: -0.1").find("safety_stop_margin = -0.1"),
            std::string::npos);
  EXPECT_NE(message("safety_linear_deceleration: 0").find("safety_linear_deceleration"),
            std::string::npos);
  EXPECT_NE(message("safety_enabled: maybe").find("safety_enabled"), std::string::npos);
  EXPECT_NE(message("max_scan_age: 0").find("max_scan_age"), std::string::npos);
  EXPECT_NE(message("cloud_topic: ''").find("cloud_topic is empty"), std::string::npos);
  EXPECT_NE(message("action_mask: sometimes").find("action_mask = 'sometimes'"), std::string::npos);
  EXPECT_NE(message("action_mask_map_resolution: 0").find("action_mask_map_resolution"),
            std::string::npos);
  EXPECT_NE(message("action_mask_safety_min_scale: 1.5").find("action_mask_safety_min_scale = 1.5"),
            std::string::npos);
  EXPECT_NE(message("action_mask_safety_min_scale: -0.1").find("action_mask_safety_min_scale"),
            std::string::npos);
  EXPECT_NE(message("action_mask_safety_min_scale: .nan").find("action_mask_safety_min_scale"),
            std::string::npos);
  EXPECT_NE(message("action_mask_follows_safety: often").find("action_mask_follows_safety"),
            std::string::npos);
  EXPECT_NE(message("stall_window: 0").find("stall_window = 0"), std::string::npos);
  EXPECT_NE(message("stall_distance: -1").find("stall_distance = -1"), std::string::npos);
  EXPECT_NE(message("stall_takeover: .nan").find("stall_takeover"), std::string::npos);
  EXPECT_NE(message("stall_fallback: perhaps").find("stall_fallback"), std::string::npos);
  EXPECT_NE(message("max_advice_age: 0").find("max_advice_age = 0"), std::string::npos);
  EXPECT_NE(message("advice_topic: ''").find("advice_topic is empty"), std::string::npos);
  EXPECT_NE(message("guide_topic: ''").find("guide_topic is empty"), std::string::npos);
  EXPECT_NE(message("odometry_topic: ''").find("odometry_topic is empty"), std::string::npos);
  EXPECT_NE(message("max_guide_age: 0").find("max_guide_age = 0"), std::string::npos);
  EXPECT_NE(message("max_guide_age: .nan").find("max_guide_age"), std::string::npos);
  EXPECT_NE(message("max_guide_pose_age: 0").find("max_guide_pose_age = 0"), std::string::npos);
  EXPECT_NE(message("max_guide_pose_age: -1").find("max_guide_pose_age = -1"), std::string::npos);
  EXPECT_NE(message("max_guide_pose_age: .inf").find("max_guide_pose_age"), std::string::npos);
}

TEST(PolicyConfig, TheGuideTopicsAreFrontierNodesPlanAndOdometry) {
  YAML::Node root = YAML::LoadFile(kConfig);
  root["model_card"] = "models/compact_guided.yaml";
  const PolicyNodeConfig config = loadPolicyNodeConfig(YamlParamReader(root));
  EXPECT_EQ(config.guide_topic, "/frontier_node/plan");
  EXPECT_EQ(config.odometry_topic, "/lio/odometry");
  EXPECT_DOUBLE_EQ(config.max_guide_age, 2.0);
  EXPECT_DOUBLE_EQ(config.max_guide_pose_age, 0.5);
  EXPECT_TRUE(config.stall_fallback);
  EXPECT_DOUBLE_EQ(config.stall_window, 15.0);
  EXPECT_DOUBLE_EQ(config.stall_takeover, 10.0);
  EXPECT_EQ(config.advice_topic, "/frontier_node/advice");
  EXPECT_EQ(message("max_guide_age: 0.5"), "no error");
  EXPECT_EQ(message("max_guide_pose_age: 0.3"), "no error");
}

TEST(PolicyConfig, TheActionMaskFollowsTheCardWithTheSafetySensorOffsets) {
  YAML::Node root = YAML::LoadFile(kConfig);
  root["model_card"] = "models/compact.yaml";
  root["safety_sensor_offset_z"] = 0.42;
  const PolicyNodeConfig config = loadPolicyNodeConfig(YamlParamReader(root));
  EXPECT_EQ(config.action_mask, "card");
  EXPECT_DOUBLE_EQ(config.action_mask_map_resolution, 0.4);
  EXPECT_DOUBLE_EQ(config.mask.filter.sensor_offset_z, 0.42);
  // Footprint, margin and braking stay the training's.
  EXPECT_DOUBLE_EQ(config.mask.filter.stop_margin,
                   exploration::ActionMaskConfig{}.filter.stop_margin);
  EXPECT_DOUBLE_EQ(config.mask.filter.linear_deceleration, 2.0);
  // ... and the mask follows the safety filter where it is on.
  EXPECT_TRUE(config.action_mask_follows_safety);
  EXPECT_DOUBLE_EQ(config.action_mask_safety_min_scale, 0.5);
}

TEST(PolicyConfig, ImagesBecomeFrames) {
  sensor_msgs::Image msg;
  msg.encoding = "32FC1";
  msg.height = 2;
  msg.width = 3;
  msg.step = 16;  // padded rows
  msg.data.resize(32);
  const float v = 7.5F;
  std::memcpy(msg.data.data() + 16 + 8, &v, 4);  // row 1, column 2
  const policy::Frame frame = frameFromImageMsg(msg);
  EXPECT_EQ(frame.height, 2);
  EXPECT_EQ(frame.width, 3);
  EXPECT_FLOAT_EQ(frame.values[5], 7.5F);
  msg.encoding = "mono8";
  EXPECT_THROW(frameFromImageMsg(msg), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
