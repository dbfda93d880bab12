// Scout-mini kinematics against the commanded motion.
#include <gtest/gtest.h>

#include <cmath>

#include "lidar_active_slam/sim/scout_mini_drive.hpp"

namespace lidar_active_slam::sim {
namespace {

constexpr double kDt = 0.005;

/// Drives `seconds` with the command re-sent every step; returns the drive.
void drive(ScoutMiniDrive* robot, const Twist2& command, double seconds, double* now) {
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < steps; ++i) {
    robot->setCommand(command, *now);
    robot->plan(*now, kDt);
    robot->advance();
    *now += kDt;
  }
}

TEST(ScoutMiniDrive, StraightLineFollowsTheCommandAfterTheAccelerationRamp) {
  DriveConfig config;
  ScoutMiniDrive robot(config);
  robot.reset(Pose2{1.0, 2.0, 0.5});
  double now = 0.0;
  drive(&robot, Twist2{1.0, 0.0}, 3.0, &now);
  // Ramp at 2 m/s^2 for 0.5 s covers 0.25 m, then 2.5 s at 1 m/s.
  const double distance = 0.25 + 2.5;
  EXPECT_NEAR(robot.twist().linear, 1.0, 1e-12);
  EXPECT_NEAR(robot.pose().x, 1.0 + distance * std::cos(0.5), 1e-9);
  EXPECT_NEAR(robot.pose().y, 2.0 + distance * std::sin(0.5), 1e-9);
  EXPECT_NEAR(robot.pose().yaw, 0.5, 1e-12);
}

TEST(ScoutMiniDrive, ConstantTurnTracesACircleOfRadiusVOverW) {
  ScoutMiniDrive robot{DriveConfig{}};
  robot.reset(Pose2{});
  double now = 0.0;
  drive(&robot, Twist2{0.8, 0.4}, 1.0, &now);  // reach the steady state
  const Pose2 a = robot.pose();
  drive(&robot, Twist2{0.8, 0.4}, 2.0, &now);
  const Pose2 b = robot.pose();
  EXPECT_NEAR(std::remainder(b.yaw - a.yaw, 2 * M_PI), 0.8, 1e-9);
  // The centre of the circle is at radius 2 m to the left of both poses.
  const double radius = 0.8 / 0.4;
  const double cx = a.x - radius * std::sin(a.yaw);
  const double cy = a.y + radius * std::cos(a.yaw);
  EXPECT_NEAR(std::hypot(b.x - cx, b.y - cy), radius, 1e-9);
}

TEST(ScoutMiniDrive, AccelerationIsBounded) {
  DriveConfig config;
  ScoutMiniDrive robot(config);
  robot.reset(Pose2{});
  double now = 0.0;
  double previous = 0.0;
  for (int i = 0; i < 100; ++i) {
    drive(&robot, Twist2{1.5, 2.0}, kDt, &now);
    EXPECT_LE(robot.twist().linear - previous, config.max_linear_acceleration * kDt + 1e-12);
    previous = robot.twist().linear;
  }
  EXPECT_NEAR(robot.twist().angular, 2.0, 1e-9);
}

TEST(ScoutMiniDrive, TrackSaturationScalesTheCommand) {
  DriveConfig config;
  config.max_wheel_speed = 2.5;
  ScoutMiniDrive robot(config);
  const Twist2 feasible = robot.feasible(Twist2{2.0, 2.5});
  // Tracks need 2 +- 2.5 * 1.5 * 0.49 / 2 = 2 +- 0.919: the faster one exceeds 2.5 m/s.
  const double peak = 2.0 + 0.5 * 2.5 * config.skid_factor * config.track_width;
  EXPECT_NEAR(feasible.linear, 2.0 * config.max_wheel_speed / peak, 1e-12);
  EXPECT_NEAR(feasible.angular / feasible.linear, 2.5 / 2.0, 1e-12);  // the curvature is kept
  EXPECT_DOUBLE_EQ(robot.feasible(Twist2{9.0, 0.0}).linear, config.max_linear_speed);
  EXPECT_DOUBLE_EQ(robot.feasible(Twist2{NAN, 0.3}).linear, 0.0);
}

TEST(ScoutMiniDrive, CommandTimeoutStopsTheRobot) {
  DriveConfig config;
  ScoutMiniDrive robot(config);
  robot.reset(Pose2{});
  double now = 0.0;
  drive(&robot, Twist2{1.0, 0.0}, 1.0, &now);
  // No more commands: it keeps going until the timeout, then brakes at the limit.
  for (int i = 0; i < 400; ++i) {
    robot.plan(now, kDt);
    robot.advance();
    now += kDt;
    if (now < 1.0 + config.command_timeout - kDt) {
      EXPECT_NEAR(robot.twist().linear, 1.0, 1e-12);
    }
  }
  EXPECT_DOUBLE_EQ(robot.twist().linear, 0.0);
}

TEST(ScoutMiniDrive, PoseAfterInterpolatesInsideTheStep) {
  ScoutMiniDrive robot{DriveConfig{}};
  robot.reset(Pose2{});
  double now = 0.0;
  drive(&robot, Twist2{1.0, 1.0}, 1.0, &now);
  robot.setCommand(Twist2{1.0, 1.0}, now);
  robot.plan(now, kDt);
  const Pose2 half = robot.poseAfter(0.5 * kDt);
  const Pose2 full = robot.poseAfter(kDt);
  robot.advance();
  EXPECT_DOUBLE_EQ(full.x, robot.pose().x);
  EXPECT_NEAR(half.yaw, robot.pose().yaw - 0.5 * kDt, 1e-12);
}

}  // namespace
}  // namespace lidar_active_slam::sim
