// Loads config/safety_filter.yaml through the loader safety_filter_node uses, without a ROS master,
// and checks that bad values are refused by name.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/ros/safety_params.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

const std::string kConfig = std::string(LAS_SOURCE_DIR) + "/config/safety_filter.yaml";

std::string message(const std::string& extra) {
  YAML::Node root = YAML::LoadFile(kConfig);
  const YAML::Node more = YAML::Load(extra);
  if (more.IsMap()) {
    for (const auto& entry : more) root[entry.first.as<std::string>()] = entry.second;
  }
  try {
    loadSafetyFilterNodeConfig(YamlParamReader(root));
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no error";
}

TEST(SafetyFilterNodeConfig, ShippedFileHoldsTheStructDefaults) {
  const SafetyFilterNodeConfig config =
      loadSafetyFilterNodeConfig(YamlParamReader::fromFile(kConfig));
  const exploration::SafetyFilterConfig defaults;
  EXPECT_EQ(config.input_topic, "/cmd_vel_raw");
  EXPECT_EQ(config.output_topic, "/cmd_vel");
  EXPECT_TRUE(config.safety.enabled);
  EXPECT_DOUBLE_EQ(config.safety.footprint_front, defaults.footprint_front);
  EXPECT_DOUBLE_EQ(config.safety.footprint_left, defaults.footprint_left);
  EXPECT_DOUBLE_EQ(config.safety.stop_margin, defaults.stop_margin);
  EXPECT_DOUBLE_EQ(config.safety.linear_deceleration, defaults.linear_deceleration);
  EXPECT_DOUBLE_EQ(config.safety.reaction_time, defaults.reaction_time);
  EXPECT_DOUBLE_EQ(config.safety.obstacle_speed, defaults.obstacle_speed);
  EXPECT_DOUBLE_EQ(config.safety.max_obstacle_height, defaults.max_obstacle_height);
  EXPECT_DOUBLE_EQ(config.safety.path_step, defaults.path_step);
}

TEST(SafetyFilterNodeConfig, BadValuesAreNamed) {
  EXPECT_EQ(message(""), "no error");
  EXPECT_NE(message("stop_margin: -1").find("stop_margin = -1"), std::string::npos);
  EXPECT_NE(message("footprint_left: 0").find("footprint_left"), std::string::npos);
  EXPECT_NE(message("path_step: 2").find("path_step"), std::string::npos);
  EXPECT_NE(message("max_obstacle_height: 0.05").find("max_obstacle_height"), std::string::npos);
  EXPECT_NE(message("enabled: 2").find("enabled"), std::string::npos);
  EXPECT_NE(message("max_scan_age: 0").find("max_scan_age"), std::string::npos);
  EXPECT_NE(message("output_topic: /cmd_vel_raw").find("both"), std::string::npos);
  EXPECT_NE(message("input_topic: ''").find("input_topic is empty"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
