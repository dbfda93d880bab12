// Injected faults against one running node, on a clock this test drives (/clock): a valid stream
// on every input, then 10 s of malformed messages at 100 Hz on every subscribed topic between the
// valid ones, then the clock jumping back 5 s (a simulator reset, a bag loop). The node must stay
// up (still subscribed), keep its warnings throttled, keep processing the valid stream (its
// output, where it has one, keeps coming) and, after the jump, reset or refuse cleanly and carry
// on. Which node, its inputs and its output: private parameters of the .test file.
//   ~node: its name; ~inputs: ["topic kind", ...] with kind cloud, imu, odometry, grid, twist,
//   status, string; ~output: "topic kind" (kind image, odometry, twist, grid, status) or "";
//   ~cloud_frame (velodyne), ~odometry_frame (map): frames of the clouds and odometry sent.
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>

#include "lidar_active_slam/ExplorationStatus.h"
#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

constexpr double kStep = 0.01;  // s of simulated time per clock tick (100 Hz: the burst rate)
const double kNaN = std::numeric_limits<double>::quiet_NaN();

const common::LidarScan& roomScan() {
  static const common::LidarScan scan = [] {
    common::SpinningLidarPattern pattern;
    pattern.firings_per_revolution = 360;
    common::LidarScan s = common::scanBoxRoom(common::BoxRoom{}, pattern, 0.5, -0.3, 0.4);
    s.frame_id = "velodyne";
    return s;
  }();
  return scan;
}

std::string& cloudFrame() {
  static std::string frame = "velodyne";
  return frame;
}
std::string& odometryFrame() {
  static std::string frame = "map";
  return frame;
}

sensor_msgs::PointCloud2 cloud(ros::Time stamp, int fault) {
  common::LidarScan scan = roomScan();
  scan.frame_id = cloudFrame();
  scan.stamp = stamp.toSec();
  sensor_msgs::PointCloud2 msg = ros_conversions::toPointCloud2(scan);
  msg.header.stamp = stamp;
  switch (fault) {
    case 0:
      msg.fields.clear();
      break;
    case 1:
      msg.data.resize(5);
      break;
    case 2:
      msg.width = 4000000000U;
      break;
    case 3:
      msg.point_step = 0;
      break;
    default:
      break;
  }
  return msg;
}

sensor_msgs::Imu imu(ros::Time stamp, int fault) {
  sensor_msgs::Imu msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "imu_link";
  msg.orientation.w = 1.0;
  msg.linear_acceleration.z = 9.81;
  if (fault == 0) msg.linear_acceleration.x = kNaN;
  if (fault == 1) msg.angular_velocity.z = std::numeric_limits<double>::infinity();
  if (fault == 2) msg.header.stamp = ros::Time(1.0);  // far in the past
  if (fault == 3) msg.linear_acceleration.z = 1e300;
  return msg;
}

nav_msgs::Odometry odometry(ros::Time stamp, int fault) {
  nav_msgs::Odometry msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = odometryFrame();
  msg.child_frame_id = "base_link";
  msg.pose.pose.orientation.w = 1.0;
  if (fault == 0) msg.pose.pose.position.x = kNaN;
  if (fault == 1) msg.pose.pose.orientation.z = kNaN;
  if (fault == 2) msg.pose.pose.position.y = std::numeric_limits<double>::infinity();
  if (fault == 3) msg.pose.pose.orientation.w = 0.0;  // a zero quaternion
  return msg;
}

nav_msgs::OccupancyGrid grid(ros::Time stamp, int fault) {
  nav_msgs::OccupancyGrid msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "map";
  msg.info.resolution = 0.2F;
  msg.info.width = 100;
  msg.info.height = 100;
  msg.info.origin.position.x = -10.0;
  msg.info.origin.position.y = -10.0;
  msg.info.origin.orientation.w = 1.0;
  msg.data.assign(100 * 100, 0);
  if (fault == 0) msg.data.resize(17);
  if (fault == 1) msg.info.resolution = 0.0F;
  if (fault == 2) msg.info.width = 4000000000U;
  if (fault == 3) msg.info.resolution = std::numeric_limits<float>::quiet_NaN();
  return msg;
}

geometry_msgs::Twist twist(int fault) {
  geometry_msgs::Twist msg;
  msg.linear.x = 0.3;
  if (fault == 0) msg.linear.x = kNaN;
  if (fault == 1) msg.angular.z = std::numeric_limits<double>::infinity();
  if (fault == 2) msg.linear.x = 1e300;
  if (fault == 3) msg.angular.z = -kNaN;
  return msg;
}

ExplorationStatus status(ros::Time stamp, double elapsed, int fault) {
  ExplorationStatus msg;
  msg.header.stamp = stamp;
  msg.explored_area = 10.0 + elapsed;
  msg.explorable_area = 400.0;
  msg.explored_ratio = msg.explored_area / msg.explorable_area;
  msg.elapsed = elapsed;
  if (fault == 0) msg.explored_area = kNaN;
  if (fault == 1) msg.explored_ratio = 7.0;
  if (fault == 2) msg.elapsed = -std::numeric_limits<double>::infinity();
  if (fault == 3) msg.header.stamp = ros::Time(1.0);
  return msg;
}

std_msgs::String text(int fault) {
  std_msgs::String msg;
  msg.data = "contact with wall_3";
  if (fault == 0) msg.data.clear();
  if (fault == 1) msg.data.assign(100000, '\xff');
  if (fault == 2) msg.data = std::string("a\0b", 3);
  return msg;
}

struct Input {
  std::string topic;
  std::string kind;
  ros::Publisher pub;
};

class NodeFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle private_nh("~");
    ASSERT_TRUE(private_nh.getParam("node", node_)) << "~node not set";
    std::vector<std::string> inputs;
    ASSERT_TRUE(private_nh.getParam("inputs", inputs)) << "~inputs not set";
    std::string output;
    private_nh.getParam("output", output);
    private_nh.getParam("cloud_frame", cloudFrame());
    private_nh.getParam("odometry_frame", odometryFrame());
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    for (const std::string& line : inputs) {
      Input in;
      std::istringstream words(line);
      words >> in.topic >> in.kind;
      if (in.kind == "cloud") {
        in.pub = nh_.advertise<sensor_msgs::PointCloud2>(in.topic, 200);
      } else if (in.kind == "imu") {
        in.pub = nh_.advertise<sensor_msgs::Imu>(in.topic, 2000);
      } else if (in.kind == "odometry") {
        in.pub = nh_.advertise<nav_msgs::Odometry>(in.topic, 200);
      } else if (in.kind == "grid") {
        in.pub = nh_.advertise<nav_msgs::OccupancyGrid>(in.topic, 200);
      } else if (in.kind == "twist") {
        in.pub = nh_.advertise<geometry_msgs::Twist>(in.topic, 200);
      } else if (in.kind == "status") {
        in.pub = nh_.advertise<ExplorationStatus>(in.topic, 200);
      } else if (in.kind == "string") {
        in.pub = nh_.advertise<std_msgs::String>(in.topic, 200);
      } else {
        FAIL() << "unknown input kind '" << in.kind << "' in '" << line << "'";
      }
      inputs_.push_back(in);
    }
    if (!output.empty()) {
      std::istringstream words(output);
      std::string topic, kind;
      words >> topic >> kind;
      const auto count = [this](const auto&) { ++outputs_; };
      if (kind == "image") {
        output_sub_ = nh_.subscribe<sensor_msgs::Image>(topic, 100, count);
      } else if (kind == "odometry") {
        output_sub_ = nh_.subscribe<nav_msgs::Odometry>(
            topic, 100, [this](const nav_msgs::Odometry::ConstPtr& msg) {
              ++outputs_;
              const auto& p = msg->pose.pose;
              if (!std::isfinite(p.position.x + p.position.y + p.position.z + p.orientation.x +
                                 p.orientation.y + p.orientation.z + p.orientation.w)) {
                ++non_finite_outputs_;
              }
            });
      } else if (kind == "twist") {
        output_sub_ = nh_.subscribe<geometry_msgs::Twist>(
            topic, 100, [this](const geometry_msgs::Twist::ConstPtr& msg) {
              ++outputs_;
              if (!std::isfinite(msg->linear.x + msg->linear.y + msg->angular.z)) {
                ++non_finite_outputs_;
              }
            });
      } else if (kind == "grid") {
        output_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(topic, 100, count);
      } else if (kind == "status") {
        output_sub_ = nh_.subscribe<ExplorationStatus>(topic, 100, count);
      } else {
        FAIL() << "unknown output kind '" << kind << "'";
      }
    }
    log_sub_ = nh_.subscribe("/rosout", 1000, &NodeFaults::onLog, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    while (ros::ok() && ros::WallTime::now() < deadline && !allSubscribed()) tick();
    ASSERT_TRUE(allSubscribed()) << node_ << " never subscribed to every input";
  }

  bool allSubscribed() const {
    for (const Input& in : inputs_) {
      if (in.pub.getNumSubscribers() == 0) return false;
    }
    return clock_pub_.getNumSubscribers() > 0 &&
           (!output_sub_ || output_sub_.getNumPublishers() > 0);
  }

  void onLog(const rosgraph_msgs::Log::ConstPtr& msg) {
    if (msg->name == "/" + node_ && msg->level >= rosgraph_msgs::Log::WARN) {
      warnings_.push_back(msg->msg);
    }
  }

  void tick() {
    now_ += kStep;
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(now_);
    clock_pub_.publish(clock);
    ros::WallDuration(kStep).sleep();
    ros::spinOnce();
  }

  // The valid stream: IMU at 100 Hz, odometry at 50 Hz, scans, commands and statuses at 10 Hz,
  // maps at 1 Hz; with `faulty`, one malformed message on every input every tick besides.
  void run(double seconds, bool faulty) {
    const auto ticks = static_cast<int>(std::lround(seconds / kStep));
    for (int i = 0; i < ticks && ros::ok(); ++i, ++phase_) {
      const ros::Time stamp(now_);
      for (Input& in : inputs_) {
        const bool valid = in.kind == "imu" || (in.kind == "odometry" && phase_ % 2 == 0) ||
                           (in.kind == "grid" && phase_ % 100 == 0) || phase_ % 10 == 0;
        if (valid && in.kind != "string") publish(in, stamp, -1);
        if (faulty) {
          publish(in, stamp, fault_ % 4);
          ++malformed_;
        }
      }
      ++fault_;
      tick();
    }
  }

  void publish(Input& in, ros::Time stamp, int fault) {
    if (in.kind == "cloud") in.pub.publish(cloud(stamp, fault));
    if (in.kind == "imu") in.pub.publish(imu(stamp, fault));
    if (in.kind == "odometry") in.pub.publish(odometry(stamp, fault));
    if (in.kind == "grid") in.pub.publish(grid(stamp, fault));
    if (in.kind == "twist") in.pub.publish(twist(fault));
    if (in.kind == "status") in.pub.publish(status(stamp, now_ - 100.0, fault));
    if (in.kind == "string") in.pub.publish(text(fault));
  }

  ros::NodeHandle nh_;
  std::string node_;
  std::vector<Input> inputs_;
  ros::Publisher clock_pub_;
  ros::Subscriber output_sub_, log_sub_;
  double now_ = 100.0;
  long phase_ = 0;
  int fault_ = 0;
  std::size_t malformed_ = 0;
  std::size_t outputs_ = 0;             // messages on ~output so far
  std::size_t non_finite_outputs_ = 0;  // of them with a NaN or infinite pose or velocity
  std::vector<std::string> warnings_;
};

TEST_F(NodeFaults, MalformedBurstsAndTimeGoingBackwardsAreSurvived) {
  run(3.0, false);
  if (output_sub_) {
    ASSERT_GT(outputs_, 0U) << node_ << " gave no output on the valid stream";
  }
  const std::size_t warnings_before = warnings_.size();
  std::size_t outputs_before = outputs_;
  run(8.0, true);
  if (output_sub_) {
    EXPECT_GT(outputs_, outputs_before) << "the valid stream was lost in the burst";
  }
  outputs_before = outputs_;
  run(2.0, true);
  if (output_sub_) {
    EXPECT_GT(outputs_, outputs_before) << "the valid stream was lost late in the burst";
  }
  for (const Input& in : inputs_) {
    EXPECT_GT(in.pub.getNumSubscribers(), 0U) << node_ << " is gone (" << in.topic << ")";
  }
  const std::size_t said = warnings_.size() - warnings_before;
  EXPECT_LT(said, malformed_ / 20)
      << node_ << ": " << said << " warnings for " << malformed_ << " malformed inputs";
  now_ -= 5.0;  // the clock goes back: a simulator reset, a bag loop
  run(1.0, false);
  outputs_before = outputs_;
  run(5.0, false);  // time to start afresh (lio_node initialises on the IMU again)
  for (const Input& in : inputs_) {
    EXPECT_GT(in.pub.getNumSubscribers(), 0U) << node_ << " is gone after the time jump";
  }
  if (output_sub_) {
    EXPECT_GT(outputs_, outputs_before) << node_ << " did not carry on after the time jump";
  }
  EXPECT_EQ(non_finite_outputs_, 0U) << node_ << " passed a malformed input on";
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_faults_rostest");
  return RUN_ALL_TESTS();
}
