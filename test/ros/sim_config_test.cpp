// sim_node's parameters (the shipped config/sim.yaml and bad values) and its message conversions.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "lidar_active_slam/ros/sim_conversions.hpp"
#include "lidar_active_slam/ros/sim_params.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

const std::string kConfig = std::string(LAS_SOURCE_DIR) + "/config/sim.yaml";

TEST(SimConfig, ShippedYamlIsTheVlp16OnAScoutMini) {
  const SimNodeConfig config = loadSimNodeConfig(YamlParamReader::fromFile(kConfig));
  EXPECT_EQ(config.sim.lidar.rings, 16);
  EXPECT_EQ(config.sim.lidar.firings_per_revolution, 1800);
  EXPECT_DOUBLE_EQ(config.sim.lidar.rate, 10.0);
  EXPECT_DOUBLE_EQ(config.sim.lidar.max_range, 80.0);
  EXPECT_DOUBLE_EQ(config.sim.imu.rate, 200.0);
  EXPECT_DOUBLE_EQ(config.sim.lidar.mount_xyz.z(), 0.32);
  EXPECT_EQ(config.world.type, "procedural");
  EXPECT_DOUBLE_EQ(config.real_time_factor, 1.0);
  EXPECT_EQ(config.imu_frame, "imu_link");
  EXPECT_FALSE(config.publish_tf) << "an odometry node owns world -> base_link unless asked";
}

TEST(SimConfig, BadValuesAreNamed) {
  const auto message = [](const std::string& yaml) {
    try {
      loadSimNodeConfig(YamlParamReader(YAML::Load(yaml)));
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("lidar_max_range: 0.2").find("lidar.max_range"), std::string::npos);
  EXPECT_NE(message("imu_rate: 150.0").find("imu.rate"), std::string::npos);
  EXPECT_NE(message("lidar_rings: 0").find("lidar.rings"), std::string::npos);
  EXPECT_NE(message("real_time_factor: -1.0").find("real_time_factor"), std::string::npos);
  EXPECT_NE(message("odom_rate: 33.0").find("odom_rate"), std::string::npos);
  EXPECT_NE(message("world_type: gazebo").find("world_type"), std::string::npos);
  EXPECT_NE(message("world_type: sdf").find("world_file"), std::string::npos);
  EXPECT_NE(message("procedural_size_x: 5.0").find("size_x"), std::string::npos);
  EXPECT_NE(message("seed: -3").find("seed"), std::string::npos);
  EXPECT_NE(message("max_linear_speed: fast").find("max_linear_speed"), std::string::npos);
  EXPECT_NE(message("base_frame: ''").find("frame"), std::string::npos);
  EXPECT_NE(message("publish_tf: maybe").find("publish_tf"), std::string::npos);
  EXPECT_NE(message("publish_tf: 1").find("publish_tf"), std::string::npos);
  EXPECT_NE(message("world_frame: base_link").find("world_frame"), std::string::npos);
  EXPECT_EQ(message("publish_tf: true"), "accepted");
  EXPECT_EQ(message("lidar_rings: 32\nlidar_firings_per_revolution: 2048"), "accepted");
}

/// The xyz of a fixed joint's origin in the URDF (a plain text search: the file is ours).
Eigen::Vector3d urdfJointOrigin(const std::string& joint) {
  std::ifstream file(std::string(LAS_SOURCE_DIR) + "/urdf/scout_mini.urdf");
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("<joint name=\"" + joint + "\"");
  if (at == std::string::npos) throw std::runtime_error("no joint " + joint);
  const std::size_t xyz = text.find("xyz=\"", text.find("<origin", at));
  std::istringstream values(text.substr(xyz + 5, text.find('"', xyz + 5) - xyz - 5));
  Eigen::Vector3d origin;
  values >> origin.x() >> origin.y() >> origin.z();
  return origin;
}

TEST(SimConfig, UrdfMountsMatchTheSimulatedSensors) {
  const SimNodeConfig config = loadSimNodeConfig(YamlParamReader::fromFile(kConfig));
  EXPECT_TRUE(urdfJointOrigin("velodyne_joint").isApprox(config.sim.lidar.mount_xyz));
  EXPECT_TRUE(urdfJointOrigin("imu_joint").isApprox(config.sim.imu.mount_xyz));
  EXPECT_TRUE(config.sim.imu.mount_rpy.isZero()) << "the URDF's imu_joint has no rotation";
}

TEST(SimConversions, ImuMessageCarriesTheReadingAndItsNoise) {
  sim::ImuSample sample;
  sample.specific_force = Eigen::Vector3d(0.1, -0.2, 9.8);
  sample.angular_velocity = Eigen::Vector3d(0.01, 0.02, 0.3);
  const sim::ImuConfig config;
  const sensor_msgs::Imu msg = toImuMsg(sample, 12.5, config, "imu_link");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 12.5);
  EXPECT_EQ(msg.header.frame_id, "imu_link");
  EXPECT_DOUBLE_EQ(msg.orientation_covariance[0], -1.0);
  EXPECT_DOUBLE_EQ(msg.linear_acceleration.z, 9.8);
  EXPECT_DOUBLE_EQ(msg.angular_velocity.z, 0.3);
  EXPECT_NEAR(msg.angular_velocity_covariance[8], 1.7e-4 * 1.7e-4 * 200.0, 1e-15);
  EXPECT_DOUBLE_EQ(msg.angular_velocity_covariance[1], 0.0);
}

TEST(SimConversions, OdometryIsPlanarGroundTruth) {
  const nav_msgs::Odometry msg = toOdometryMsg(sim::Pose2{1.0, 2.0, M_PI / 2},
                                               sim::Twist2{0.5, -0.1}, 3.0, "world", "base_link");
  EXPECT_EQ(msg.header.frame_id, "world");
  EXPECT_EQ(msg.child_frame_id, "base_link");
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.y, 2.0);
  EXPECT_NEAR(msg.pose.pose.orientation.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(msg.pose.pose.orientation.w, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(msg.twist.twist.angular.z, -0.1);
}

TEST(SimConversions, TransformIsTheOdometryPose) {
  const nav_msgs::Odometry odom =
      toOdometryMsg(sim::Pose2{-4.0, 2.5, -2.0}, sim::Twist2{0.5, 0.2}, 12.345, "map_gt", "robot");
  const geometry_msgs::TransformStamped tf = toTransformMsg(odom);
  EXPECT_EQ(tf.header.frame_id, "map_gt");
  EXPECT_EQ(tf.child_frame_id, "robot");
  EXPECT_EQ(tf.header.stamp, ros::Time(12.345));
  EXPECT_DOUBLE_EQ(tf.transform.translation.x, -4.0);
  EXPECT_DOUBLE_EQ(tf.transform.translation.y, 2.5);
  EXPECT_DOUBLE_EQ(tf.transform.translation.z, 0.0);
  EXPECT_NEAR(tf.transform.rotation.z, std::sin(-1.0), 1e-12);
  EXPECT_NEAR(tf.transform.rotation.w, std::cos(-1.0), 1e-12);
  EXPECT_DOUBLE_EQ(tf.transform.rotation.x, 0.0);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
