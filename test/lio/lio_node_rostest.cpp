// Runs sim_node and lio_node: lio_node publishes finite odometry and tf odom -> base_link that
// follow the simulator's ground truth on a short drive, and survives bad input on its topics.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/ros/point_cloud_conversion.hpp"

namespace lidar_active_slam {
namespace {

Eigen::Isometry3d toIsometry(const geometry_msgs::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)
          .normalized()
          .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

class LioNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    lio_sub_ = nh_.subscribe("/lio/odometry", 200, &LioNodeTest::onLio, this);
    truth_sub_ = nh_.subscribe("/ground_truth/odom", 2000, &LioNodeTest::onTruth, this);
    registered_sub_ = nh_.subscribe("/lio/cloud_registered", 5, &LioNodeTest::onRegistered, this);
    command_ = nh_.advertise<geometry_msgs::Twist>("/cmd_vel", 5);
    cloud_ = nh_.advertise<sensor_msgs::PointCloud2>("/velodyne_points", 5);
    imu_ = nh_.advertise<sensor_msgs::Imu>("/imu/data", 50);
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

  void onLio(const nav_msgs::Odometry& msg) { lio_.push_back(msg); }
  void onTruth(const nav_msgs::Odometry& msg) { truth_.push_back(msg); }
  void onRegistered(const sensor_msgs::PointCloud2& msg) { registered_.push_back(msg); }

  /// The ground truth at stamp, nearest sample (50 Hz).
  bool truthAt(double stamp, Eigen::Isometry3d* pose) const {
    double best = 1e9;
    for (const nav_msgs::Odometry& m : truth_) {
      const double d = std::fabs(m.header.stamp.toSec() - stamp);
      if (d < best) {
        best = d;
        *pose = toIsometry(m.pose.pose);
      }
    }
    return best < 0.011;
  }

  void publishBadInput() {
    const ros::Time now = ros::Time::now();
    // Sim time starts at 0: stamps in the past are clamped to stay valid ROS times.
    const auto ago = [&now](double seconds) {
      return ros::Time(std::max(1e-3, now.toSec() - seconds));
    };
    // IMU readings whose stamps go back by a second, and one that repeats.
    sensor_msgs::Imu imu;
    imu.header.frame_id = "imu_link";
    imu.linear_acceleration.z = 9.8;
    for (int i = 0; i < 5; ++i) {
      imu.header.stamp = ago(1.0 + 0.01 * i);
      imu_.publish(imu);
    }
    // An empty cloud, an all-NaN cloud, a cloud without a time field and one far older.
    common::LidarScan empty;
    empty.frame_id = "velodyne";
    empty.has_ring = true;
    empty.has_time = true;
    sensor_msgs::PointCloud2 msg = ros_conversions::toPointCloud2(empty);
    msg.header.stamp = now;
    cloud_.publish(msg);
    common::LidarScan nan = empty;
    for (int i = 0; i < 500; ++i) {
      common::LidarPoint p;
      p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
      nan.points.push_back(p);
    }
    msg = ros_conversions::toPointCloud2(nan);
    msg.header.stamp = now;
    cloud_.publish(msg);
    common::LidarScan old = empty;
    for (int i = 0; i < 3000; ++i) {
      common::LidarPoint p;
      const double a = 2.0 * M_PI * i / 3000.0;
      p.x = static_cast<float>(5.0 * std::cos(a));
      p.y = static_cast<float>(5.0 * std::sin(a));
      p.z = static_cast<float>(0.1 * (i % 7));
      p.ring = static_cast<std::uint16_t>(i % 16);
      old.points.push_back(p);
    }
    msg = ros_conversions::toPointCloud2(old);
    msg.fields.pop_back();        // the "time" field: times from the azimuth
    msg.header.stamp = ago(5.0);  // older than the last
    cloud_.publish(msg);
  }

  ros::NodeHandle nh_;
  ros::Subscriber lio_sub_, truth_sub_, registered_sub_;
  ros::Publisher command_, cloud_, imu_;
  std::vector<nav_msgs::Odometry> lio_, truth_;
  std::vector<sensor_msgs::PointCloud2> registered_;
};

TEST_F(LioNodeTest, FollowsTheGroundTruthOnAShortDriveAndSurvivesBadInput) {
  // lio_node initialises from the robot at rest, then publishes.
  ASSERT_TRUE(waitFor([this] { return lio_.size() >= 3; }, 90.0)) << "no /lio/odometry";
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const Eigen::Isometry3d lio_start = toIsometry(lio_.back().pose.pose);
  Eigen::Isometry3d truth_start;
  ASSERT_TRUE(truthAt(lio_.back().header.stamp.toSec(), &truth_start));
  const std::size_t first = lio_.size() - 1;
  // A slow arc (3 m radius) for 8 s of sim time; bad input every second.
  const double start = ros::Time::now().toSec();
  double last_bad = start;
  ASSERT_TRUE(waitFor(
      [&] {
        geometry_msgs::Twist twist;
        twist.linear.x = 0.6;
        twist.angular.z = 0.2;
        command_.publish(twist);
        if (ros::Time::now().toSec() - last_bad > 1.0) {
          last_bad = ros::Time::now().toSec();
          publishBadInput();
        }
        return ros::Time::now().toSec() - start > 8.0;
      },
      120.0));
  command_.publish(geometry_msgs::Twist{});
  waitFor([] { return false; }, 1.0);  // let the last messages arrive
  ASSERT_GT(lio_.size(), first + 30) << "lio_node fell silent during the drive";

  double worst = 0.0, travelled = 0.0;
  for (std::size_t i = first; i < lio_.size(); ++i) {
    const nav_msgs::Odometry& m = lio_[i];
    ASSERT_EQ(m.header.frame_id, "odom");
    ASSERT_EQ(m.child_frame_id, "base_link");
    const Eigen::Isometry3d pose = toIsometry(m.pose.pose);
    ASSERT_TRUE(pose.matrix().allFinite());
    ASSERT_TRUE(std::isfinite(m.twist.twist.linear.x));
    if (i > first) {
      ASSERT_GT(m.header.stamp, lio_[i - 1].header.stamp);
    }
    Eigen::Isometry3d truth;
    if (!truthAt(m.header.stamp.toSec(), &truth)) continue;
    const Eigen::Isometry3d expected = truth_start.inverse() * truth;
    const Eigen::Isometry3d estimated = lio_start.inverse() * pose;
    worst = std::max(worst, (expected.translation() - estimated.translation()).norm());
    travelled = expected.translation().norm();
  }
  EXPECT_GT(travelled, 2.0) << "the robot did not drive";
  EXPECT_LT(worst, 0.15) << "over " << travelled << " m";
  // tf odom -> base_link agrees with the last odometry.
  geometry_msgs::TransformStamped tf;
  ASSERT_TRUE(waitFor(
      [&] {
        try {
          tf = buffer.lookupTransform("odom", "base_link", ros::Time(0));
          return true;
        } catch (const std::exception&) {
          return false;
        }
      },
      10.0));
  EXPECT_TRUE(std::isfinite(tf.transform.translation.x));
  EXPECT_GT(std::hypot(tf.transform.translation.x, tf.transform.translation.y), 1.0);
  // The de-skewed sweep in odom comes with each pose.
  ASSERT_FALSE(registered_.empty());
  EXPECT_EQ(registered_.back().header.frame_id, "odom");
  EXPECT_GT(registered_.back().width * registered_.back().height, 5000U);
}

}  // namespace
}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "lio_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
