// occupancy_node with pose_source tf: a cloud in the LiDAR frame, odom -> base_link -> velodyne
// from TF. Checks that the scan lands where TF says and that the local map follows the heading.
#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <lidar_active_slam/ExplorationStatus.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/ros/occupancy_conversion.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

geometry_msgs::TransformStamped transform(const char* parent, const char* child, double x, double y,
                                          double z, double yaw, const ros::Time& t) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = t;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.translation.x = x;
  tf.transform.translation.y = y;
  tf.transform.translation.z = z;
  tf.transform.rotation.z = std::sin(0.5 * yaw);
  tf.transform.rotation.w = std::cos(0.5 * yaw);
  return tf;
}

TEST(OccupancyNodeTf, SensorFrameCloudIsPlacedByTf) {
  ros::NodeHandle nh;
  std::vector<sensor_msgs::Image> images;
  nav_msgs::OccupancyGrid map;
  ExplorationStatus status;
  ros::Publisher cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("/test/sensor_cloud", 5);
  ros::Subscriber image_sub = nh.subscribe<sensor_msgs::Image>(
      "/active_slam/local_map", 5,
      [&images](const sensor_msgs::Image::ConstPtr& m) { images.push_back(*m); });
  ros::Subscriber map_sub = nh.subscribe<nav_msgs::OccupancyGrid>(
      "/map", 5, [&map](const nav_msgs::OccupancyGrid::ConstPtr& m) { map = *m; });
  ros::Subscriber status_sub = nh.subscribe<ExplorationStatus>(
      "/active_slam/exploration", 5,
      [&status](const ExplorationStatus::ConstPtr& m) { status = *m; });
  tf2_ros::TransformBroadcaster broadcaster;
  tf2_ros::StaticTransformBroadcaster static_broadcaster;
  const ros::WallTime ready = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && cloud_pub.getNumSubscribers() == 0 && ros::WallTime::now() < ready) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(cloud_pub.getNumSubscribers(), 0U);
  static_broadcaster.sendTransform(
      transform("base_link", "velodyne", 0.0, 0.0, 0.3, 0.0, ros::Time(0)));

  // The robot at (1, 0.5) facing +y; the LiDAR 0.3 m above base_link (0.2 m above ground).
  const double yaw = M_PI / 2.0;
  common::LidarScan scan =
      common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, 1.0, 0.5, 0.5);
  for (common::LidarPoint& p : scan.points) {  // room axes -> sensor axes (rotate by -yaw)
    const float x = p.x;
    const float y = p.y;
    p.x = static_cast<float>(std::cos(yaw) * x + std::sin(yaw) * y);
    p.y = static_cast<float>(-std::sin(yaw) * x + std::cos(yaw) * y);
  }
  scan.frame_id = "velodyne";
  for (int attempt = 0; attempt < 20 && images.empty(); ++attempt) {
    const ros::Time stamp = ros::Time::now();
    broadcaster.sendTransform(transform("odom", "base_link", 1.0, 0.5, 0.2, yaw, stamp));
    ros::WallDuration(0.1).sleep();
    scan.stamp = stamp.toSec();
    cloud_pub.publish(ros_conversions::toPointCloud2(scan));
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(1.0);
    while (ros::ok() && images.empty() && ros::WallTime::now() < deadline) {
      ros::spinOnce();
      ros::WallDuration(0.01).sleep();
    }
  }
  ASSERT_FALSE(images.empty()) << "no local map from a TF-placed cloud";
  const ros::WallTime settle = ros::WallTime::now() + ros::WallDuration(0.5);
  while (ros::ok() && ros::WallTime::now() < settle) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }

  // The north wall (y = 6) is 5.5 m ahead: 13-14 pixels above the centre.
  const mapping::LocalMap local = ros_conversions::localMapFromImageMsg(images.back(), 0.4);
  bool wall_ahead = false;
  for (int row = 127 - 16; row <= 127 - 11; ++row) {
    wall_ahead = wall_ahead || local.at(row, 127) == mapping::kLocalMapOccupied;
  }
  EXPECT_TRUE(wall_ahead);
  EXPECT_EQ(local.at(127, 127), mapping::kLocalMapFree);
  // In /map the east wall is at x = 10 (the cloud was rotated back by TF).
  ASSERT_GT(map.info.width, 0U);
  bool east_wall = false;
  for (double x = 9.8; x <= 10.2; x += 0.2) {
    const int cx = static_cast<int>(std::floor((x - map.info.origin.position.x) / 0.2));
    const int cy = static_cast<int>(std::floor((0.5 - map.info.origin.position.y) / 0.2));
    east_wall = east_wall || map.data[static_cast<std::size_t>(cy) * map.info.width + cx] >= 60;
  }
  EXPECT_TRUE(east_wall);
  EXPECT_DOUBLE_EQ(status.explorable_area, 123.0);  // from the global parameter
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "occupancy_node_tf_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
