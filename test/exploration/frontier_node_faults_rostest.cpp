// Injected faults against a running frontier_node on a clock this test drives (/clock, half
// speed): inputs that stop for 0.3 s, time that goes backwards, bursts of malformed messages at
// 100 Hz on every subscribed topic. The node runs with the shipped config/frontier.yaml.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

constexpr double kStep = 0.01;  // s of simulated time per clock tick

/// 20 x 20 m at 0.1 m around the robot: a free 6 x 6 m square in unknown space, so that there
/// are frontiers 3 m away to drive to.
nav_msgs::OccupancyGrid map(ros::Time stamp) {
  nav_msgs::OccupancyGrid msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "map";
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
  msg.header.frame_id = "map";
  msg.pose.pose.orientation.w = 1.0;
  return msg;
}

/// A ring of returns 8 m away at sensor height: nothing near.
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

bool isZero(const geometry_msgs::Twist& t) {
  return t.linear.x == 0.0 && t.linear.y == 0.0 && t.angular.z == 0.0;
}

struct Received {
  double time;  // the test's clock when it arrived
  geometry_msgs::Twist twist;
};

class FrontierNodeFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("/test/map", 200);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("/test/odom", 200);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/test/points", 200);
    cmd_sub_ = nh_.subscribe("/cmd_vel", 1000, &FrontierNodeFaults::onCmd, this);
    log_sub_ = nh_.subscribe("/rosout", 1000, &FrontierNodeFaults::onLog, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    while (ros::ok() && ros::WallTime::now() < deadline &&
           (map_pub_.getNumSubscribers() == 0 || odom_pub_.getNumSubscribers() == 0 ||
            cloud_pub_.getNumSubscribers() == 0 || cmd_sub_.getNumPublishers() == 0 ||
            clock_pub_.getNumSubscribers() == 0)) {
      tick();
    }
    ASSERT_GT(odom_pub_.getNumSubscribers(), 0U) << "frontier_node never subscribed";
    ASSERT_GT(cmd_sub_.getNumPublishers(), 0U) << "frontier_node never advertised /cmd_vel";
  }

  void onCmd(const geometry_msgs::Twist::ConstPtr& msg) { commands_.push_back({now_, *msg}); }
  void onLog(const rosgraph_msgs::Log::ConstPtr& msg) {
    if (msg->name == "/frontier_node" && msg->level >= rosgraph_msgs::Log::WARN) {
      warnings_.push_back(msg->msg);
    }
  }
  // One clock for all the tests of this process, so that a new test does not jump it back.
  static double& simulatedTime() {
    static double time = 100.0;
    return time;
  }

  // One clock tick: kStep of simulated time in 2 kStep of wall time (half speed, so that a slow
  // node, e.g. under the sanitizers, is measured on the clock it lives by).
  void tick() {
    now_ += kStep;
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(now_);
    clock_pub_.publish(clock);
    ros::WallDuration(2.0 * kStep).sleep();
    ros::spinOnce();
  }

  // Runs the clock for `seconds`: with `inputs`, odometry at 50 Hz, scans at 10 Hz and the map at
  // 2 Hz; `each_tick` every tick.
  void run(double seconds, bool inputs, const std::function<void()>& each_tick = {}) {
    const auto ticks = static_cast<int>(std::lround(seconds / kStep));
    for (int i = 0; i < ticks && ros::ok(); ++i) {
      if (each_tick) each_tick();
      if (inputs) {
        const ros::Time stamp(now_);
        ++phase_;
        if (phase_ % 2 == 0) odom_pub_.publish(odometry(stamp));
        if (phase_ % 10 == 0) cloud_pub_.publish(cloud(stamp));
        if (phase_ % 50 == 1) map_pub_.publish(map(stamp));
        last_input_ = now_;
      }
      tick();
    }
  }

  bool warned(const std::string& text, std::size_t from = 0) const {
    for (std::size_t i = from; i < warnings_.size(); ++i) {
      if (warnings_[i].find(text) != std::string::npos) return true;
    }
    return false;
  }

  std::size_t movingSince(double time) const {
    std::size_t moving = 0;
    for (const Received& r : commands_) moving += r.time >= time && !isZero(r.twist);
    return moving;
  }

  ros::NodeHandle nh_;
  ros::Publisher clock_pub_, map_pub_, odom_pub_, cloud_pub_;
  ros::Subscriber cmd_sub_, log_sub_;
  double& now_ = simulatedTime();
  double last_input_ = 0.0;
  int phase_ = 0;
  std::vector<Received> commands_;
  std::vector<std::string> warnings_;
};

TEST_F(FrontierNodeFaults, AGapOfThreeTenthsStopsWithinTwoTenthsAndDrivingResumes) {
  run(3.0, true);
  ASSERT_GT(movingSince(now_ - 1.5), 5U) << "frontier_node never drove on fresh inputs";
  const double gap_start = last_input_;
  const std::size_t warnings_before = warnings_.size();
  run(0.3, false);
  double first_zero = -1.0;
  for (const Received& r : commands_) {
    if (r.time > gap_start && isZero(r.twist)) {
      first_zero = r.time;
      break;
    }
  }
  ASSERT_GT(first_zero, 0.0) << "no zero velocity during a 0.3 s gap";
  EXPECT_LE(first_zero - gap_start, 0.2) << "zero came " << first_zero - gap_start << " s late";
  EXPECT_EQ(movingSince(first_zero), 0U) << "moved again during the gap";
  EXPECT_TRUE(warned("zero velocity: no odometry", warnings_before)) << "did not say why";
  const double resumed = now_;
  run(2.0, true);
  EXPECT_GT(movingSince(resumed), 5U) << "did not resume when the inputs came back";
  EXPECT_FALSE(isZero(commands_.back().twist));
}

TEST_F(FrontierNodeFaults, TimeGoingBackwardsStartsAfresh) {
  run(2.0, true);
  ASSERT_GT(movingSince(now_ - 1.0), 3U);
  const std::size_t warnings_before = warnings_.size();
  now_ = 20.0;  // a simulator reset
  const double jump = now_;
  run(0.5, true);
  EXPECT_TRUE(warned("time went back", warnings_before)) << "the jump back went unnoticed";
  const double later = now_;
  run(2.0, true);
  EXPECT_GT(movingSince(later), 5U) << "did not drive again on the new timeline";
  for (const Received& r : commands_) {
    if (r.time < jump) continue;
    EXPECT_TRUE(std::isfinite(r.twist.linear.x) && std::isfinite(r.twist.angular.z));
  }
}

TEST_F(FrontierNodeFaults, MalformedBurstsAreSurvivedCountedAndThrottled) {
  run(2.0, true);
  const std::size_t warnings_before = warnings_.size();
  std::size_t malformed = 0;
  int kind = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto burst = [&]() {
    // 100 Hz on every subscribed topic, a different fault each tick.
    nav_msgs::OccupancyGrid bad_map = map(ros::Time(now_));
    nav_msgs::Odometry bad_odom = odometry(ros::Time(now_));
    sensor_msgs::PointCloud2 bad_cloud = cloud(ros::Time(now_));
    switch (kind++ % 4) {
      case 0:
        bad_map.data.resize(17);
        bad_odom.pose.pose.position.x = nan;
        bad_cloud.fields.clear();
        break;
      case 1:
        bad_map.info.resolution = 0.0F;
        bad_odom.pose.pose.orientation.z = nan;
        bad_cloud.data.resize(5);
        break;
      case 2:
        bad_map.info.width = 4000000000U;
        bad_odom.pose.pose.position.y = std::numeric_limits<double>::infinity();
        bad_cloud.width = 4000000000U;
        break;
      default:
        bad_map.info.resolution = std::numeric_limits<float>::quiet_NaN();
        bad_odom.pose.pose.orientation.w = nan;
        bad_cloud.point_step = 0;
        break;
    }
    map_pub_.publish(bad_map);
    odom_pub_.publish(bad_odom);
    cloud_pub_.publish(bad_cloud);
    malformed += 3;
  };
  const double from = now_;
  run(10.0, true, burst);
  // The valid stream in between is still processed: it keeps driving through the burst.
  EXPECT_GT(movingSince(from + 1.0), 30U) << "the valid stream was lost in the burst";
  const std::size_t said = warnings_.size() - warnings_before;
  EXPECT_LT(said, malformed / 20) << said << " warnings for " << malformed << " malformed inputs";
  EXPECT_TRUE(warned("so far", warnings_before)) << "the refusals were not counted";
  const double after = now_;
  run(2.0, true);
  EXPECT_GT(movingSince(after), 5U) << "frontier_node did not recover from the burst";
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "frontier_node_faults_rostest");
  return RUN_ALL_TESTS();
}
