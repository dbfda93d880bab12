// Injected faults against a running policy_node on a clock this test drives (/clock, half speed):
// inputs that stop, time that goes backwards, bursts of malformed messages, refused depth images,
// and the safety filter in front of a wall. The node runs with the shipped config/policy.yaml.
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/PolicyDecision.h"
#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

constexpr double kStep = 0.01;  // s of simulated time per clock tick

sensor_msgs::Image image(int height, int width, float value, ros::Time stamp) {
  sensor_msgs::Image msg;
  msg.header.stamp = stamp;
  msg.height = static_cast<std::uint32_t>(height);
  msg.width = static_cast<std::uint32_t>(width);
  msg.encoding = "32FC1";
  msg.step = msg.width * 4;
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  for (std::size_t i = 0; i < msg.data.size(); i += 4) std::memcpy(&msg.data[i], &value, 4);
  return msg;
}

/// A ring of returns 8 m away at sensor height: nothing in the swept path.
sensor_msgs::PointCloud2 cloud(double distance, ros::Time stamp) {
  common::LidarScan scan;
  scan.frame_id = "velodyne";
  scan.stamp = stamp.toSec();
  for (int i = 0; i < 720; ++i) {
    const double azimuth = 2.0 * M_PI * i / 720.0;
    common::LidarPoint p;
    p.x = static_cast<float>(distance * std::cos(azimuth));
    p.y = static_cast<float>(distance * std::sin(azimuth));
    p.z = 0.0F;
    scan.points.push_back(p);
  }
  return ros_conversions::toPointCloud2(scan);
}

/// A wall across the path, `distance` ahead of the sensor, from y = -2 to 2 m.
sensor_msgs::PointCloud2 wall(double distance, ros::Time stamp) {
  common::LidarScan scan;
  scan.frame_id = "velodyne";
  scan.stamp = stamp.toSec();
  for (double y = -2.0; y <= 2.0; y += 0.02) {
    common::LidarPoint p;
    p.x = static_cast<float>(distance);
    p.y = static_cast<float>(y);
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

class PolicyNodeFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("/test/depth_image", 200);
    map_pub_ = nh_.advertise<sensor_msgs::Image>("/test/local_map", 200);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/test/points", 200);
    cmd_sub_ = nh_.subscribe("/cmd_vel", 1000, &PolicyNodeFaults::onCmd, this);
    decision_sub_ =
        nh_.subscribe("/active_slam/decision", 1000, &PolicyNodeFaults::onDecision, this);
    log_sub_ = nh_.subscribe("/rosout", 1000, &PolicyNodeFaults::onLog, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    while (ros::ok() && ros::WallTime::now() < deadline &&
           (depth_pub_.getNumSubscribers() == 0 || map_pub_.getNumSubscribers() == 0 ||
            cloud_pub_.getNumSubscribers() == 0 || cmd_sub_.getNumPublishers() == 0 ||
            clock_pub_.getNumSubscribers() == 0)) {
      tick();
    }
    ASSERT_GT(cloud_pub_.getNumSubscribers(), 0U) << "policy_node never subscribed to the scan";
    ASSERT_GT(depth_pub_.getNumSubscribers(), 0U) << "policy_node never subscribed";
  }

  void onCmd(const geometry_msgs::Twist::ConstPtr& msg) { commands_.push_back({now_, *msg}); }
  // One clock for all the tests of this process, so that a new test does not jump it back.
  static double& simulatedTime() {
    static double time = 100.0;
    return time;
  }
  void onDecision(const PolicyDecision::ConstPtr& msg) { decisions_.push_back(*msg); }
  void onLog(const rosgraph_msgs::Log::ConstPtr& msg) {
    if (msg->name == "/policy_node" && msg->level >= rosgraph_msgs::Log::WARN) {
      warnings_.push_back(msg->msg);
    }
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

  // Runs the clock for `seconds`, sending valid inputs at 10 Hz when `inputs`, and calling
  // `each_tick` every tick.
  void run(double seconds, bool inputs, const std::function<void()>& each_tick = {},
           const std::function<sensor_msgs::PointCloud2(ros::Time)>& scan = {}) {
    const auto ticks = static_cast<int>(std::lround(seconds / kStep));
    for (int i = 0; i < ticks && ros::ok(); ++i) {
      if (each_tick) each_tick();
      if (inputs && ++phase_ % 10 == 0) {
        const ros::Time stamp(now_);
        cloud_pub_.publish(scan ? scan(stamp) : cloud(8.0, stamp));
        map_pub_.publish(image(256, 256, 0.5F, stamp));
        depth_pub_.publish(image(16, 256, 12.0F, stamp));
        last_input_ = now_;
      }
      tick();
    }
  }

  bool warned(const std::string& text) const {
    for (const std::string& w : warnings_) {
      if (w.find(text) != std::string::npos) return true;
    }
    return false;
  }

  std::size_t movingSince(double time) const {
    std::size_t moving = 0;
    for (const Received& r : commands_) moving += r.time >= time && !isZero(r.twist);
    return moving;
  }

  ros::NodeHandle nh_;
  ros::Publisher clock_pub_, depth_pub_, map_pub_, cloud_pub_;
  ros::Subscriber cmd_sub_, decision_sub_, log_sub_;
  double& now_ = simulatedTime();
  double last_input_ = 0.0;
  int phase_ = 0;
  std::vector<Received> commands_;
  std::vector<PolicyDecision> decisions_;
  std::vector<std::string> warnings_;
};

TEST_F(PolicyNodeFaults, AGapOfThreeTenthsStopsWithinTwoTenthsAndDrivingResumes) {
  run(2.0, true);
  ASSERT_GT(movingSince(now_ - 1.0), 5U) << "the policy never drove on fresh inputs";
  const double gap_start = last_input_;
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
  EXPECT_TRUE(warned("the depth image is")) << "did not say why it stopped";
  const double resumed = now_;
  run(1.5, true);
  EXPECT_GT(movingSince(resumed), 5U) << "did not resume when the inputs came back";
  EXPECT_FALSE(isZero(commands_.back().twist));
}

TEST_F(PolicyNodeFaults, TimeGoingBackwardsStopsAndStartsAfresh) {
  run(1.5, true);
  ASSERT_GT(movingSince(now_ - 0.5), 2U);
  now_ = 5.0;  // a simulator reset
  const double jump = now_;
  run(0.3, true);
  EXPECT_TRUE(warned("time went backwards")) << "the jump back went unnoticed";
  bool stopped = false;
  for (const Received& r : commands_) stopped = stopped || (r.time >= jump && isZero(r.twist));
  EXPECT_TRUE(stopped) << "no zero velocity after the clock jumped back";
  const double later = now_;
  run(1.5, true);
  EXPECT_GT(movingSince(later), 5U) << "did not drive again on the new timeline";
}

TEST_F(PolicyNodeFaults, ARefusedDepthImageStops) {
  run(1.0, true);
  const double from = now_;
  for (int i = 0; i < 10; ++i) {
    map_pub_.publish(image(256, 256, 0.5F, ros::Time(now_)));
    cloud_pub_.publish(cloud(8.0, ros::Time(now_)));
    depth_pub_.publish(image(16, 100, 12.0F, ros::Time(now_)));  // not the card's 16 x 256
    for (int k = 0; k < 10; ++k) tick();
  }
  EXPECT_EQ(movingSince(from + 0.05), 0U) << "drove on refused depth images";
  EXPECT_TRUE(warned("depth image refused")) << "did not say why it stopped";
}

TEST_F(PolicyNodeFaults, MalformedBurstsAreSurvivedCountedAndThrottled) {
  run(1.0, true);
  const std::size_t warnings_before = warnings_.size();
  const std::size_t decisions_before = decisions_.size();
  std::size_t malformed = 0;
  int kind = 0;
  const auto burst = [&]() {
    // 100 Hz on every subscribed topic, a different fault each tick.
    sensor_msgs::Image bad_image = image(16, 256, 12.0F, ros::Time(now_));
    sensor_msgs::PointCloud2 bad_cloud = cloud(8.0, ros::Time(now_));
    switch (kind++ % 4) {
      case 0:
        bad_image.encoding = "rgb8";
        bad_cloud.fields.clear();
        break;
      case 1:
        bad_image.data.resize(7);
        bad_cloud.data.resize(5);
        break;
      case 2:
        bad_image.height = 1000000;
        bad_cloud.width = 4000000000U;
        break;
      default:
        bad_image.step = 0;
        bad_cloud.point_step = 0;
        break;
    }
    sensor_msgs::Image bad_map = bad_image;
    bad_map.width = bad_map.width == 256 ? 255 : bad_map.width;
    depth_pub_.publish(bad_image);
    map_pub_.publish(bad_map);
    cloud_pub_.publish(bad_cloud);
    malformed += 3;
  };
  run(10.0, true, burst);
  // The valid stream in between is still processed: most of its depth images give a decision
  // (not all: one right after a refused map stops the robot, as it should).
  EXPECT_GT(decisions_.size() - decisions_before, 30U) << "the valid stream was lost in the burst";
  const std::size_t said = warnings_.size() - warnings_before;
  EXPECT_LT(said, malformed / 20) << said << " warnings for " << malformed << " malformed inputs";
  EXPECT_TRUE(warned("so far")) << "the refusals were not counted";
  // And it still drives normally afterwards.
  const double after = now_;
  run(1.5, true);
  EXPECT_GT(movingSince(after), 5U) << "policy_node did not recover from the burst";
}

// The safety filter (on in config/policy.yaml) holds the robot before a wall and without a scan.
TEST_F(PolicyNodeFaults, TheSafetyFilterStopsBeforeAWallAndWithoutAScan) {
  run(1.0, true);
  const double from = now_;
  run(1.0, true, {}, [](ros::Time stamp) { return wall(0.5, stamp); });
  std::size_t forward = 0;
  for (const Received& r : commands_) forward += r.time >= from + 0.15 && r.twist.linear.x > 0.0;
  EXPECT_EQ(forward, 0U) << "drove towards a wall 0.2 m ahead of the footprint";
  EXPECT_TRUE(warned("safety filter: stopped")) << "did not say why it stopped";
  // Depth images and maps without scans: no motion either.
  const double blind = now_;
  for (int i = 0; i < 10; ++i) {
    map_pub_.publish(image(256, 256, 0.5F, ros::Time(now_)));
    depth_pub_.publish(image(16, 256, 12.0F, ros::Time(now_)));
    for (int k = 0; k < 10; ++k) tick();
  }
  EXPECT_EQ(movingSince(blind + 0.35), 0U) << "drove without a scan";
  EXPECT_TRUE(warned("the scan is stale"));
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "policy_node_faults_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
