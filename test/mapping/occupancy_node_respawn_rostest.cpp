// Kills a running occupancy_node (SIGKILL, no chance to save) and checks that roslaunch's respawn
// brings it back with the map it had autosaved, and that it maps on from there.
#include <signal.h>

#include <cmath>

#include <gtest/gtest.h>
#include <lidar_active_slam/ExplorationStatus.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <xmlrpcpp/XmlRpc.h>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

/// The pid of a running node, through its XML-RPC getPid; -1 when it cannot be asked.
int pidOf(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_result) || pid_result.size() < 3) return -1;
  return static_cast<int>(pid_result[2]);
}

class OccupancyNodeRespawn : public ::testing::Test {
 protected:
  void SetUp() override {
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/test/cloud", 5);
    odometry_pub_ = nh_.advertise<nav_msgs::Odometry>("/test/odometry", 5);
    image_sub_ = nh_.subscribe("/active_slam/local_map", 5, &OccupancyNodeRespawn::onImage, this);
    map_sub_ = nh_.subscribe("/map", 5, &OccupancyNodeRespawn::onMap, this);
    ASSERT_TRUE(waitForNode(20.0)) << "occupancy_node never subscribed";
  }

  void onImage(const sensor_msgs::Image::ConstPtr&) { ++images_; }
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    map_ = *msg;
    ++maps_;
  }

  bool waitForNode(double seconds) {
    return waitUntil(seconds, [this] {
      return cloud_pub_.getNumSubscribers() > 0 && odometry_pub_.getNumSubscribers() > 0;
    });
  }

  template <typename Condition>
  bool waitUntil(double seconds, Condition done) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && !done() && ros::WallTime::now() < deadline) {
      ros::spinOnce();
      ros::WallDuration(0.01).sleep();
    }
    return done();
  }

  // Odometry, then the box room scanned from (x, 0) in the odom frame; waits for its local map.
  bool send(double x) {
    stamp_ += 0.1;
    nav_msgs::Odometry odometry;
    odometry.header.stamp.fromSec(stamp_);
    odometry.header.frame_id = "odom";
    odometry.child_frame_id = "base_link";
    odometry.pose.pose.position.x = x;
    odometry.pose.pose.position.z = 0.2;
    odometry.pose.pose.orientation.w = 1.0;
    odometry_pub_.publish(odometry);
    ros::WallDuration(0.1).sleep();
    common::LidarScan scan =
        common::scanBoxRoom(common::BoxRoom{}, common::SpinningLidarPattern{}, x, 0.0, 0.5);
    for (common::LidarPoint& p : scan.points) {
      p.x = static_cast<float>(p.x + x);
      p.z = static_cast<float>(p.z + 0.5);
    }
    scan.stamp = stamp_;
    scan.frame_id = "odom";
    const std::size_t before = images_;
    cloud_pub_.publish(ros_conversions::toPointCloud2(scan));
    return waitUntil(10.0, [this, before] { return images_ > before; });
  }

  std::size_t knownCells() const {
    std::size_t known = 0;
    for (const std::int8_t v : map_.data) known += v >= 0 ? 1U : 0U;
    return known;
  }

  ros::NodeHandle nh_;
  ros::Publisher cloud_pub_, odometry_pub_;
  ros::Subscriber image_sub_, map_sub_;
  nav_msgs::OccupancyGrid map_;
  std::size_t images_ = 0;
  std::size_t maps_ = 0;
  double stamp_ = 100.0;
};

TEST_F(OccupancyNodeRespawn, AKilledNodeComesBackWithItsMap) {
  ASSERT_TRUE(send(0.0)) << "no local map for a good scan";
  ASSERT_TRUE(waitUntil(5.0, [this] { return knownCells() > 1000; })) << "no /map";
  const std::size_t known = knownCells();
  ros::WallDuration(1.5).sleep();  // three autosave periods

  const int pid = pidOf("/occupancy_node");
  ASSERT_GT(pid, 0) << "cannot find occupancy_node's pid";
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  map_ = nav_msgs::OccupancyGrid();
  const std::size_t maps_before = maps_;
  // roslaunch restarts it after respawn_delay; it republishes the map it reloaded, without a scan.
  ASSERT_TRUE(waitUntil(30.0, [this, maps_before] { return maps_ > maps_before; }))
      << "occupancy_node did not come back with a map";
  EXPECT_NE(pidOf("/occupancy_node"), pid);
  EXPECT_GE(knownCells(), known * 95 / 100) << "the map was lost in the restart";
  ASSERT_TRUE(waitForNode(20.0));
  ros::WallDuration(0.5).sleep();
  EXPECT_TRUE(send(2.0)) << "the restarted node does not map";
  EXPECT_GE(knownCells(), known * 95 / 100);
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "occupancy_node_respawn_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
