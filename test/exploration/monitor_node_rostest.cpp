// Feeds a running monitor_node one short run, bad readings included, and checks the files it
// writes when its duration is over.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <nlohmann/json.hpp>

#include "lidar_active_slam/ExplorationStatus.h"
#include "lidar_active_slam/exploration/tum_trajectory.hpp"

namespace lidar_active_slam {
namespace {

const std::string kOutput = "/tmp/lidar_active_slam_monitor_rostest";

void waitForSubscriber(const ros::Publisher& publisher) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (publisher.getNumSubscribers() == 0 && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(publisher.getNumSubscribers(), 0U) << publisher.getTopic() << " has no subscriber";
}

TEST(MonitorNode, WritesTheRunWithoutTheBadReadings) {
  ros::NodeHandle nh;
  ros::Publisher status = nh.advertise<ExplorationStatus>("/active_slam/exploration", 10);
  ros::Publisher odom = nh.advertise<nav_msgs::Odometry>("/test/odom", 10);
  ros::Publisher collision = nh.advertise<std_msgs::String>("/sim/collision", 10);
  ros::Publisher map = nh.advertise<nav_msgs::OccupancyGrid>("/map", 5);
  waitForSubscriber(status);
  waitForSubscriber(odom);
  waitForSubscriber(collision);
  waitForSubscriber(map);

  nav_msgs::OccupancyGrid grid;
  grid.info.width = 20;
  grid.info.height = 10;
  grid.info.resolution = 0.5F;
  grid.data.assign(200, 0);
  map.publish(grid);
  ros::WallDuration(0.2).sleep();
  // A map whose data does not fill its size must be ignored: were it taken, map.png could not be
  // drawn at all.
  nav_msgs::OccupancyGrid broken = grid;
  broken.data.resize(50);
  map.publish(broken);

  for (int i = 0; i <= 10; ++i) {
    nav_msgs::Odometry pose;
    pose.header.stamp = ros::Time::now();
    pose.pose.pose.position.x = 0.3 * i;  // 3 m in all
    pose.pose.pose.orientation.w = 1.0;   // a zero quaternion is no pose for trajectory.tum
    odom.publish(pose);
    ExplorationStatus s;
    s.header.stamp = pose.header.stamp;
    s.explored_area = 10.0 * i;
    s.explorable_area = 100.0;
    s.explored_ratio = 0.1 * i;
    s.map_entropy = 100.0 - 10.0 * i;
    status.publish(s);
    if (i == 5) {
      s.map_entropy = std::numeric_limits<double>::quiet_NaN();
      status.publish(s);
      nav_msgs::Odometry nan_pose = pose;
      nan_pose.pose.pose.position.y = std::numeric_limits<double>::infinity();
      odom.publish(nan_pose);
      std_msgs::String hit;
      hit.data = "wall_1";
      for (int k = 0; k < 5; ++k) collision.publish(hit);  // one contact, several reports
    }
    ros::WallDuration(0.1).sleep();
  }

  const std::string json_path = kOutput + "/run.json";
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (!std::filesystem::exists(json_path) && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.1).sleep();
  }
  ASSERT_TRUE(std::filesystem::exists(json_path)) << "monitor_node wrote no run.json";
  ros::WallDuration(0.5).sleep();  // let the writer finish the other files
  std::ifstream in(json_path);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json run = nlohmann::json::parse(text.str());
  EXPECT_EQ(run["samples"].get<int>(), 11);
  EXPECT_EQ(run["refused_readings"].get<int>(), 2);
  EXPECT_EQ(run["collisions"].get<int>(), 1);
  EXPECT_NEAR(run["trajectory_length_m"].get<double>(), 3.0, 1e-6);
  EXPECT_NEAR(run["explored_ratio"].get<double>(), 1.0, 1e-9);
  EXPECT_FALSE(run["success"].get<bool>());  // rho 1 but a collision
  EXPECT_TRUE(std::filesystem::exists(kOutput + "/run.csv"));
  EXPECT_TRUE(std::filesystem::exists(kOutput + "/map.png"));
  // The trajectory, streamed to disk as it came (exploration::TumStream) and published whole:
  // the 11 poses in order, the non-finite one left out.
  const std::vector<exploration::TumPose> poses = exploration::readTum(kOutput + "/trajectory.tum");
  ASSERT_EQ(poses.size(), 11U);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_NEAR(poses[i].x, 0.3 * static_cast<double>(i), 1e-6);
    EXPECT_EQ(poses[i].y, 0.0);
    if (i > 0) {
      EXPECT_GT(poses[i].time, poses[i - 1].time);
    }
  }
  EXPECT_FALSE(std::filesystem::exists(kOutput + "/ground_truth.tum")) << "no ground-truth topic";
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  // The files of an earlier run go; not the folder: monitor_node, started beside this test, may
  // have opened its trajectories' hidden working files in it already.
  std::error_code ignored;
  std::vector<std::filesystem::path> earlier;
  for (const auto& entry :
       std::filesystem::directory_iterator(lidar_active_slam::kOutput, ignored)) {
    if (entry.path().filename().string().rfind('.', 0) != 0) earlier.push_back(entry.path());
  }
  for (const auto& path : earlier) std::filesystem::remove_all(path);
  ros::init(argc, argv, "monitor_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
