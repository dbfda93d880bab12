// Drives a running policy_node: inputs in give cmd_vel and decisions; no inputs give zero.
#include <cstring>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "lidar_active_slam/PolicyDecision.h"

namespace lidar_active_slam {
namespace {

sensor_msgs::Image image(int height, int width, float value) {
  sensor_msgs::Image msg;
  msg.header.stamp = ros::Time::now();
  msg.height = static_cast<std::uint32_t>(height);
  msg.width = static_cast<std::uint32_t>(width);
  msg.encoding = "32FC1";
  msg.step = msg.width * 4;
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  for (std::size_t i = 0; i < msg.data.size(); i += 4) std::memcpy(&msg.data[i], &value, 4);
  return msg;
}

class PolicyNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("/test/depth_image", 2);
    map_pub_ = nh_.advertise<sensor_msgs::Image>("/test/local_map", 2);
    cmd_sub_ = nh_.subscribe("/cmd_vel", 50, &PolicyNodeTest::onCmd, this);
    decision_sub_ = nh_.subscribe("/active_slam/decision", 50, &PolicyNodeTest::onDecision, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    while (ros::ok() && ros::WallTime::now() < deadline &&
           (depth_pub_.getNumSubscribers() == 0 || map_pub_.getNumSubscribers() == 0 ||
            cmd_sub_.getNumPublishers() == 0 || decision_sub_.getNumPublishers() == 0)) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(depth_pub_.getNumSubscribers(), 0U) << "policy_node never subscribed";
  }

  void onCmd(const geometry_msgs::Twist::ConstPtr& msg) { commands_.push_back(*msg); }
  void onDecision(const PolicyDecision::ConstPtr& msg) { decisions_.push_back(*msg); }

  // Publishes at 10 Hz for `seconds`, the map only when `with_map`.
  void publishFor(double seconds, bool with_depth, bool with_map) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      if (with_map) map_pub_.publish(image(256, 256, 0.5F));
      if (with_depth) depth_pub_.publish(image(16, 256, 12.0F));
      for (int i = 0; i < 10; ++i) {
        ros::spinOnce();
        ros::WallDuration(0.01).sleep();
      }
    }
    ros::spinOnce();
  }

  static bool isZero(const geometry_msgs::Twist& t) {
    return t.linear.x == 0.0 && t.linear.y == 0.0 && t.angular.z == 0.0;
  }

  ros::NodeHandle nh_;
  ros::Publisher depth_pub_;
  ros::Publisher map_pub_;
  ros::Subscriber cmd_sub_;
  ros::Subscriber decision_sub_;
  std::vector<geometry_msgs::Twist> commands_;
  std::vector<PolicyDecision> decisions_;
};

TEST_F(PolicyNodeTest, DrivesOnInputsAndStopsWhenTheyStop) {
  // Depth images without a local map: zero velocity, no decisions.
  publishFor(1.0, true, false);
  ASSERT_FALSE(commands_.empty()) << "no cmd_vel at all";
  for (const auto& c : commands_) EXPECT_TRUE(isZero(c)) << "drove without a map";
  EXPECT_TRUE(decisions_.empty());

  // Both inputs: the policy drives, one decision per depth image.
  commands_.clear();
  publishFor(2.0, true, true);
  ASSERT_GE(decisions_.size(), 10U);
  const PolicyDecision& d = decisions_.back();
  EXPECT_LT(d.linear_index, 9);
  EXPECT_LT(d.angular_index, 9);
  EXPECT_GT(d.linear_velocity, 0.0);  // every linear action is forward
  EXPECT_LE(d.linear_velocity, 1.8);  // no cap by default: the card's whole table
  EXPECT_DOUBLE_EQ(d.chosen_linear_velocity, d.linear_velocity);
  EXPECT_FALSE(d.speed_capped);
  EXPECT_GT(d.inference_time_ms, 0.0);
  EXPECT_FALSE(isZero(commands_.back()));
  EXPECT_DOUBLE_EQ(commands_.back().linear.x, d.linear_velocity);

  // Inputs stop: within max_input_age (0.5 s) plus a watchdog period the node sends zero.
  commands_.clear();
  publishFor(1.5, false, false);
  ASSERT_FALSE(commands_.empty()) << "no zero command after the inputs stopped";
  EXPECT_TRUE(isZero(commands_.back()));
  std::size_t moving = 0;
  for (const auto& c : commands_) moving += !isZero(c);
  EXPECT_EQ(moving, 0U) << "a decision came after the inputs stopped";
}

// compact.yaml has no guide: the plan and odometry topics (policy.yaml's defaults) stay unheard.
TEST_F(PolicyNodeTest, ACardWithoutAGuideSubscribesToNeitherGuideTopic) {
  ros::Publisher plan = nh_.advertise<nav_msgs::Path>("/frontier_node/plan", 1);
  ros::Publisher odometry = nh_.advertise<nav_msgs::Odometry>("/lio/odometry", 1);
  // Long enough for a subscription made with the depth image's to connect.
  publishFor(2.0, true, true);
  EXPECT_EQ(plan.getNumSubscribers(), 0U);
  EXPECT_EQ(odometry.getNumSubscribers(), 0U);
  EXPECT_GT(depth_pub_.getNumSubscribers(), 0U);
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "policy_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
