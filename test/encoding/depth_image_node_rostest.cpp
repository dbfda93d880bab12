// Publishes clouds to a running depth_image_node and checks the images it sends back.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/ros/image_conversion.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

class DepthImageNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    publisher_ = nh_.advertise<sensor_msgs::PointCloud2>("/test/points", 5);
    imu_publisher_ = nh_.advertise<sensor_msgs::Imu>("/test/imu", 100);
    odometry_publisher_ = nh_.advertise<nav_msgs::Odometry>("/test/odom", 5);
    subscriber_ = nh_.subscribe("/active_slam/depth_image", 5, &DepthImageNodeTest::onImage, this);
    const ros::Time deadline = ros::Time::now() + ros::Duration(20.0);
    while (ros::ok() &&
           (publisher_.getNumSubscribers() == 0 || subscriber_.getNumPublishers() == 0 ||
            imu_publisher_.getNumSubscribers() == 0 ||
            odometry_publisher_.getNumSubscribers() == 0) &&
           ros::Time::now() < deadline) {
      ros::Duration(0.05).sleep();
    }
    ASSERT_GT(publisher_.getNumSubscribers(), 0U) << "depth_image_node never subscribed";
    ASSERT_GT(imu_publisher_.getNumSubscribers(), 0U) << "no IMU subscription (deskew: imu)";
  }

  void onImage(const sensor_msgs::Image::ConstPtr& msg) { images_.push_back(*msg); }

  // Publishes msg and waits for the image count to reach `count`.
  bool publishAndWait(const sensor_msgs::PointCloud2& msg, std::size_t count) {
    publisher_.publish(msg);
    const ros::Time deadline = ros::Time::now() + ros::Duration(5.0);
    while (ros::ok() && images_.size() < count && ros::Time::now() < deadline) {
      ros::spinOnce();
      ros::Duration(0.01).sleep();
    }
    return images_.size() >= count;
  }

  // Lets the node take what was published before the next message (its topics are separate
  // connections, so order across them is not kept otherwise).
  static void settle() {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(0.3);
    while (ros::WallTime::now() < until) {
      ros::spinOnce();
      ros::WallDuration(0.01).sleep();
    }
  }

  ros::NodeHandle nh_;
  ros::Publisher publisher_;
  ros::Publisher imu_publisher_;
  ros::Publisher odometry_publisher_;
  ros::Subscriber subscriber_;
  std::vector<sensor_msgs::Image> images_;
};

TEST_F(DepthImageNodeTest, PublishesTheImageOfACloud) {
  common::LidarScan scan =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.0, 0.0, 0.5);
  scan.stamp = 1234.5;
  scan.frame_id = "velodyne";
  ASSERT_TRUE(publishAndWait(ros_conversions::toPointCloud2(scan), 1));
  const sensor_msgs::Image& msg = images_.back();
  EXPECT_EQ(msg.encoding, "32FC1");
  EXPECT_EQ(msg.height, 16U);
  EXPECT_EQ(msg.width, 256U);
  EXPECT_EQ(msg.header.frame_id, "velodyne");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 1234.5);
  const encoding::DepthImage image = ros_conversions::fromImageMsg(msg);
  // The horizontal beam looking along +x (the row of the +1 deg beam, column 128) sees the wall at
  // x = 10 m; the lowest beam straight ahead sees the floor at 0.5 / tan(15 deg).
  EXPECT_NEAR(image.at(7, 128), 10.0 / std::cos(M_PI / 180.0), 0.02);
  EXPECT_NEAR(image.at(15, 128), 0.5 / std::sin(15.0 * M_PI / 180.0), 0.02);
}

TEST_F(DepthImageNodeTest, SurvivesMalformedClouds) {
  sensor_msgs::PointCloud2 bad;
  bad.height = 1;
  bad.width = 100;
  bad.point_step = 16;
  bad.row_step = 1600;
  bad.data.resize(10);  // far too short, and no fields at all
  publisher_.publish(bad);
  common::LidarScan scan =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.0, 0.0, 0.5);
  scan.frame_id = "velodyne";
  const std::size_t before = images_.size();
  ASSERT_TRUE(publishAndWait(ros_conversions::toPointCloud2(scan), before + 1))
      << "no image after a malformed cloud: the node died or stalled";
  EXPECT_EQ(images_.size(), before + 1) << "the malformed cloud produced an image";
}

// A blind sensor is not a clear road: an empty cloud, an all-NaN one and one whose returns are all
// beyond max_range give no image (an image of 80 m everywhere would read "nothing in sight").
TEST_F(DepthImageNodeTest, RefusesCloudsWithNoValidReturn) {
  common::LidarScan empty;
  empty.frame_id = "velodyne";
  common::LidarScan nan_scan = empty;
  common::LidarScan far_scan = empty;
  for (int i = 0; i < 1000; ++i) {
    common::LidarPoint p;
    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    nan_scan.points.push_back(p);
    const double azimuth = 2.0 * M_PI * i / 1000.0;
    p.x = static_cast<float>(200.0 * std::cos(azimuth));
    p.y = static_cast<float>(200.0 * std::sin(azimuth));
    p.z = 0.0F;
    far_scan.points.push_back(p);
  }
  const std::size_t before = images_.size();
  publisher_.publish(ros_conversions::toPointCloud2(empty));
  publisher_.publish(ros_conversions::toPointCloud2(nan_scan));
  publisher_.publish(ros_conversions::toPointCloud2(far_scan));
  common::LidarScan scan =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.0, 0.0, 0.5);
  scan.frame_id = "velodyne";
  scan.stamp = 77.0;
  ASSERT_TRUE(publishAndWait(ros_conversions::toPointCloud2(scan), before + 1))
      << "no image after the blind clouds: the node died or stalled";
  // Let anything late arrive before counting.
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(0.3);
  while (ros::WallTime::now() < until) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_EQ(images_.size(), before + 1) << "a blind cloud produced an image";
  EXPECT_DOUBLE_EQ(images_.back().header.stamp.toSec(), 77.0);
}

// The share of pixels of a and b within 2 cm of each other.
double agreement(const encoding::DepthImage& a, const encoding::DepthImage& b) {
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.range.size() && i < b.range.size(); ++i) {
    if (std::abs(a.range[i] - b.range[i]) < 0.02F) ++same;
  }
  return static_cast<double>(same) / static_cast<double>(a.range.size());
}

// deskew: imu. A sweep taken while turning at pi/3 rad/s (each point seen from the heading at its
// own time) with gyro readings of that turn gives the image of the sweep taken at rest at the
// sweep's end; the same sweep without IMU readings covering it is encoded as it came (smeared),
// and a non-finite velocity on the odometry is ignored.
TEST_F(DepthImageNodeTest, DeskewsATurningSweepWithTheImu) {
  const double w = M_PI / 3.0;
  const common::LidarScan rest =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 0.0, 0.0, 0.5);
  float end = 0.0F;
  for (const auto& p : rest.points) end = std::max(end, p.time);
  common::LidarScan turning = rest;
  turning.frame_id = "velodyne";
  for (auto& p : turning.points) {
    // The sensor's heading at p.time is w (p.time - end) from its heading at the end.
    const double a = w * double(end - p.time);
    const double x = p.x, y = p.y;
    p.x = static_cast<float>(std::cos(a) * x - std::sin(a) * y);
    p.y = static_cast<float>(std::sin(a) * x + std::cos(a) * y);
  }
  nav_msgs::Odometry odometry;
  odometry.header.stamp.fromSec(500.0);
  odometry.twist.twist.linear.x = std::numeric_limits<double>::quiet_NaN();
  odometry_publisher_.publish(odometry);
  for (int k = -4; k <= 20; ++k) {
    sensor_msgs::Imu imu;
    imu.header.stamp.fromSec(500.0 + 0.005 * k);
    imu.header.frame_id = "imu_link";
    imu.orientation.w = 1.0;
    imu.linear_acceleration.z = 9.80665;
    imu.angular_velocity.z = w;
    imu_publisher_.publish(imu);
  }
  settle();
  std::size_t count = images_.size();
  turning.stamp = 500.0;
  ASSERT_TRUE(publishAndWait(ros_conversions::toPointCloud2(turning), ++count));
  const encoding::DepthImage deskewed = ros_conversions::fromImageMsg(images_.back());
  EXPECT_DOUBLE_EQ(images_.back().header.stamp.toSec(), 500.0) << "the scan's stamp is kept";
  common::LidarScan at_rest = rest;
  at_rest.frame_id = "velodyne";
  at_rest.stamp = 700.0;  // no IMU reading near: as it came, and at rest that is right
  ASSERT_TRUE(publishAndWait(ros_conversions::toPointCloud2(at_rest), ++count));
  const encoding::DepthImage still = ros_conversions::fromImageMsg(images_.back());
  turning.stamp = 900.0;  // no IMU reading near: encoded smeared
  ASSERT_TRUE(publishAndWait(ros_conversions::toPointCloud2(turning), ++count));
  const encoding::DepthImage smeared = ros_conversions::fromImageMsg(images_.back());

  EXPECT_GT(agreement(deskewed, still), 0.95);
  EXPECT_LT(agreement(smeared, still), 0.8) << "the turn does not smear the sweep: no test";
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "depth_image_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
