// Loads config/occupancy.yaml through occupancy_node's loader, without a ROS master.
#include <stdexcept>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/ros/occupancy_params.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

const std::string kConfig = std::string(LAS_SOURCE_DIR) + "/config/occupancy.yaml";

TEST(OccupancyConfig, ShippedFileIsThePaperDefault) {
  const OccupancyNodeConfig config = loadOccupancyNodeConfig(YamlParamReader::fromFile(kConfig));
  EXPECT_EQ(config.cloud_topic, "/lio/cloud_registered");
  EXPECT_EQ(config.odometry_topic, "/lio/odometry");
  EXPECT_EQ(config.pose_source, "odometry");
  EXPECT_EQ(config.local_map_topic, "/active_slam/local_map");
  EXPECT_EQ(config.mapper.local_map.size, 256);
  EXPECT_DOUBLE_EQ(config.mapper.local_map.resolution, 0.4);
  EXPECT_DOUBLE_EQ(config.mapper.grid.resolution, 0.2);
  EXPECT_EQ(config.mapper.grid.pooling, 2);
  EXPECT_DOUBLE_EQ(config.mapper.projection.max_range, 80.0);
  EXPECT_EQ(config.mapper.octomap_every_n_scans, 5);
  EXPECT_TRUE(config.mapper.octomap_background);
  EXPECT_TRUE(config.save_on_shutdown);
  EXPECT_EQ(config.episode_reset_topic, "/sim/episode_reset");
  EXPECT_TRUE(config.cloud.clockwise);
  EXPECT_DOUBLE_EQ(config.cloud.scan_period, 0.1);
}

TEST(OccupancyConfig, CloudSettingsAreReadAsDepthImageNodeReadsThem) {
  // occupancy_node ignored `clockwise`; both nodes now read the cloud settings through one loader.
  YAML::Node file = YAML::LoadFile(kConfig);
  file["clockwise"] = false;
  file["scan_period"] = 0.05;
  const OccupancyNodeConfig config = loadOccupancyNodeConfig(YamlParamReader(file));
  EXPECT_FALSE(config.cloud.clockwise);
  EXPECT_DOUBLE_EQ(config.cloud.scan_period, 0.05);
  file["scan_period"] = -1.0;
  try {
    loadOccupancyNodeConfig(YamlParamReader(file));
    ADD_FAILURE() << "a negative scan_period was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("scan_period = -1"), std::string::npos);
  }
}

TEST(OccupancyConfig, EveryKeyOfTheFileIsRead) {
  // A key the loader never reads would be ignored silently. Giving each key a value of no
  // parameter type (a list) must make the loader throw naming that key.
  const YAML::Node file = YAML::LoadFile(kConfig);
  int keys = 0;
  for (const auto& entry : file) {
    const std::string key = entry.first.as<std::string>();
    YAML::Node changed = YAML::Clone(file);
    changed[key] = YAML::Load("[1, 2]");
    try {
      loadOccupancyNodeConfig(YamlParamReader(changed));
      ADD_FAILURE() << key << " in occupancy.yaml is not read by loadOccupancyNodeConfig";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
    }
    ++keys;
  }
  EXPECT_GT(keys, 40);
}

TEST(OccupancyConfig, BadValuesAreNamed) {
  const auto message = [](const std::string& yaml) {
    try {
      loadOccupancyNodeConfig(YamlParamReader(YAML::Load(yaml)));
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("resolution: -0.2").find("resolution = -0.2"), std::string::npos);
  EXPECT_NE(message("hit_probability: 0.3").find("hit_probability"), std::string::npos);
  EXPECT_NE(message("pose_source: gps").find("pose_source = 'gps'"), std::string::npos);
  EXPECT_NE(message("local_map_size: 255").find("local_map_size = 255"), std::string::npos);
  EXPECT_NE(message("max_range: 0.2").find("max_range"), std::string::npos);
  EXPECT_NE(message("octomap_resolution: 0").find("octomap_resolution"), std::string::npos);
  EXPECT_NE(message("max_pose_jump: -1").find("max_pose_jump"), std::string::npos);
  EXPECT_NE(message("map_publish_period: 0").find("map_publish_period"), std::string::npos);
  EXPECT_NE(message("cloud_topic: ''").find("cloud_topic"), std::string::npos);
  EXPECT_NE(message("sensor_offset_z: 50").find("sensor_offset_z"), std::string::npos);
  EXPECT_NE(message("resolution: fine").find("resolution"), std::string::npos);
  EXPECT_NE(message("octomap_every_n_scans: 0").find("octomap_every_n_scans"), std::string::npos);
  EXPECT_EQ(message("octomap_enabled: false\noctomap_resolution: 0"), "no error");
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
