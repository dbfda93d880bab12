// Loads every shipped YAML config through the same loader the nodes use, without a ROS master.
#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "lidar_active_slam/ros/encoding_params.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

const std::string kConfigDir = std::string(LAS_SOURCE_DIR) + "/config/";

TEST(ShippedConfig, EveryYamlFileParses) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kConfigDir)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(YamlParamReader::fromFile(entry.path().string())) << entry.path();
    ++files;
  }
  EXPECT_GT(files, 0);
}

TEST(ShippedConfig, DepthImageConfigIsThePaperDefault) {
  const DepthImageNodeConfig config =
      loadDepthImageNodeConfig(YamlParamReader::fromFile(kConfigDir + "depth_image.yaml"));
  EXPECT_EQ(config.encoder.height, 16);
  EXPECT_EQ(config.encoder.width, 256);
  EXPECT_EQ(config.input_topic, "/velodyne_points");
  EXPECT_EQ(config.output_topic, "/active_slam/depth_image");
}

TEST(ShippedConfig, BadValuesAreNamed) {
  const auto load = [](const std::string& yaml) {
    return loadDepthImageNodeConfig(YamlParamReader(YAML::Load(yaml)));
  };
  const auto message = [&load](const std::string& yaml) {
    try {
      load(yaml);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("width: -3").find("width = -3"), std::string::npos);
  EXPECT_EQ(message("width: wide"), "parameter width is a string, not an integer");
  EXPECT_EQ(message("max_range: [1, 2]"), "parameter max_range is not a single value");
  EXPECT_EQ(message("clockwise: 3"), "parameter clockwise is an integer, not a boolean");
  EXPECT_EQ(message("input_topic: 5"), "parameter input_topic is an integer, not a string");
  EXPECT_NE(message("row_source: beams").find("row_source = 'beams'"), std::string::npos);
  EXPECT_NE(message("scan_period: 0").find("scan_period"), std::string::npos);
  EXPECT_NE(message("input_topic: ''").find("input_topic"), std::string::npos);
  EXPECT_NO_THROW(load("max_range: 50\nno_return_value: 50"));
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
