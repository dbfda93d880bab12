// Runs sim_node and checks its clock, scan and IMU rates, driving and the reset service.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "lidar_active_slam/ResetEpisode.h"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

class SimNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    clock_sub_ = nh_.subscribe("/clock", 100, &SimNodeTest::onClock, this);
    cloud_sub_ = nh_.subscribe("/velodyne_points", 10, &SimNodeTest::onCloud, this);
    imu_sub_ = nh_.subscribe("/imu/data", 500, &SimNodeTest::onImu, this);
    odom_sub_ = nh_.subscribe("/ground_truth/odom", 100, &SimNodeTest::onOdom, this);
    collision_sub_ = nh_.subscribe("/sim/collision", 100, &SimNodeTest::onCollision, this);
    command_ = nh_.advertise<geometry_msgs::Twist>("/cmd_vel", 5);
    ASSERT_TRUE(
        waitFor([this] { return clouds_.size() >= 2 && command_.getNumSubscribers() > 0; }, 30.0))
        << "sim_node published no clouds";
  }

  template <typename Done>
  bool waitFor(Done done, double wall_seconds) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_seconds);
    while (ros::ok() && !done() && ros::WallTime::now() < deadline) {
      ros::spinOnce();
      ros::WallDuration(0.002).sleep();
    }
    return done();
  }

  void onClock(const rosgraph_msgs::Clock& msg) { clocks_.push_back(msg.clock.toSec()); }
  void onCloud(const sensor_msgs::PointCloud2& msg) { clouds_.push_back(msg); }
  void onImu(const sensor_msgs::Imu& msg) { imus_.push_back(msg); }
  void onOdom(const nav_msgs::Odometry& msg) { odoms_.push_back(msg); }
  void onCollision(const std_msgs::String& msg) { collisions_.push_back(msg.data); }

  void clear() {
    clocks_.clear();
    clouds_.clear();
    imus_.clear();
    odoms_.clear();
    collisions_.clear();
  }

  ros::NodeHandle nh_;
  ros::Subscriber clock_sub_, cloud_sub_, imu_sub_, odom_sub_, collision_sub_;
  ros::Publisher command_;
  std::vector<double> clocks_;
  std::vector<sensor_msgs::PointCloud2> clouds_;
  std::vector<sensor_msgs::Imu> imus_;
  std::vector<nav_msgs::Odometry> odoms_;
  std::vector<std::string> collisions_;
};

TEST_F(SimNodeTest, PublishesClockScansAt10HzAndImuAt200Hz) {
  clear();
  const ros::WallTime start = ros::WallTime::now();
  ASSERT_TRUE(waitFor([this] { return clouds_.size() >= 21; }, 30.0));
  const double wall = (ros::WallTime::now() - start).toSec();
  ASSERT_GE(clocks_.size(), 2U);
  for (std::size_t i = 1; i < clocks_.size(); ++i) ASSERT_GT(clocks_[i], clocks_[i - 1]);
  const double sim = clocks_.back() - clocks_.front();
  // Real-time factor 1 (generous: two shared cores).
  EXPECT_GT(sim / wall, 0.5);
  EXPECT_LT(sim / wall, 1.5);
  // 10 Hz in sim time: consecutive scan stamps 0.1 s apart.
  for (std::size_t i = 1; i < clouds_.size(); ++i) {
    EXPECT_NEAR((clouds_[i].header.stamp - clouds_[i - 1].header.stamp).toSec(), 0.1, 1e-6);
  }
  // 200 Hz IMU between the first and the last scan. A scan and the IMU messages of the same few
  // milliseconds reach the test in either order (a cloud takes longer to publish and deliver:
  // under the sanitizers 3 of 400 in the window were missing), so the window is also kept within
  // the IMU messages received: from the period of the first to the last.
  ASSERT_FALSE(imus_.empty());
  const double first =
      std::max(clouds_.front().header.stamp.toSec(), imus_.front().header.stamp.toSec() - 0.005);
  const double last =
      std::min(clouds_.back().header.stamp.toSec(), imus_.back().header.stamp.toSec());
  ASSERT_GT(last - first, 1.0);
  std::size_t in_window = 0;
  for (const sensor_msgs::Imu& imu : imus_) {
    in_window += imu.header.stamp.toSec() > first && imu.header.stamp.toSec() <= last;
  }
  EXPECT_NEAR(static_cast<double>(in_window), 200.0 * (last - first), 2.0);
  for (std::size_t i = 1; i < imus_.size(); ++i) {
    EXPECT_NEAR((imus_[i].header.stamp - imus_[i - 1].header.stamp).toSec(), 0.005, 1e-6);
  }
  // A resting robot's IMU measures gravity; its frame is imu_link.
  EXPECT_EQ(imus_.back().header.frame_id, "imu_link");
  EXPECT_NEAR(imus_.back().linear_acceleration.z, 9.81, 0.3);
}

TEST_F(SimNodeTest, CloudsCarryTheVelodyneLayout) {
  const sensor_msgs::PointCloud2& msg = clouds_.back();
  EXPECT_EQ(msg.header.frame_id, "velodyne");
  common::LidarScan scan;
  const ros_conversions::CloudConversionResult result =
      ros_conversions::fromPointCloud2(msg, ros_conversions::CloudConversionConfig{}, &scan);
  ASSERT_TRUE(result.ok) << result.error;
  EXPECT_EQ(result.time_source, ros_conversions::TimeSource::kRelativeSeconds);
  EXPECT_TRUE(scan.has_ring);
  EXPECT_GT(scan.points.size(), 15000U);
  for (const common::LidarPoint& p : scan.points) {
    ASSERT_LT(p.ring, 16);
    ASSERT_GE(p.time, 0.0F);
    ASSERT_LT(p.time, 0.1F);
  }
}

TEST_F(SimNodeTest, IgnoresNonFiniteCommands) {
  geometry_msgs::Twist bad;
  bad.linear.x = std::numeric_limits<double>::quiet_NaN();
  bad.angular.z = std::numeric_limits<double>::infinity();
  clear();
  ASSERT_TRUE(waitFor(
      [&] {
        command_.publish(bad);
        return odoms_.size() >= 20;
      },
      10.0));
  for (const nav_msgs::Odometry& odom : odoms_) {
    ASSERT_TRUE(std::isfinite(odom.pose.pose.position.x));
    ASSERT_TRUE(std::isfinite(odom.twist.twist.linear.x));
    EXPECT_DOUBLE_EQ(odom.twist.twist.linear.x, 0.0) << "a NaN speed is no speed";
  }
  EXPECT_TRUE(waitFor([this] { return clouds_.size() >= 2; }, 10.0)) << "the node stalled";
}

TEST_F(SimNodeTest, DrivesOnCmdVelAndResetsTheEpisode) {
  ASSERT_TRUE(waitFor([this] { return !odoms_.empty(); }, 10.0));
  const nav_msgs::Odometry start = odoms_.back();
  geometry_msgs::Twist turn;
  turn.angular.z = 0.5;
  clear();
  ASSERT_TRUE(waitFor(
      [&] {
        command_.publish(turn);
        return !odoms_.empty() && std::fabs(odoms_.back().twist.twist.angular.z - 0.5) < 1e-6;
      },
      20.0))
      << "the robot did not follow /cmd_vel";
  ResetEpisode reset;
  reset.request.use_world_start = true;
  reset.request.seed = 3;
  ASSERT_TRUE(ros::service::waitForService("/sim_node/reset", ros::Duration(10.0)));
  std::vector<std_msgs::Header> announcements;
  ros::Subscriber announced = nh_.subscribe<std_msgs::Header>(
      "/sim/episode_reset", 5,
      [&announcements](const std_msgs::Header::ConstPtr& msg) { announcements.push_back(*msg); });
  ASSERT_TRUE(waitFor([&announced] { return announced.getNumPublishers() > 0; }, 10.0));
  const double before = clocks_.back();
  ASSERT_TRUE(ros::service::call("/sim_node/reset", reset));
  EXPECT_TRUE(reset.response.success) << reset.response.message;
  EXPECT_GT(reset.response.obstacles, 10U);
  // The reset is announced: the new episode's number and the sim time it starts at.
  ASSERT_TRUE(waitFor([&announcements] { return !announcements.empty(); }, 10.0));
  EXPECT_EQ(announcements.back().frame_id, "world");
  EXPECT_GE(announcements.back().seq, 1U);
  EXPECT_GE(announcements.back().stamp.toSec(), before);
  clear();
  ASSERT_TRUE(waitFor([this] { return odoms_.size() >= 3; }, 10.0));
  EXPECT_NEAR(odoms_.back().pose.pose.position.x, start.pose.pose.position.x, 1e-9);
  EXPECT_NEAR(odoms_.back().pose.pose.orientation.z, start.pose.pose.orientation.z, 1e-9);
  EXPECT_GT(clocks_.front(), before) << "the clock never runs backwards across a reset";
  // A bad world is refused, with the reason, and the episode goes on.
  ResetEpisode bad;
  bad.request.world_type = "sdf";
  bad.request.world_file = "/nonexistent.world";
  ASSERT_TRUE(ros::service::call("/sim_node/reset", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("nonexistent"), std::string::npos);
  clear();
  EXPECT_TRUE(waitFor([this] { return clouds_.size() >= 2; }, 10.0));
}

TEST_F(SimNodeTest, BroadcastsTheGroundTruthTransformAtTheOdometryStamps) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);  // its own spinner thread
  geometry_msgs::Twist drive;
  drive.linear.x = 0.4;
  drive.angular.z = 0.6;
  clear();
  ASSERT_TRUE(waitFor(
      [&] {
        command_.publish(drive);
        return odoms_.size() >= 40;  // 0.8 s of driving
      },
      20.0));
  const std::vector<nav_msgs::Odometry> odoms = odoms_;
  ASSERT_GT(std::fabs(odoms.back().pose.pose.orientation.z - odoms.front().pose.pose.orientation.z),
            1e-3)
      << "the robot should have turned";
  std::size_t matched = 0;
  for (std::size_t i = odoms.size() / 2; i < odoms.size(); ++i) {
    const nav_msgs::Odometry& odom = odoms[i];
    ASSERT_TRUE(
        waitFor([&] { return buffer.canTransform("world", "base_link", odom.header.stamp); }, 5.0))
        << "no world -> base_link at " << odom.header.stamp;
    const geometry_msgs::TransformStamped tf =
        buffer.lookupTransform("world", "base_link", odom.header.stamp);
    // The transform is the odometry message's pose, at the same sim-time stamp (no interpolation).
    EXPECT_EQ(tf.header.stamp, odom.header.stamp);
    EXPECT_NEAR(tf.transform.translation.x, odom.pose.pose.position.x, 1e-9);
    EXPECT_NEAR(tf.transform.translation.y, odom.pose.pose.position.y, 1e-9);
    EXPECT_NEAR(tf.transform.rotation.z, odom.pose.pose.orientation.z, 1e-9);
    EXPECT_NEAR(tf.transform.rotation.w, odom.pose.pose.orientation.w, 1e-9);
    ++matched;
  }
  EXPECT_GE(matched, 20U) << "a transform at every odometry stamp: the odometry rate";
}

TEST_F(SimNodeTest, DrivingIntoTheOuterWallReportsACollisionAndStops) {
  ASSERT_TRUE(ros::service::waitForService("/sim_node/reset", ros::Duration(10.0)));
  // Somewhere free, facing the east wall (x = 10 m) of the 20 x 20 m world centred on 0.
  bool started = false;
  for (double y = -8.0; y <= 8.0 && !started; y += 1.0) {
    ResetEpisode reset;
    reset.request.x = 8.5;
    reset.request.y = y;
    reset.request.seed = 5;
    ASSERT_TRUE(ros::service::call("/sim_node/reset", reset));
    started = reset.response.success;
  }
  ASSERT_TRUE(started) << "no free start facing the east wall";
  geometry_msgs::Twist ahead;
  ahead.linear.x = 1.0;
  clear();
  ASSERT_TRUE(waitFor(
      [&] {
        command_.publish(ahead);
        return !collisions_.empty();
      },
      20.0))
      << "driving 1 m/s at a wall 1.2 m ahead never collided";
  EXPECT_FALSE(collisions_.front().empty()) << "the collision names what was hit";
  // Still pushing into the wall: each blocked step stops the robot again and is reported, so it
  // only creeps (up to 5 mm at the acceleration limit) and never regains the commanded speed.
  clear();
  ASSERT_TRUE(waitFor(
      [&] {
        command_.publish(ahead);
        return odoms_.size() >= 5;
      },
      10.0));
  EXPECT_FALSE(collisions_.empty());
  for (const nav_msgs::Odometry& odom : odoms_) {
    EXPECT_LT(odom.pose.pose.position.x, 10.0 - 0.3) << "the body never passes into the wall";
    EXPECT_LT(odom.twist.twist.linear.x, 0.5) << "a collision stops the robot";
  }
}

TEST_F(SimNodeTest, RefusesBadResetsAndKeepsTheEpisodeAndItsClock) {
  ASSERT_TRUE(ros::service::waitForService("/sim_node/reset", ros::Duration(10.0)));
  ASSERT_TRUE(waitFor([this] { return clouds_.size() >= 12; }, 20.0));  // > 1 s into the episode
  std::vector<ResetEpisode> bad(4);
  bad[0].request.x = std::numeric_limits<double>::quiet_NaN();  // use_world_start is false
  bad[1].request.x = 10.0;  // on the outer east wall of the 20 x 20 m world centred on 0
  bad[2].request.world_file = "/tmp/some.world";  // a file without its type
  bad[3].request.world_type = "gazebo";
  const std::vector<std::string> reasons = {"finite", "outer_east", "world_type", "gazebo"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    ASSERT_TRUE(waitFor([this] { return !odoms_.empty() && !clocks_.empty(); }, 10.0));
    const double clock_before = clocks_.back();
    const nav_msgs::Odometry odom_before = odoms_.back();
    ASSERT_TRUE(ros::service::call("/sim_node/reset", bad[i]));
    EXPECT_FALSE(bad[i].response.success) << "request " << i;
    EXPECT_NE(bad[i].response.message.find(reasons[i]), std::string::npos)
        << "request " << i << ": " << bad[i].response.message;
    clear();
    ASSERT_TRUE(waitFor([this] { return odoms_.size() >= 2; }, 10.0));
    // The clock goes on from where it was (a refused reset adds no episode time) and the robot
    // stays where it was.
    EXPECT_GT(clocks_.front(), clock_before);
    EXPECT_LT(clocks_.front(), clock_before + 0.5) << "request " << i;
    EXPECT_NEAR(odoms_.front().pose.pose.position.x, odom_before.pose.pose.position.x, 0.05);
    EXPECT_NEAR(odoms_.front().pose.pose.position.y, odom_before.pose.pose.position.y, 0.05);
  }
  clear();
  EXPECT_TRUE(waitFor([this] { return clouds_.size() >= 2; }, 10.0)) << "the node stalled";
}

TEST_F(SimNodeTest, ResetsIntoAnotherWorldAtTheRequestedPoseAndBack) {
  ASSERT_TRUE(ros::service::waitForService("/sim_node/reset", ros::Duration(10.0)));
  // A 4 x 4 m map_server room: a one-pixel black border (occupied) around white (free) pixels.
  const std::string stem = "/tmp/sim_node_rostest_room_" + std::to_string(::getpid());
  {
    std::ofstream image(stem + ".pgm", std::ios::binary);
    image << "P5\n40 40\n255\n";
    for (int row = 0; row < 40; ++row) {
      for (int col = 0; col < 40; ++col) {
        const bool border = row == 0 || row == 39 || col == 0 || col == 39;
        image.put(static_cast<char>(border ? 0 : 254));
      }
    }
    std::ofstream(stem + ".yaml") << "image: " << stem << ".pgm\nresolution: 0.1\n"
                                  << "origin: [-2.0, -2.0, 0.0]\nnegate: 0\n"
                                  << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  }
  ResetEpisode room;
  room.request.world_type = "map";
  room.request.world_file = stem + ".yaml";
  room.request.x = 0.5;
  room.request.y = -0.3;
  room.request.yaw = 1.0;
  room.request.seed = 11;
  ASSERT_TRUE(ros::service::call("/sim_node/reset", room));
  ASSERT_TRUE(room.response.success) << room.response.message;
  // Four merged walls and the ground.
  EXPECT_EQ(room.response.obstacles, 5U);
  clear();
  ASSERT_TRUE(waitFor([this] { return odoms_.size() >= 3 && clouds_.size() >= 2; }, 10.0));
  EXPECT_NEAR(odoms_.back().pose.pose.position.x, 0.5, 1e-9);
  EXPECT_NEAR(odoms_.back().pose.pose.position.y, -0.3, 1e-9);
  EXPECT_NEAR(odoms_.back().pose.pose.orientation.z, std::sin(0.5), 1e-9);
  // Inside a closed 4 m room every return is within its diagonal of the sensor.
  common::LidarScan scan;
  ASSERT_TRUE(ros_conversions::fromPointCloud2(clouds_.back(),
                                               ros_conversions::CloudConversionConfig{}, &scan)
                  .ok);
  ASSERT_GT(scan.points.size(), 1000U);
  for (const common::LidarPoint& p : scan.points) {
    ASSERT_LT(std::sqrt(p.x * p.x + p.y * p.y), 4.0 * std::sqrt(2.0));
  }
  // Back to the configured procedural world and its start.
  ResetEpisode back;
  back.request.world_type = "procedural";
  back.request.use_world_start = true;
  back.request.seed = 1;
  ASSERT_TRUE(ros::service::call("/sim_node/reset", back));
  EXPECT_TRUE(back.response.success) << back.response.message;
  EXPECT_GT(back.response.obstacles, 10U);
  std::remove((stem + ".pgm").c_str());
  std::remove((stem + ".yaml").c_str());
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
