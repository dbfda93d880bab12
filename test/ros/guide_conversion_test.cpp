#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_active_slam/exploration/frontier_guide.hpp"
#include "lidar_active_slam/nn/model_card.hpp"
#include "lidar_active_slam/ros/guide_conversion.hpp"
#include "lidar_active_slam/ros/yaw_quaternion.hpp"

namespace lidar_active_slam::ros_conversions {
namespace {

nav_msgs::Odometry odometry(double x, double y, double yaw, const std::string& frame = "odom") {
  nav_msgs::Odometry msg;
  msg.header.frame_id = frame;
  msg.pose.pose.position.x = x;
  msg.pose.pose.position.y = y;
  msg.pose.pose.orientation = yawToQuaternion(yaw);
  return msg;
}

/// A straight path from (x0, 0) to (x1, 0) in 0.1 m steps.
nav_msgs::Path straightPath(double x0, double x1, const std::string& frame = "odom") {
  nav_msgs::Path msg;
  msg.header.frame_id = frame;
  for (double x = x0; x <= x1 + 1e-9; x += 0.1) {
    geometry_msgs::PoseStamped pose;
    pose.header = msg.header;
    pose.pose.position.x = x;
    pose.pose.orientation.w = 1.0;
    msg.poses.push_back(pose);
  }
  return msg;
}

policy::Frame freeMap(int size) {
  policy::Frame frame;
  frame.height = frame.width = size;
  frame.values.assign(static_cast<std::size_t>(size) * size, 0.0F);
  return frame;
}

TEST(GuideConversion, AGoodPathAndPoseAreConvertedAndDrawnAheadOfTheRobot) {
  GuideInput guide;
  ASSERT_EQ(guideFromMessages(straightPath(0.0, 10.0), odometry(0.0, 0.0, 0.0), &guide), "");
  ASSERT_EQ(guide.path.size(), 101U);
  EXPECT_DOUBLE_EQ(guide.path[20].x, 2.0);
  EXPECT_DOUBLE_EQ(guide.path[20].y, 0.0);
  EXPECT_NEAR(guide.pose.yaw, 0.0, 1e-12);

  // Heading +x: the path lies straight ahead, above the robot (left = 0 is the edge between
  // columns 127 and 128, so the blocks of columns 128-131 hold it).
  policy::Frame frame = freeMap(256);
  ASSERT_EQ(drawGuide(guide, 0.4, 64, &frame), "");
  const auto at = [&](int r, int c) { return frame.values[static_cast<std::size_t>(r) * 256 + c]; };
  // 10 m ahead at 0.4 m per cell: rows 128 - 25 = 103 up to the robot; blocks of 4 x 4 cells.
  EXPECT_EQ(at(110, 128), nn::kGuidePathValue);
  EXPECT_EQ(at(110, 131), nn::kGuidePathValue);  // the whole block
  EXPECT_EQ(at(101, 130), nn::kGuidePathValue);  // the goal's block
  EXPECT_EQ(at(110, 127), 0.0F);                 // the next block to the left stays free
  EXPECT_EQ(at(110, 132), 0.0F);                 // and the one to the right
  EXPECT_EQ(at(150, 128), 0.0F);                 // nothing behind the robot
  EXPECT_EQ(at(60, 128), 0.0F);                  // nothing beyond the goal

  // The same path with the robot turned to face +y: the path is on its right (high columns).
  GuideInput turned;
  ASSERT_EQ(guideFromMessages(straightPath(0.0, 10.0), odometry(0.0, 0.0, M_PI / 2.0), &turned),
            "");
  EXPECT_NEAR(turned.pose.yaw, M_PI / 2.0, 1e-12);
  policy::Frame side = freeMap(256);
  ASSERT_EQ(drawGuide(turned, 0.4, 64, &side), "");
  EXPECT_EQ(side.values[static_cast<std::size_t>(129) * 256 + 140], nn::kGuidePathValue);
  EXPECT_EQ(side.values[static_cast<std::size_t>(129) * 256 + 115], 0.0F);
  EXPECT_EQ(side.values[static_cast<std::size_t>(110) * 256 + 128], 0.0F);
}

TEST(GuideConversion, APathInAnotherFrameThanTheOdometryIsRefused) {
  GuideInput guide;
  const std::string why =
      guideFromMessages(straightPath(0.0, 5.0, "map"), odometry(0.0, 0.0, 0.0, "odom"), &guide);
  EXPECT_NE(why.find("'map'"), std::string::npos) << why;
  EXPECT_NE(why.find("'odom'"), std::string::npos) << why;
  EXPECT_TRUE(guide.path.empty());
  // A path without a frame is no exception.
  EXPECT_NE(guideFromMessages(straightPath(0.0, 5.0, ""), odometry(0.0, 0.0, 0.0), &guide), "");
}

TEST(GuideConversion, NonFiniteValuesAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  GuideInput guide;
  nav_msgs::Path path = straightPath(0.0, 5.0);
  path.poses[7].pose.position.y = nan;
  std::string why = guideFromMessages(path, odometry(0.0, 0.0, 0.0), &guide);
  EXPECT_NE(why.find("point 7 of 51 is not finite"), std::string::npos) << why;
  EXPECT_TRUE(guide.path.empty());
  std::vector<exploration::Point2> points;
  path.poses[7].pose.position.y = 0.0;
  path.poses[3].pose.position.x = inf;
  EXPECT_NE(pointsFromPath(path, &points), "");
  EXPECT_TRUE(points.empty());

  exploration::Pose2D pose;
  nav_msgs::Odometry odom = odometry(nan, 0.0, 0.0);
  EXPECT_EQ(poseFromOdometry(odom, &pose), "a non-finite position");
  odom = odometry(1.0, 2.0, 0.3);
  odom.pose.pose.orientation.z = inf;
  EXPECT_EQ(poseFromOdometry(odom, &pose), "a non-finite orientation");
  odom.pose.pose.orientation = geometry_msgs::Quaternion();
  odom.pose.pose.orientation.w = 0.0;
  EXPECT_EQ(poseFromOdometry(odom, &pose), "a zero orientation quaternion");
  EXPECT_NE(guideFromMessages(straightPath(0.0, 5.0), odom, &guide).find("odometry: "),
            std::string::npos);
}

TEST(GuideConversion, AnEmptyPathIsValidAndDrawsNothing) {
  GuideInput guide;
  nav_msgs::Path empty;
  empty.header.frame_id = "map";  // any frame: nothing is drawn
  ASSERT_EQ(guideFromMessages(empty, odometry(3.0, -1.0, 1.0), &guide), "");
  EXPECT_TRUE(guide.path.empty());
  EXPECT_DOUBLE_EQ(guide.pose.x, 3.0);
  policy::Frame frame = freeMap(256);
  ASSERT_EQ(drawGuide(guide, 0.4, 64, &frame), "");
  for (const float v : frame.values) ASSERT_EQ(v, 0.0F);
}

TEST(GuideConversion, AMapThatCannotBeAnInputIsLeftAsItIs) {
  GuideInput guide;
  ASSERT_EQ(guideFromMessages(straightPath(0.0, 5.0), odometry(0.0, 0.0, 0.0), &guide), "");
  policy::Frame frame = freeMap(256);
  frame.width = 128;
  EXPECT_NE(drawGuide(guide, 0.4, 64, &frame), "");
  frame = freeMap(100);  // not a whole multiple of 64
  EXPECT_NE(drawGuide(guide, 0.4, 64, &frame), "");
  frame = freeMap(256);
  frame.values.resize(10);
  EXPECT_NE(drawGuide(guide, 0.4, 64, &frame), "");
  frame = freeMap(256);
  for (int r = 0; r < 256; ++r) frame.values[static_cast<std::size_t>(r) * 256 + 129] = 1.0F;
  ASSERT_EQ(drawGuide(guide, 0.4, 64, &frame), "");
  // Occupied cells keep their value.
  EXPECT_EQ(frame.values[static_cast<std::size_t>(120) * 256 + 129], 1.0F);
  EXPECT_EQ(frame.values[static_cast<std::size_t>(120) * 256 + 130], nn::kGuidePathValue);
}

policy::Frame depthImage(float value = 12.0F) {
  policy::Frame frame;
  frame.height = 16;
  frame.width = 256;
  frame.values.assign(static_cast<std::size_t>(16) * 256, value);
  return frame;
}

std::vector<int> markedColumns(const policy::Frame& frame, float value) {
  std::vector<int> columns;
  for (int c = 0; c < frame.width; ++c) {
    if (frame.values[static_cast<std::size_t>(c)] == value) columns.push_back(c);
  }
  return columns;
}

TEST(GuideConversion, TheBearingMarksTheTopRowTowardsThePathAhead) {
  GuideInput guide;
  ASSERT_EQ(guideFromMessages(straightPath(0.0, 5.0), odometry(0.0, 0.0, 0.0), &guide), "");
  policy::Frame frame = depthImage();
  ASSERT_EQ(drawGuideBearing(guide, 0.0, 0.0, -80.0F, &frame), "");
  // Straight ahead: azimuth 0, eq. 1's column 128, and its two neighbours.
  EXPECT_EQ(markedColumns(frame, -80.0F), (std::vector<int>{127, 128, 129}));
  // The other rows stay as they were.
  for (std::size_t i = 256; i < frame.values.size(); ++i) ASSERT_EQ(frame.values[i], 12.0F) << i;

  // The path behind the robot: azimuth pi, columns 0 and its neighbours 1 and 255.
  ASSERT_EQ(guideFromMessages(straightPath(-5.0, 0.0), odometry(0.0, 0.0, 0.0), &guide), "");
  std::reverse(guide.path.begin(), guide.path.end());
  frame = depthImage();
  ASSERT_EQ(drawGuideBearing(guide, 0.0, 0.0, -80.0F, &frame), "");
  EXPECT_EQ(markedColumns(frame, -80.0F), (std::vector<int>{0, 1, 255}));
}

TEST(GuideConversion, TheBearingIsSeenFromTheLidarMountRotatedByTheYaw) {
  // The robot at (0, -1) heading +y (yaw pi/2); the LiDAR 1 m to its right in base_link
  // (offset y -1) sits at (1, -1) in the map frame; the path runs along x from the origin.
  GuideInput guide;
  ASSERT_EQ(guideFromMessages(straightPath(0.0, 5.0), odometry(0.0, -1.0, M_PI / 2), &guide), "");
  policy::Frame frame = depthImage();
  ASSERT_EQ(drawGuideBearing(guide, 0.0, -1.0, -80.0F, &frame), "");
  std::vector<float> expected(256, 12.0F);
  exploration::drawGuideBearing(guide.path, exploration::Pose2D{1.0, -1.0, M_PI / 2}, -80.0F, 256,
                                expected.data());
  EXPECT_EQ(std::vector<float>(frame.values.begin(), frame.values.begin() + 256), expected);
  // Not the robot's own position: that would see the path at another bearing.
  std::vector<float> from_robot(256, 12.0F);
  exploration::drawGuideBearing(guide.path, guide.pose, -80.0F, 256, from_robot.data());
  EXPECT_NE(expected, from_robot);
  EXPECT_FALSE(markedColumns(frame, -80.0F).empty());
}

TEST(GuideConversion, AnEmptyPathDrawsNoBearingAndABadImageIsLeftAsItIs) {
  GuideInput guide;
  ASSERT_EQ(guideFromMessages(straightPath(0.0, 5.0), odometry(0.0, 0.0, 0.0), &guide), "");
  policy::Frame frame = depthImage();
  frame.values.resize(100);
  EXPECT_NE(drawGuideBearing(guide, 0.0, 0.0, -80.0F, &frame), "");
  EXPECT_EQ(markedColumns(frame, -80.0F), std::vector<int>{});
  frame = depthImage();
  frame.height = 0;
  frame.values.clear();
  EXPECT_NE(drawGuideBearing(guide, 0.0, 0.0, -80.0F, &frame), "");
  guide.path.clear();
  frame = depthImage();
  EXPECT_EQ(drawGuideBearing(guide, 0.0, 0.0, -80.0F, &frame), "");
  EXPECT_EQ(frame.values, depthImage().values);
}

TEST(GuideConversion, AStaleOrMissingPlanOrPoseIsNamed) {
  GuideFreshness f;
  f.plan_topic = "/plan";
  f.pose_topic = "/odom";
  EXPECT_EQ(staleGuide(f), "no plan received yet on /plan");
  f.plan_age = 2.5;
  EXPECT_EQ(staleGuide(f), "the plan on /plan is 2.50 s old (max_guide_age 2.00 s)");
  f.plan_age = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(staleGuide(f), "");
  f.plan_age = 1.0;
  EXPECT_EQ(staleGuide(f), "no odometry received yet on /odom");
  f.pose_age = 0.6;
  EXPECT_EQ(staleGuide(f), "the odometry on /odom is 0.60 s old (max_guide_pose_age 0.50 s)");
  // max_input_age (0.15 s) would refuse this pose; max_guide_pose_age does not.
  f.pose_age = 0.2;
  EXPECT_EQ(staleGuide(f), "");
  f.plan_age = 0.0;
  f.pose_age = 0.0;
  EXPECT_EQ(staleGuide(f), "");
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
