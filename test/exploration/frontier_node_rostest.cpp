// frontier_node with sim_node and occupancy_node: 60 s of sim time of exploration.
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include "lidar_active_slam/ExplorationStatus.h"

namespace {

struct Recorder {
  std::vector<double> cmd_times;
  int moving = 0;
  std::vector<double> explored;
  int collisions = 0;
  void onCmd(const geometry_msgs::Twist::ConstPtr& msg) {
    cmd_times.push_back(ros::Time::now().toSec());
    if (msg->linear.x != 0.0 || msg->angular.z != 0.0) ++moving;
  }
  void onExploration(const lidar_active_slam::ExplorationStatus::ConstPtr& msg) {
    explored.push_back(msg->explored_area);
  }
  void onCollision(const std_msgs::String::ConstPtr&) { ++collisions; }
};

TEST(FrontierNode, ExploresForSixtySimulatedSecondsWithoutAHit) {
  ros::NodeHandle nh;
  Recorder r;
  ros::Subscriber a = nh.subscribe("/cmd_vel", 50, &Recorder::onCmd, &r);
  ros::Subscriber b = nh.subscribe("/active_slam/exploration", 50, &Recorder::onExploration, &r);
  ros::Subscriber c = nh.subscribe("/sim/collision", 50, &Recorder::onCollision, &r);
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(280.0);
  // Wait for the pipeline (the first map), then 60 s of sim time.
  while (r.explored.empty() && ros::WallTime::now() < give_up) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_FALSE(r.explored.empty()) << "no exploration status";
  const double start = ros::Time::now().toSec();
  while (ros::Time::now().toSec() < start + 60.0 && ros::WallTime::now() < give_up) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GE(ros::Time::now().toSec(), start + 60.0) << "the simulation did not reach 60 s";
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.explored.back(), r.explored.front() + 50.0)
      << r.explored.front() << " -> " << r.explored.back() << " m^2";
  // /cmd_vel at 10 Hz of sim time over the last 50 s.
  int in_window = 0;
  for (const double t : r.cmd_times) in_window += (t >= start + 10.0 && t < start + 60.0) ? 1 : 0;
  EXPECT_GE(in_window, 450);
  EXPECT_LE(in_window, 550);
  EXPECT_GT(r.moving, 100);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "frontier_node_rostest");
  return RUN_ALL_TESTS();
}
