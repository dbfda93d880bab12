#include <stdexcept>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/ros/monitor_params.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

TEST(MonitorConfig, ShippedFileLoads) {
  const MonitorNodeConfig config = loadMonitorNodeConfig(
      YamlParamReader::fromFile(std::string(LAS_SOURCE_DIR) + "/config/monitor.yaml"));
  EXPECT_EQ(config.exploration_topic, "/active_slam/exploration");
  EXPECT_DOUBLE_EQ(config.record.success_ratio, 0.9);
  EXPECT_DOUBLE_EQ(config.duration, 0.0);
}

TEST(MonitorConfig, BadValuesAreNamed) {
  const auto message = [](const std::string& yaml) -> std::string {
    try {
      loadMonitorNodeConfig(YamlParamReader(YAML::Load(yaml)));
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_NE(message("duration: -1").find("duration"), std::string::npos);
  EXPECT_NE(message("success_ratio: 0").find("success_ratio = 0"), std::string::npos);
  EXPECT_NE(message("output_dir: ''").find("output_dir is empty"), std::string::npos);
  EXPECT_EQ(message("collision_topic: ''"), "no error");
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
