#include "lidar_active_slam/exploration/path_follower.hpp"

#include <cmath>
#include <limits>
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
  // A point beside the path (0.6 m off, 0.3 m from the body) does not block it, but slows the
  // robot down.
  scan.scan = {{0.6, 0.6}};
  scan.unmapped = scan.scan;
  const FollowCommand beside = f.follow(Pose2D{0.0, 0.0, 0.0}, scan);
  EXPECT_EQ(beside.status, FollowStatus::kFollowing);
  const FollowCommand clear = f.follow(Pose2D{0.0, 0.0, 0.0}, Obstacles{});
  EXPECT_LT(beside.linear, clear.linear);
  EXPECT_GT(beside.linear, 0.0);
}

TEST(PathFollower, DrivesANarrowCorridorAtSpeedButSlowsForWhatIsAhead) {
  // A 1.4 m corridor (env-3's): walls 0.41 m from either side of the body, mapped and scanned.
  FollowerConfig fast;
  fast.slow_distance_side = 0.5;  // what Table III of 2026-12-18 ran with
  PathFollower f{fast};
  f.setPath(straightPath());
  Obstacles corridor;
  for (double x = -2.0; x <= 8.0; x += 0.2) {
    corridor.map_cells.push_back({x, 0.7 + 0.1});
    corridor.map_cells.push_back({x, -0.7 - 0.1});
    corridor.scan.push_back({x, 0.7});
    corridor.scan.push_back({x, -0.7});
  }
  const PathFollower::Clearances c = f.clearances(corridor);
  EXPECT_NEAR(c.side, 0.41, 1e-9);
  EXPECT_EQ(c.ahead, std::numeric_limits<double>::infinity());
  FollowCommand command;
  for (int i = 0; i < 5; ++i) command = f.follow(Pose2D{0.0, 0.0, 0.0}, corridor);
  EXPECT_EQ(command.status, FollowStatus::kFollowing);
  EXPECT_NEAR(command.linear, 0.41 / 0.5 * 1.8, 1e-6);  // was 0.49 m/s with one clearance rule
  // The same clearance straight ahead slows it to a crawl (the swept check does the rest).
  Obstacles ahead;
  ahead.map_cells = {{0.306 + 0.41 + 0.1, 0.2}};
  EXPECT_NEAR(f.clearances(ahead).ahead, 0.41, 1e-9);
  EXPECT_NEAR(f.clearanceSpeed(ahead), 0.41 / 1.5 * 1.8, 1e-9);
  EXPECT_DOUBLE_EQ(f.clearanceSpeed(Obstacles{}), 1.8);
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

TEST(PathFollower, GrazingAWallItDrivesOnAlongItRatherThanBackingIntoADeadEnd) {
  // The wall 0.042 m from the body's left side (env-1: a robot backed 1.4 m along such a wall
  // into the corner at its end and stayed there 400 s). The path turns right: turning on the spot
  // or on an arc swings the rear-left corner into the wall, so neither is safe; straight on is.
  PathFollower f{FollowerConfig{}};
  f.setPath({{0.0, 0.0}, {1.0, -2.0}, {1.0, -6.0}});
  Obstacles wall;
  for (double x = -3.0; x <= 3.0; x += 0.05) wall.scan.push_back({x, 0.29 + 0.042});
  EXPECT_FALSE(f.safe(0.0, -1.0471975512, wall));
  EXPECT_TRUE(f.safe(0.2, 0.0, wall));
  const FollowCommand c = f.follow(Pose2D{0.0, 0.0, 0.0}, wall);
  EXPECT_EQ(c.status, FollowStatus::kFollowing);
  EXPECT_GT(c.linear, 0.0);
  EXPECT_EQ(c.angular, 0.0);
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
  c = FollowerConfig{};
  c.slow_distance_side = 0.0;
  EXPECT_NE(c.validate().find("slow_distance_side = 0"), std::string::npos);
  c = FollowerConfig{};
  c.side_band = -1.0;
  EXPECT_NE(c.validate().find("side_band"), std::string::npos);
  EXPECT_EQ(FollowerConfig{}.validate(), "");
}

}  // namespace
}  // namespace lidar_active_slam::exploration
