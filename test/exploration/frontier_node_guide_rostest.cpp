// frontier_node with drive: false (the guide of a guided policy card) on a clock this test
// drives: its plan comes at every decision (control_rate), /cmd_vel never.
#include <cmath>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

constexpr double kStep = 0.01;  // s of simulated time per clock tick

/// 20 x 20 m at 0.1 m: a free 6 x 6 m square around the robot in unknown space (frontiers 3 m
/// away).
nav_msgs::OccupancyGrid map(ros::Time stamp) {
  nav_msgs::OccupancyGrid msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "odom";
  msg.info.resolution = 0.1F;
  msg.info.width = 200;
  msg.info.height = 200;
  msg.info.origin.position.x = -10.0;
  msg.info.origin.position.y = -10.0;
  msg.info.origin.orientation.w = 1.0;
  msg.data.assign(200 * 200, -1);
  for (int r = 70; r < 130; ++r) {
    for (int c = 70; c < 130; ++c) msg.data[static_cast<std::size_t>(r) * 200 + c] = 0;
  }
  return msg;
}

nav_msgs::Odometry odometry(ros::Time stamp) {
  nav_msgs::Odometry msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "odom";
  msg.pose.pose.orientation.w = 1.0;
  return msg;
}

/// A ring of returns 8 m away: nothing near.
sensor_msgs::PointCloud2 cloud(ros::Time stamp) {
  common::LidarScan scan;
  scan.frame_id = "velodyne";
  scan.stamp = stamp.toSec();
  for (int i = 0; i < 720; ++i) {
    const double azimuth = 2.0 * M_PI * i / 720.0;
    common::LidarPoint p;
    p.x = static_cast<float>(8.0 * std::cos(azimuth));
    p.y = static_cast<float>(8.0 * std::sin(azimuth));
    scan.points.push_back(p);
  }
  return ros_conversions::toPointCloud2(scan);
}

struct Plan {
  double time;  // the test's clock when it arrived
  nav_msgs::Path path;
};

TEST(FrontierNodeGuide, PlansAtEveryDecisionAndNeverCommands) {
  ros::NodeHandle nh;
  double now = 100.0;
  std::vector<Plan> plans;
  std::size_t commands = 0;
  ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("/test/map", 10);
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/test/odom", 100);
  ros::Publisher cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("/test/points", 100);
  ros::Subscriber cmd_sub = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr&) { ++commands; });
  ros::Subscriber plan_sub = nh.subscribe<nav_msgs::Path>("/frontier_node/plan", 100,
                                                          [&](const nav_msgs::Path::ConstPtr& msg) {
                                                            plans.push_back({now, *msg});
                                                          });
  const auto tick = [&]() {
    now += kStep;
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(now);
    clock_pub.publish(clock);
    ros::WallDuration(2.0 * kStep).sleep();
    ros::spinOnce();
  };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && ros::WallTime::now() < deadline &&
         (map_pub.getNumSubscribers() == 0 || odom_pub.getNumSubscribers() == 0 ||
          cloud_pub.getNumSubscribers() == 0 || plan_sub.getNumPublishers() == 0 ||
          clock_pub.getNumSubscribers() == 0)) {
    tick();
  }
  ASSERT_GT(plan_sub.getNumPublishers(), 0U) << "frontier_node never advertised its plan";
  ASSERT_GT(odom_pub.getNumSubscribers(), 0U) << "frontier_node never subscribed";

  // 4 s of the clock with all inputs at 10 Hz.
  for (int i = 0; i < 400 && ros::ok(); ++i) {
    if (i % 10 == 0) {
      const ros::Time stamp(now);
      map_pub.publish(map(stamp));
      odom_pub.publish(odometry(stamp));
      cloud_pub.publish(cloud(stamp));
    }
    tick();
  }
  for (int i = 0; i < 20; ++i) tick();

  EXPECT_EQ(cmd_sub.getNumPublishers(), 0U) << "frontier_node advertised /cmd_vel";
  EXPECT_EQ(commands, 0U) << "frontier_node commanded with drive: false";
  // A plan at every decision (control_rate 10 Hz) over the last 3 s, to a frontier 3 m away.
  std::size_t recent = 0;
  for (const Plan& p : plans) recent += p.time >= now - 3.0;
  EXPECT_GE(recent, 25U) << plans.size() << " plans in all";
  EXPECT_LE(recent, 33U);
  ASSERT_FALSE(plans.empty());
  const nav_msgs::Path& last = plans.back().path;
  EXPECT_EQ(last.header.frame_id, "odom");
  ASSERT_GE(last.poses.size(), 2U);
  const auto& goal = last.poses.back().pose.position;
  EXPECT_GT(std::hypot(goal.x, goal.y), 2.0) << "the plan does not reach the free square's edge";
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "frontier_node_guide_rostest");
  return RUN_ALL_TESTS();
}
