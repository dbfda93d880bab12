#include "lidar_active_slam/exploration/path_follower.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

std::vector<Point2> straightPath() { return {{0.0, 0.0}, {10.0, 0.0}}; }

TEST(PathFollower, DrivesAlongAClearPathWithinThePolicyLimits) {
  PathFollower f{FollowerConfig{}};
  f.setPath(straightPath());
  Obstacles none;
  FollowCommand c;
  for (int i = 0; i < 10; ++i) c = f.follow(Pose2D{0.0, 0.0, 0.0}, none);
  EXPECT_EQ(c.status, FollowStatus::kFollowing);
  EXPECT_GT(c.linear, 1.0);
  EXPECT_LE(c.linear, 1.8);
  EXPECT_NEAR(c.angular, 0.0, 1e-9);
  // Beside the path and turned too steeply towards it: it steers left, never faster than pi/3.
  c = f.follow(Pose2D{1.0, 0.8, -1.2}, none);
  EXPECT_GT(c.angular, 0.0);
  EXPECT_LE(std::fabs(c.angular), 1.0471975512 + 1e-9);
}

TEST(PathFollower, TurnsOnTheSpotForALargeHeadingError) {
  PathFollower f{FollowerConfig{}};
  f.setPath(straightPath());
  const FollowCommand c = f.follow(Pose2D{0.0, 0.0, 3.0}, Obstacles{});
  EXPECT_EQ(c.status, FollowStatus::kFollowing);
  EXPECT_EQ(c.linear, 0.0);
  EXPECT_NEAR(std::fabs(c.angular), 1.0471975512, 1e-9);
}

TEST(PathFollower, StopsAtTheEndOfThePath) {
  PathFollower f{FollowerConfig{}};
  f.setPath(straightPath());
  const FollowCommand c = f.follow(Pose2D{9.8, 0.05, 0.0}, Obstacles{});
  EXPECT_EQ(c.status, FollowStatus::kArrived);
  EXPECT_EQ(c.linear, 0.0);
  EXPECT_EQ(c.angular, 0.0);
  PathFollower empty{FollowerConfig{}};
  EXPECT_EQ(empty.follow(Pose2D{}, Obstacles{}).status, FollowStatus::kNoPath);
}

TEST(PathFollower, AnObstacleOnThePathInTheLatestScanStopsTheRobot) {
  PathFollower f{FollowerConfig{}};
  f.setPath(straightPath());
  Obstacles scan;
  scan.scan = {{2.0, 0.1}};  // a person stepping onto the path 2 m ahead
  scan.unmapped = scan.scan;
  const FollowCommand c = f.follow(Pose2D{0.0, 0.0, 0.0}, scan);
  EXPECT_EQ(c.status, FollowStatus::kBlocked);
  EXPECT_EQ(c.linear, 0.0);
  EXPECT_EQ(c.angular, 0.0);
  // A point beside the path (0.9 m off) does not block it, but slows the robot down.
  scan.scan = {{1.0, 0.9}};
  scan.unmapped = scan.scan;
  const FollowCommand beside = f.follow(Pose2D{0.0, 0.0, 0.0}, scan);
  EXPECT_EQ(beside.status, FollowStatus::kFollowing);
  const FollowCommand clear = f.follow(Pose2D{0.0, 0.0, 0.0}, Obstacles{});
  EXPECT_LT(beside.linear, clear.linear);
  EXPECT_GT(beside.linear, 0.0);
}

TEST(PathFollower, SlowsAndStopsBeforeAnObstacleOnlyTheMapShows) {
  // A low box on the path that the scan no longer sees (below the lowest beam): the swept check
  // against the map's cells brings the robot to a stop in front of it, from full speed.
  FollowerConfig config;
  PathFollower f{config};
  f.setPath(straightPath());
  const Point2 box{3.0, 0.0};
  double x = 0.0;
  double speed = 0.0;
  double min_gap = 1e9;
  for (int i = 0; i < 100; ++i) {
    Obstacles o;
    o.map_cells = {{box.x - x, box.y}};
    const FollowCommand c = f.follow(Pose2D{x, 0.0, 0.0}, o);
    // The drive's acceleration limit (2 m/s^2) between command and motion.
    speed += std::clamp(c.linear - speed, -0.2, 0.2);
    x += speed * 0.1;
    min_gap = std::min(min_gap, box.x - x - 0.306 - 0.1);
    if (i == 0) {
      EXPECT_GT(c.linear, 0.5);  // braking distance counted from the start
    }
  }
  EXPECT_GT(min_gap, 0.0);            // never touched the box
  EXPECT_LT(min_gap, 0.5);            // but got near it
  EXPECT_LT(std::fabs(speed), 0.25);  // and does not push on (it may back off a little)
  Obstacles near;
  near.map_cells = {{0.306 + 0.15, 0.0}};
  EXPECT_FALSE(f.safe(0.5, 0.0, near));
  EXPECT_TRUE(f.safe(-0.2, 0.0, near));
}

TEST(PathFollower, SweptCheckCatchesTheCornersOfATurn) {
  PathFollower f{FollowerConfig{}};
  // A wall 0.05 m beside the body: turning on the spot swings a corner into it, backing away
  // along the wall does not bring it nearer.
  Obstacles wall;
  for (double x = -1.0; x <= 1.0; x += 0.05) wall.scan.push_back({x, 0.29 + 0.05});
  EXPECT_FALSE(f.safe(0.0, 1.0, wall));
  EXPECT_TRUE(f.safe(0.5, 0.0, wall));
  EXPECT_NEAR(f.clearance(wall), 0.05, 1e-9);
  Obstacles far;
  far.scan = {{5.0, 5.0}};
  EXPECT_TRUE(f.safe(1.8, 1.0, far));
}

TEST(PathFollower, KeepsFurtherFromWhatMayBeAPersonWalking) {
  PathFollower f{FollowerConfig{}};
  Obstacles wall;
  wall.scan = {{1.0, 0.0}};  // 0.69 m ahead of the body, on the map: driving 0.32 m is fine
  EXPECT_TRUE(f.safe(0.5, 0.0, wall));
  Obstacles person = wall;
  person.unmapped = person.scan;  // not on the map: it may walk 0.44 m towards the robot meanwhile
  EXPECT_FALSE(f.safe(0.5, 0.0, person));
}

TEST(PathFollower, DrivesAwayFromAnUnmappedObstacleRightBesideIt) {
  // A return 0.1 m behind the body that the map does not explain (env-1 wedged a robot this way
  // for 500 s: the walking margin made every command look like it came nearer). Driving away or
  // turning away is safe; backing into it is not; creeping keeps its floor.
  PathFollower f{FollowerConfig{}};
  Obstacles o;
  o.scan = {{-0.306 - 0.1, 0.0}};
  o.unmapped = o.scan;
  EXPECT_TRUE(f.safe(0.5, 0.0, o));
  EXPECT_TRUE(f.safe(0.3, 0.5, o));
  EXPECT_FALSE(f.safe(-0.2, 0.0, o));
  Obstacles touching;
  touching.scan = {{-0.306 - 0.03, 0.0}};
  touching.unmapped = touching.scan;
  EXPECT_TRUE(f.safe(0.1, 0.0, touching, 0.012));
  EXPECT_FALSE(f.safe(-0.1, 0.0, touching, 0.012));
  f.setPath(straightPath());
  const FollowCommand c = f.follow(Pose2D{0.0, 0.0, 0.0}, o);
  EXPECT_EQ(c.status, FollowStatus::kFollowing);
  EXPECT_GT(c.linear, 0.0);
}

TEST(FollowerConfig, TheLimitsAreThePolicysAndBadValuesAreNamed) {
  FollowerConfig c;
  c.max_linear_speed = 2.0;
  EXPECT_NE(c.validate().find("max_linear_speed = 2"), std::string::npos);
  EXPECT_THROW(PathFollower{c}, std::invalid_argument);
  c = FollowerConfig{};
  c.max_angular_speed = 1.5;
  EXPECT_NE(c.validate().find("max_angular_speed"), std::string::npos);
  c = FollowerConfig{};
  c.min_speed = 3.0;
  EXPECT_NE(c.validate().find("min_speed"), std::string::npos);
  EXPECT_EQ(FollowerConfig{}.validate(), "");
}

}  // namespace
}  // namespace lidar_active_slam::exploration
