// Publishes clouds to a running depth_image_node and checks the images it sends back.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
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
    subscriber_ = nh_.subscribe("/active_slam/depth_image", 5, &DepthImageNodeTest::onImage, this);
    const ros::Time deadline = ros::Time::now() + ros::Duration(20.0);
    while (ros::ok() &&
           (publisher_.getNumSubscribers() == 0 || subscriber_.getNumPublishers() == 0) &&
           ros::Time::now() < deadline) {
      ros::Duration(0.05).sleep();
    }
    ASSERT_GT(publisher_.getNumSubscribers(), 0U) << "depth_image_node never subscribed";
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

  ros::NodeHandle nh_;
  ros::Publisher publisher_;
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

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "depth_image_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
