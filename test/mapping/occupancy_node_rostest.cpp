// Feeds a running occupancy_node registered scans of a box room with their odometry, and checks
// /map, the local map, the exploration status, the save services and the bad-input handling.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>
#include <lidar_active_slam/ExplorationStatus.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/mapping/map_server_io.hpp"
#include "lidar_active_slam/ros/occupancy_conversion.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

const common::BoxRoom kRoom;  // x in [-10, 10], y in [-6, 6]

class OccupancyNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/test/cloud", 5);
    odometry_pub_ = nh_.advertise<nav_msgs::Odometry>("/test/odometry", 5);
    image_sub_ = nh_.subscribe("/active_slam/local_map", 5, &OccupancyNodeTest::onImage, this);
    map_sub_ = nh_.subscribe("/map", 5, &OccupancyNodeTest::onMap, this);
    status_sub_ = nh_.subscribe("/active_slam/exploration", 5, &OccupancyNodeTest::onStatus, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while (ros::ok() &&
           (cloud_pub_.getNumSubscribers() == 0 || odometry_pub_.getNumSubscribers() == 0 ||
            image_sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(cloud_pub_.getNumSubscribers(), 0U) << "occupancy_node never subscribed";
  }

  void onImage(const sensor_msgs::Image::ConstPtr& msg) { images_.push_back(*msg); }
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) { map_ = *msg; }
  void onStatus(const ExplorationStatus::ConstPtr& msg) { status_ = *msg; }

  // Sends odometry (robot at x, y, 0.2 m with `yaw`) and then `points` in the odom frame, and
  // waits for `images` local maps in total; false when they do not come.
  bool send(const std::vector<common::LidarPoint>& points, double x, double y, double yaw,
            std::size_t images, double timeout = 10.0) {
    stamp_ += 0.1;
    nav_msgs::Odometry odometry;
    odometry.header.stamp.fromSec(stamp_);
    odometry.header.frame_id = "odom";
    odometry.child_frame_id = "base_link";
    odometry.pose.pose.position.x = x;
    odometry.pose.pose.position.y = y;
    odometry.pose.pose.position.z = 0.2;
    odometry.pose.pose.orientation.z = std::sin(0.5 * yaw);
    odometry.pose.pose.orientation.w = std::cos(0.5 * yaw);
    odometry_pub_.publish(odometry);
    ros::WallDuration(0.1).sleep();  // the pose must be there before the cloud
    common::LidarScan scan;
    scan.stamp = stamp_;
    scan.frame_id = "odom";
    scan.points = points;
    cloud_pub_.publish(ros_conversions::toPointCloud2(scan));
    return waitForImages(images, timeout);
  }

  bool waitForImages(std::size_t count, double seconds) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && images_.size() < count && ros::WallTime::now() < deadline) {
      ros::spinOnce();
      ros::WallDuration(0.01).sleep();
    }
    return images_.size() >= count;
  }

  // Lets messages in flight arrive.
  void settle(double seconds) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      ros::spinOnce();
      ros::WallDuration(0.01).sleep();
    }
  }

  static std::vector<common::LidarPoint> roomScan(double x, double y) {
    std::vector<common::LidarPoint> points =
        common::scanBoxRoom(kRoom, common::SpinningLidarPattern{}, x, y, 0.5).points;
    for (common::LidarPoint& p : points) {
      p.x = static_cast<float>(p.x + x);
      p.y = static_cast<float>(p.y + y);
      p.z = static_cast<float>(p.z + 0.5);
    }
    return points;
  }

  int mapValue(double x, double y) const {
    const double r = map_.info.resolution;
    const int cx = static_cast<int>(std::floor((x - map_.info.origin.position.x) / r));
    const int cy = static_cast<int>(std::floor((y - map_.info.origin.position.y) / r));
    if (cx < 0 || cy < 0 || cx >= static_cast<int>(map_.info.width) ||
        cy >= static_cast<int>(map_.info.height)) {
      return -1;
    }
    return map_.data[static_cast<std::size_t>(cy) * map_.info.width + cx];
  }

  bool occupiedNear(double x, double y) const {
    for (double dy = -0.2; dy <= 0.2; dy += 0.2) {
      for (double dx = -0.2; dx <= 0.2; dx += 0.2) {
        if (mapValue(x + dx, y + dy) >= 60) return true;
      }
    }
    return false;
  }

  ros::NodeHandle nh_;
  ros::Publisher cloud_pub_;
  ros::Publisher odometry_pub_;
  ros::Subscriber image_sub_;
  ros::Subscriber map_sub_;
  ros::Subscriber status_sub_;
  std::vector<sensor_msgs::Image> images_;
  nav_msgs::OccupancyGrid map_;
  ExplorationStatus status_;
  double stamp_ = 100.0;
};

TEST_F(OccupancyNodeTest, MapsTheRoomAndSurvivesBadInput) {
  // 1. A scan from the centre, facing +x: the east wall is 10 m ahead.
  ASSERT_TRUE(send(roomScan(0.0, 0.0), 0.0, 0.0, 0.0, 1)) << "no local map for a good scan";
  settle(0.5);
  ASSERT_GT(map_.info.width, 0U) << "no /map";
  EXPECT_EQ(map_.header.frame_id, "odom");
  EXPECT_TRUE(occupiedNear(10.0, 0.0));
  EXPECT_TRUE(occupiedNear(-10.0, 2.0));
  EXPECT_TRUE(occupiedNear(3.0, 6.0));
  const int interior = mapValue(3.0, 1.0);
  EXPECT_GE(interior, 0);
  EXPECT_LE(interior, 45);
  EXPECT_EQ(mapValue(12.0, 0.0), -1);

  sensor_msgs::Image image = images_.back();
  EXPECT_EQ(image.encoding, "32FC1");
  EXPECT_EQ(image.width, 256U);
  EXPECT_EQ(image.height, 256U);
  EXPECT_EQ(image.header.frame_id, "base_link");
  mapping::LocalMap local = ros_conversions::localMapFromImageMsg(image, 0.4);
  const auto occupiedInRows = [&local](int first, int last, int col) {
    for (int row = first; row <= last; ++row) {
      if (local.at(row, col) == mapping::kLocalMapOccupied) return true;
    }
    return false;
  };
  EXPECT_TRUE(occupiedInRows(127 - 27, 127 - 23, 127)) << "east wall not at the top centre";
  EXPECT_EQ(local.at(127, 127), mapping::kLocalMapFree);
  EXPECT_EQ(local.at(127 - 40, 127), mapping::kLocalMapUnknown);  // 16 m ahead: beyond the wall
  EXPECT_GT(status_.explored_ratio, 0.5);
  EXPECT_DOUBLE_EQ(status_.explorable_area, 240.0);
  // Three-state H(m) (eq. 12): the explorable cells not yet known, clamped at 0.
  EXPECT_NEAR(status_.map_entropy, std::max(0.0, (240.0 - status_.explored_area) / 0.04), 1e-6);

  // 2. Turned to face +y: the north wall (6 m) is now ahead, at the top centre.
  ASSERT_TRUE(send(roomScan(0.0, 0.0), 0.0, 0.0, M_PI / 2.0, 2));
  local = ros_conversions::localMapFromImageMsg(images_.back(), 0.4);
  EXPECT_TRUE(occupiedInRows(127 - 17, 127 - 13, 127)) << "north wall not at the top centre";
  EXPECT_FALSE(occupiedInRows(127 - 27, 127 - 23, 127));

  // 3. Bad input: NaN-only and empty clouds, a pose jump. None gives a local map.
  const std::size_t before = images_.size();
  std::vector<common::LidarPoint> nans(100);
  for (common::LidarPoint& p : nans) p.x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(send(nans, 0.0, 0.0, M_PI / 2.0, before + 1, 1.5));
  EXPECT_FALSE(send({}, 0.0, 0.0, M_PI / 2.0, before + 1, 1.5));
  EXPECT_FALSE(send(roomScan(0.0, 0.0), 500.0, -300.0, 0.0, before + 1, 1.5));
  sensor_msgs::PointCloud2 malformed;
  malformed.width = 10;
  malformed.height = 1;
  malformed.data.resize(3);
  cloud_pub_.publish(malformed);
  settle(0.5);
  EXPECT_EQ(images_.size(), before);

  // 4. Points kilometres away ride along a good scan: dropped, the map does not grow.
  std::vector<common::LidarPoint> far = roomScan(0.5, 0.0);
  common::LidarPoint distant;
  distant.x = 4000.0F;
  distant.y = -2500.0F;
  distant.z = 1.0F;
  far.push_back(distant);
  ASSERT_TRUE(send(far, 0.5, 0.0, 0.0, before + 1)) << "the node stopped after bad input";
  settle(0.5);
  EXPECT_LT(static_cast<double>(map_.info.width) * map_.info.resolution, 40.0);
  EXPECT_LT(static_cast<double>(map_.info.height) * map_.info.resolution, 40.0);
  EXPECT_TRUE(occupiedNear(10.0, 0.0)) << "the map was corrupted";
  EXPECT_LE(mapValue(3.0, 1.0), 45);
  EXPECT_GE(mapValue(3.0, 1.0), 0);
}

TEST_F(OccupancyNodeTest, EpisodeResetAndTheServiceStartTheMapsAfresh) {
  ASSERT_TRUE(send(roomScan(0.0, 0.0), 0.0, 0.0, 0.0, images_.size() + 1));
  settle(0.3);
  ASSERT_GE(mapValue(3.0, 1.0), 0);
  // The same room seen from 50 m further east: a pose jump within an episode.
  std::vector<common::LidarPoint> east = roomScan(0.0, 0.0);
  for (common::LidarPoint& p : east) p.x += 50.0F;
  const std::size_t before = images_.size();
  EXPECT_FALSE(send(east, 50.0, 0.0, 0.0, before + 1, 1.5)) << "a 50 m jump was mapped";

  // The simulator announces a new episode starting just after the last cloud.
  ros::Publisher reset = nh_.advertise<std_msgs::Header>("/sim/episode_reset", 1);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (reset.getNumSubscribers() == 0 && ros::WallTime::now() < deadline) settle(0.05);
  ASSERT_GT(reset.getNumSubscribers(), 0U) << "occupancy_node does not listen to the reset";
  std_msgs::Header episode;
  episode.seq = 1;
  episode.frame_id = "world";
  episode.stamp.fromSec(stamp_ + 0.05);
  reset.publish(episode);
  settle(0.5);
  ASSERT_TRUE(send(east, 50.0, 0.0, 0.0, before + 1)) << "the new episode's start was refused";
  settle(0.3);
  EXPECT_GE(mapValue(53.0, 1.0), 0);
  EXPECT_EQ(mapValue(3.0, 1.0), -1) << "the old episode's map survived the reset";
  EXPECT_LT(status_.trajectory_length, 1e-9);

  // ~reset does the same.
  std_srvs::Empty empty;
  ASSERT_TRUE(ros::service::waitForService("/occupancy_node/reset", 5000));
  ASSERT_TRUE(ros::service::call("/occupancy_node/reset", empty));
  ASSERT_TRUE(send(roomScan(0.0, 0.0), 0.0, 0.0, 0.0, before + 2));
  settle(0.3);
  EXPECT_GE(mapValue(3.0, 1.0), 0);
  EXPECT_EQ(mapValue(53.0, 1.0), -1);
}

TEST_F(OccupancyNodeTest, SaveServicesWriteMapServerAndOctomapFiles) {
  ASSERT_TRUE(send(roomScan(-1.0, 0.5), -1.0, 0.5, 0.0, images_.size() + 1));
  std_srvs::Trigger save;
  ASSERT_TRUE(ros::service::waitForService("/occupancy_node/save_map", 5000));
  ASSERT_TRUE(ros::service::call("/occupancy_node/save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  const std::string yaml = "/tmp/las_occupancy_node_rostest_map.yaml";
  const mapping::MapServerMap map = mapping::loadMapServer(yaml);
  EXPECT_GT(map.width, 100);
  EXPECT_GT(mapping::freeArea(map), 150.0);
  ASSERT_TRUE(ros::service::call("/occupancy_node/save_octomap", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  EXPECT_GT(std::filesystem::file_size("/tmp/las_occupancy_node_rostest_map.bt"), 100U);
  std::filesystem::remove(yaml);
  std::filesystem::remove("/tmp/las_occupancy_node_rostest_map.pgm");
  std::filesystem::remove("/tmp/las_occupancy_node_rostest_map.bt");
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "occupancy_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
