#include <stdexcept>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/ros/frontier_params.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

TEST(FrontierConfig, ShippedFileLoadsWithExploreLiteNames) {
  const FrontierNodeConfig config = loadFrontierNodeConfig(
      YamlParamReader::fromFile(std::string(LAS_SOURCE_DIR) + "/config/frontier.yaml"));
  EXPECT_EQ(config.map_topic, "/map");
  EXPECT_DOUBLE_EQ(config.explorer.planner_frequency, 2.0);
  EXPECT_DOUBLE_EQ(config.explorer.planner.min_frontier_size, 0.6);
  EXPECT_DOUBLE_EQ(config.explorer.follower.max_linear_speed, 1.8);
  EXPECT_NEAR(config.explorer.follower.max_angular_speed, 3.14159265358979 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(config.control_rate, 10.0);
  EXPECT_TRUE(config.drive);  // drives unless it only guides a policy
  EXPECT_FALSE(loadFrontierNodeConfig(YamlParamReader(YAML::Load("drive: false"))).drive);
  // On the robot the safety filter and the person avoidance are on.
  EXPECT_TRUE(config.explorer.safety.enabled);
  EXPECT_TRUE(config.explorer.avoidance.enabled);
  // An empty parameter set keeps the filter on too; evaluate's struct default has it off.
  EXPECT_TRUE(loadFrontierNodeConfig(YamlParamReader(YAML::Load("{}"))).explorer.safety.enabled);
  EXPECT_FALSE(exploration::FrontierExplorerConfig{}.safety.enabled);
  EXPECT_FALSE(loadFrontierNodeConfig(YamlParamReader(YAML::Load("safety_enabled: false")))
                   .explorer.safety.enabled);
}

TEST(FrontierConfig, BadValuesAreNamed) {
  const auto message = [](const std::string& yaml) -> std::string {
    try {
      loadFrontierNodeConfig(YamlParamReader(YAML::Load(yaml)));
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_NE(message("planner_frequency: 0").find("planner_frequency = 0"), std::string::npos);
  EXPECT_NE(message("gain_scale: -1").find("gain_scale = -1"), std::string::npos);
  EXPECT_NE(message("max_linear_speed: 2.5").find("max_linear_speed = 2.5"), std::string::npos);
  EXPECT_NE(message("progress_timeout: -3").find("progress_timeout"), std::string::npos);
  EXPECT_NE(message("control_rate: 0").find("control_rate"), std::string::npos);
  EXPECT_NE(message("max_input_age: 0").find("max_input_age"), std::string::npos);
  EXPECT_NE(message("watchdog_rate: 0").find("watchdog_rate = 0"), std::string::npos);
  EXPECT_NE(message("occupied_threshold: 0").find("occupied_threshold"), std::string::npos);
  EXPECT_NE(message("cloud_topic: ''").find("cloud_topic is empty"), std::string::npos);
  EXPECT_EQ(message("min_frontier_size: wide"),
            "parameter min_frontier_size is a string, not a number");
  EXPECT_EQ(message("min_frontier_size: 1.0"), "no error");
  EXPECT_NE(message("drive: 0.5").find("drive"), std::string::npos);
  EXPECT_NE(message("safety_stop_margin: -1").find("safety_stop_margin"), std::string::npos);
  EXPECT_NE(message("avoid_horizon: 0").find("avoid_horizon = 0"), std::string::npos);
  EXPECT_NE(message("avoid_people: 3.5").find("avoid_people"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
