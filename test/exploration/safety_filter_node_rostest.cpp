// Commands through a running safety_filter_node: passed on a clear road, stopped before a wall,
// stopped without a scan and when the planner goes quiet.
#include <cmath>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

/// Points `distance` ahead across the path (a wall), at sensor height.
sensor_msgs::PointCloud2 wall(double distance) {
  common::LidarScan scan;
  scan.frame_id = "velodyne";
  for (double y = -2.0; y <= 2.0; y += 0.02) {
    common::LidarPoint p;
    p.x = static_cast<float>(distance);
    p.y = static_cast<float>(y);
    scan.points.push_back(p);
  }
  return ros_conversions::toPointCloud2(scan);
}

class SafetyFilterNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/test/points", 5);
    command_pub_ = nh_.advertise<geometry_msgs::Twist>("/cmd_vel_raw", 5);
    output_sub_ = nh_.subscribe("/cmd_vel", 50, &SafetyFilterNodeTest::onOutput, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while (ros::ok() && ros::WallTime::now() < deadline &&
           (cloud_pub_.getNumSubscribers() == 0 || command_pub_.getNumSubscribers() == 0 ||
            output_sub_.getNumPublishers() == 0)) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(command_pub_.getNumSubscribers(), 0U) << "safety_filter_node never subscribed";
  }

  void onOutput(const geometry_msgs::Twist::ConstPtr& msg) { outputs_.push_back(*msg); }

  // Sends the scan (if any) and then the command, and returns what came out for it.
  geometry_msgs::Twist through(const sensor_msgs::PointCloud2* scan, double v, double w) {
    if (scan != nullptr) {
      cloud_pub_.publish(*scan);
      spinFor(0.1);
    }
    const std::size_t before = outputs_.size();
    geometry_msgs::Twist command;
    command.linear.x = v;
    command.angular.z = w;
    command_pub_.publish(command);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(5.0);
    while (ros::ok() && outputs_.size() == before && ros::WallTime::now() < deadline) spinFor(0.01);
    EXPECT_GT(outputs_.size(), before) << "no output for a command";
    return outputs_.empty() ? geometry_msgs::Twist() : outputs_.back();
  }

  void spinFor(double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      ros::spinOnce();
      ros::WallDuration(0.005).sleep();
    }
  }

  ros::NodeHandle nh_;
  ros::Publisher cloud_pub_, command_pub_;
  ros::Subscriber output_sub_;
  std::vector<geometry_msgs::Twist> outputs_;
};

TEST_F(SafetyFilterNodeTest, LimitsCommandsByTheLatestScan) {
  // No scan yet: nothing moves.
  geometry_msgs::Twist out = through(nullptr, 1.0, 0.2);
  EXPECT_EQ(out.linear.x, 0.0);
  EXPECT_EQ(out.angular.z, 0.0);
  // A clear road (a wall 30 m away): the command passes unchanged.
  const sensor_msgs::PointCloud2 far = wall(30.0);
  out = through(&far, 1.0, 0.2);
  EXPECT_DOUBLE_EQ(out.linear.x, 1.0);
  EXPECT_DOUBLE_EQ(out.angular.z, 0.2);
  // A wall 2 m ahead: slowed, curvature kept.
  const sensor_msgs::PointCloud2 near = wall(2.0);
  out = through(&near, 1.8, 0.3);
  EXPECT_GT(out.linear.x, 0.0);
  EXPECT_LT(out.linear.x, 1.8);
  EXPECT_NEAR(out.angular.z / out.linear.x, 0.3 / 1.8, 1e-9);
  // A wall within the margin: stopped dead.
  const sensor_msgs::PointCloud2 touching = wall(0.4);
  out = through(&touching, 0.5, 0.0);
  EXPECT_EQ(out.linear.x, 0.0);
  // Driving on a clear road, then the planner goes quiet: zero within max_command_age + 0.05 s.
  out = through(&far, 0.8, 0.0);
  EXPECT_DOUBLE_EQ(out.linear.x, 0.8);
  const std::size_t before = outputs_.size();
  spinFor(0.8);
  ASSERT_GT(outputs_.size(), before) << "no stop when the planner went quiet";
  EXPECT_EQ(outputs_.back().linear.x, 0.0);
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "safety_filter_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
