// config/lio.yaml loads through the node's loader; bad values are refused by name.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/ros/lio_params.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

TEST(LioNodeConfig, ShippedFileMatchesTheDefaults) {
  const LioNodeConfig config = loadLioNodeConfig(
      YamlParamReader::fromFile(std::string(LAS_SOURCE_DIR) + "/config/lio.yaml"));
  const lio::LioConfig defaults;
  EXPECT_EQ(config.cloud_topic, "/velodyne_points");
  EXPECT_EQ(config.imu_topic, "/imu/data");
  EXPECT_EQ(config.reset_topic, "/sim/episode_reset");
  EXPECT_DOUBLE_EQ(config.lio.lidar_in_imu_xyz.z(), defaults.lidar_in_imu_xyz.z());
  EXPECT_DOUBLE_EQ(config.lio.imu_noise.gyro_noise_density, defaults.imu_noise.gyro_noise_density);
  EXPECT_EQ(config.lio.window_size, defaults.window_size);
  EXPECT_TRUE(config.lio.use_imu);
}

std::string message(const std::string& yaml) {
  try {
    loadLioNodeConfig(YamlParamReader(YAML::Load(yaml)));
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no error";
}

TEST(LioNodeConfig, BadValuesAreNamed) {
  EXPECT_NE(message("window_size: 1").find("window_size"), std::string::npos);
  EXPECT_NE(message("min_range: 90").find("max_range"), std::string::npos);
  EXPECT_NE(message("lidar_sigma: 0").find("lidar_sigma"), std::string::npos);
  EXPECT_NE(message("imu_wait: 3").find("imu_wait"), std::string::npos);
  EXPECT_NE(message("cloud_topic: ''").find("cloud_topic"), std::string::npos);
  EXPECT_EQ(message("rings: many"), "parameter rings is a string, not an integer");
  EXPECT_EQ(message("window_size: 6"), "no error");
}

TEST(LioNodeConfig, NoImuTopicMeansLidarOnly) {
  const LioNodeConfig config = loadLioNodeConfig(YamlParamReader(YAML::Load("imu_topic: ''")));
  EXPECT_FALSE(config.lio.use_imu);
}

TEST(LioNodeConfig, ImuMessageConversion) {
  sensor_msgs::Imu msg;
  msg.header.stamp.fromSec(12.5);
  msg.linear_acceleration.z = 9.8;
  msg.angular_velocity.x = 0.1;
  const lio::ImuSample s = fromImuMessage(msg);
  EXPECT_DOUBLE_EQ(s.stamp, 12.5);
  EXPECT_DOUBLE_EQ(s.accel.z(), 9.8);
  EXPECT_DOUBLE_EQ(s.gyro.x(), 0.1);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
