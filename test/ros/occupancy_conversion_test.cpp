// occupancy_node's message conversions, without a ROS master.
#include "lidar_active_slam/ros/occupancy_conversion.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

std_msgs::Header header(const char* frame) {
  std_msgs::Header h;
  h.frame_id = frame;
  h.stamp.fromSec(12.5);
  return h;
}

TEST(OccupancyConversion, GlobalGridValuesAndOrigin) {
  mapping::OccupancyGrid2D grid(mapping::OccupancyGridConfig{});
  grid.update({-3, 5}, true);
  grid.update({-2, 5}, false);
  const nav_msgs::OccupancyGrid msg = toOccupancyGridMsg(grid, header("odom"));
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_EQ(msg.info.width, 64U);
  EXPECT_EQ(msg.info.height, 64U);
  EXPECT_FLOAT_EQ(msg.info.resolution, 0.2F);
  EXPECT_NEAR(msg.info.origin.position.x, -64 * 0.2, 1e-9);
  EXPECT_NEAR(msg.info.origin.position.y, 0.0, 1e-9);
  const auto at = [&msg](int x, int y) {
    return msg.data[static_cast<std::size_t>((y - 0) * 64 + x + 64)];
  };
  EXPECT_EQ(at(-3, 5), 70);
  EXPECT_EQ(at(-2, 5), 40);
  EXPECT_EQ(at(-1, 5), -1);
  const nav_msgs::OccupancyGrid empty =
      toOccupancyGridMsg(mapping::OccupancyGrid2D(mapping::OccupancyGridConfig{}), header("odom"));
  EXPECT_EQ(empty.info.width, 0U);
  EXPECT_TRUE(empty.data.empty());
}

TEST(OccupancyConversion, LocalMapImageRoundTrip) {
  mapping::LocalMap map;
  map.size = 256;
  map.resolution = 0.4;
  map.cells.assign(65536, mapping::kLocalMapUnknown);
  map.cells[5] = mapping::kLocalMapOccupied;
  map.cells[300] = mapping::kLocalMapFree;
  const sensor_msgs::Image msg = localMapToImageMsg(map, header("base_link"));
  EXPECT_EQ(msg.encoding, "32FC1");
  EXPECT_EQ(msg.width, 256U);
  EXPECT_EQ(msg.height, 256U);
  EXPECT_EQ(msg.step, 1024U);
  const mapping::LocalMap back = localMapFromImageMsg(msg, 0.4);
  EXPECT_EQ(back.cells, map.cells);
  sensor_msgs::Image bad = msg;
  bad.encoding = "mono8";
  EXPECT_THROW(localMapFromImageMsg(bad, 0.4), std::invalid_argument);
  bad = msg;
  bad.data.resize(10);
  EXPECT_THROW(localMapFromImageMsg(bad, 0.4), std::invalid_argument);
}

TEST(OccupancyConversion, LocalGridPutsTheImageTopRowAheadOfTheRobot) {
  mapping::LocalMap map;
  map.size = 256;
  map.resolution = 0.4;
  map.cells.assign(65536, mapping::kLocalMapFree);
  map.cells[128] = mapping::kLocalMapOccupied;  // row 0 (farthest ahead), column 128
  const mapping::RobotPose robot{10.0, -3.0, 0.0, M_PI / 2.0};  // facing +y
  const nav_msgs::OccupancyGrid msg = localMapToOccupancyGridMsg(map, robot, header("odom"));
  // Find the occupied cell and its world position: ~51 m ahead (+y) of the robot.
  int found = -1;
  for (std::size_t i = 0; i < msg.data.size(); ++i) {
    if (msg.data[i] == 100) found = static_cast<int>(i);
  }
  ASSERT_GE(found, 0);
  const double gx = (found % 256 + 0.5) * 0.4;
  const double gy = (found / 256 + 0.5) * 0.4;
  const double yaw = 2.0 * std::atan2(msg.info.origin.orientation.z, msg.info.origin.orientation.w);
  const double wx = msg.info.origin.position.x + std::cos(yaw) * gx - std::sin(yaw) * gy;
  const double wy = msg.info.origin.position.y + std::sin(yaw) * gx + std::cos(yaw) * gy;
  // Row 0 is 51 m ahead (+y); column 128 is 0.2 m right of the centre, which is +x facing +y.
  EXPECT_NEAR(wx, 10.0 + 0.2, 1e-6);
  EXPECT_NEAR(wy, -3.0 + 51.0, 1e-6);
}

TEST(OccupancyConversion, VoxelsBecomeAReadableCloud) {
  const std::vector<std::array<float, 3>> voxels = {{1.0F, 2.0F, 3.0F}, {-1.0F, 0.5F, 0.1F}};
  const sensor_msgs::PointCloud2 msg = voxelsToPointCloud2(voxels, header("odom"));
  EXPECT_EQ(msg.header.frame_id, "odom");
  common::LidarScan scan;
  ASSERT_TRUE(fromPointCloud2(msg, CloudConversionConfig{}, &scan).ok);
  ASSERT_EQ(scan.points.size(), 2U);
  EXPECT_FLOAT_EQ(scan.points[1].x, -1.0F);
  EXPECT_FLOAT_EQ(scan.points[0].z, 3.0F);
}

TEST(OccupancyConversion, PosesAndTransforms) {
  geometry_msgs::Pose pose;
  pose.position.x = 1.0;
  pose.orientation.z = std::sin(0.35);
  pose.orientation.w = std::cos(0.35);
  mapping::RobotPose robot;
  ASSERT_TRUE(toRobotPose(pose, &robot));
  EXPECT_NEAR(robot.yaw, 0.7, 1e-12);
  pose.orientation.w = 5.0;  // not a rotation
  EXPECT_FALSE(toRobotPose(pose, &robot));
  pose.orientation.w = std::cos(0.35);
  pose.position.y = std::nan("");
  EXPECT_FALSE(toRobotPose(pose, &robot));

  geometry_msgs::Transform t;
  t.translation.x = 1.0;
  t.translation.z = 0.5;
  t.rotation.z = std::sin(M_PI / 4.0);  // 90 deg about z
  t.rotation.w = std::cos(M_PI / 4.0);
  std::vector<common::LidarPoint> points(1);
  points[0].x = 2.0F;
  transformPoints(t, &points);
  EXPECT_NEAR(points[0].x, 1.0, 1e-6);
  EXPECT_NEAR(points[0].y, 2.0, 1e-6);
  EXPECT_NEAR(points[0].z, 0.5, 1e-6);
}

TEST(OccupancyConversion, ExplorationMessage) {
  mapping::ExplorationStats stats;
  stats.explored_area = 10.0;
  stats.explorable_area = 40.0;
  stats.explored_ratio = 0.25;
  stats.entropy = 123.0;
  const ExplorationStatus msg = toExplorationMsg(stats, 7.0, 3.0, header("odom"));
  EXPECT_DOUBLE_EQ(msg.explored_ratio, 0.25);
  EXPECT_DOUBLE_EQ(msg.map_entropy, 123.0);
  EXPECT_DOUBLE_EQ(msg.trajectory_length, 7.0);
  EXPECT_DOUBLE_EQ(msg.elapsed, 3.0);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
