// The one yaw <-> quaternion conversion: round trips, and yawOf ignores roll and pitch.
#include "lidar_active_slam/ros/yaw_quaternion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace lidar_active_slam::ros_conversions {
namespace {

TEST(YawQuaternion, RoundTripsAndIsUnit) {
  for (double yaw = -3.1; yaw <= 3.1; yaw += 0.37) {
    const geometry_msgs::Quaternion q = yawToQuaternion(yaw);
    EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-12);
    EXPECT_NEAR(yawOf(q), yaw, 1e-12);
  }
  // 90 deg: (0, 0, sin 45, cos 45).
  EXPECT_NEAR(yawToQuaternion(M_PI / 2.0).z, std::sqrt(0.5), 1e-12);
}

TEST(YawQuaternion, YawOfATiltedPoseIsItsHeading) {
  // yaw 0.8, then a 0.2 rad roll about the body x axis: q = q_yaw * q_roll.
  const double cy = std::cos(0.4), sy = std::sin(0.4), cr = std::cos(0.1), sr = std::sin(0.1);
  geometry_msgs::Quaternion q;
  q.w = cy * cr;
  q.x = cy * sr;
  q.y = sy * sr;
  q.z = sy * cr;
  EXPECT_NEAR(yawOf(q), 0.8, 1e-12);
}

}  // namespace
}  // namespace lidar_active_slam::ros_conversions
