#include "lidar_active_slam/exploration/moving_obstacles.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The returns of a person (a 0.3 m disc) at (cx, cy) in the robot frame, the half facing the
// robot, in angular order as scanObstacles() gives them.
std::vector<Point2> personReturns(double cx, double cy) {
  std::vector<Point2> out;
  const double facing = std::atan2(-cy, -cx);
  for (int k = -6; k <= 6; ++k) {
    const double a = facing - k * kPi / 14.0;
    out.push_back({cx + 0.3 * std::cos(a), cy + 0.3 * std::sin(a)});
  }
  return out;
}

// A straight wall of returns from (x0, y0) to (x1, y1), one every 5 cm.
std::vector<Point2> wallReturns(double x0, double y0, double x1, double y1) {
  std::vector<Point2> out;
  const int n = static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 0.05);
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    out.push_back({x0 + t * (x1 - x0), y0 + t * (y1 - y0)});
  }
  return out;
}

TEST(MovingObstacleTracker, EstimatesAWalkingPersonsVelocityAndIgnoresWalls) {
  PersonAvoidanceConfig config;
  MovingObstacleTracker tracker(config);
  // The robot itself drives at 0.5 m/s along x while the person walks at 0.7 m/s along -y; the
  // tracker works in the map frame, so the robot's motion must not show in the estimate.
  for (int i = 0; i < 15; ++i) {
    const double t = 0.1 * i;
    const Pose2D pose{0.5 * t, 0.0, 0.0};
    const double px = 2.5;
    const double py = 1.5 - 0.7 * t;
    std::vector<Point2> points = personReturns(px - pose.x, py);
    const std::vector<Point2> wall = wallReturns(-1.0 - pose.x, -1.5, 1.5 - pose.x, -1.5);
    points.insert(points.end(), wall.begin(), wall.end());
    std::vector<std::uint8_t> unmapped(points.size(), 0);
    for (std::size_t k = 0; k < 13; ++k) unmapped[k] = 1;  // the person is not in the map
    tracker.update(t, pose, points, unmapped, 4.0);
  }
  const std::vector<MovingObstacle> moving = tracker.moving();
  ASSERT_EQ(moving.size(), 1U);
  EXPECT_NEAR(moving[0].velocity.x, 0.0, 0.1);
  EXPECT_NEAR(moving[0].velocity.y, -0.7, 0.1);
  const std::vector<std::uint8_t>& flags = tracker.pointIsMoving();
  for (std::size_t k = 0; k < flags.size(); ++k) EXPECT_EQ(flags[k] != 0, k < 13) << k;
}

TEST(MovingObstacleTracker, APersonWalkingTheirOwnMappedTrailIsStillMoving) {
  // env-4: a person walks the same corridor line again and again, and the map has the earlier
  // passes as obstacles, so their returns are all "explained"; walking across the robot's view
  // (never coming nearer faster than moving_speed), they move once they have walked far enough.
  PersonAvoidanceConfig config;
  MovingObstacleTracker tracker(config);
  const Pose2D pose{0.0, 0.0, 0.0};
  bool moving_early = false;
  for (int i = 0; i < 30; ++i) {
    const double t = 0.1 * i;
    const std::vector<Point2> points = personReturns(3.0, -0.5 + 0.7 * t);
    tracker.update(t, pose, points, std::vector<std::uint8_t>(points.size(), 0), 4.5);
    // Before it has walked moving_distance (1.5 m at 0.7 m/s: 2.1 s) it is not a moving obstacle.
    if (t < 1.9) moving_early = moving_early || !tracker.moving().empty();
  }
  EXPECT_FALSE(moving_early);
  const std::vector<MovingObstacle> moving = tracker.moving();
  ASSERT_EQ(moving.size(), 1U);
  EXPECT_NEAR(moving[0].velocity.y, 0.7, 0.1);
}

TEST(MovingObstacleTracker, APersonWalkingHeadOnAlongTheirMappedTrailMovesAtOnce) {
  // env-4's collisions: pedestrian_0 walked his mapped trail straight at the robot down the
  // corridor; first tracked at 3.75 m, he reached it after 1.5 m, before moving_distance made
  // him a moving obstacle. Coming nearer in front of everything around him, he is one within a
  // few scans, the robot driving towards him or not.
  for (const double robot_speed : {0.0, 1.0}) {
    MovingObstacleTracker tracker{PersonAvoidanceConfig{}};
    double moving_at = -1.0;
    for (int i = 0; i < 20 && moving_at < 0.0; ++i) {
      const double t = 0.1 * i;
      const Pose2D pose{robot_speed * t, 0.0, 0.0};
      // Returns in the robot frame: the person at 3.6 m - closing, on the corridor's centre line.
      const std::vector<Point2> points = personReturns(3.6 - (0.7 + robot_speed) * t, 0.0);
      tracker.update(t, pose, points, std::vector<std::uint8_t>(points.size(), 0), 4.0);
      if (!tracker.moving().empty()) moving_at = t;
    }
    EXPECT_GE(moving_at, 0.0) << robot_speed;
    EXPECT_LE(moving_at, 0.5) << robot_speed;
    ASSERT_EQ(tracker.moving().size(), 1U);
    EXPECT_NEAR(tracker.moving()[0].velocity.x, -0.7, 0.15);
    EXPECT_TRUE(tracker.moving()[0].foreground);
  }
}

TEST(MovingObstacleTracker, AMappedPieceSeenPastAnOccluderIsNotMovingAsItSlidesNearer) {
  // A farther surface's visible piece next to a nearer occluder seems to slide as the robot
  // moves; even coming nearer, it is not a moving obstacle while the occluder borders it. The
  // same piece with nothing nearer beside it would be one (the check can fail).
  for (const bool occluder : {true, false}) {
    MovingObstacleTracker tracker{PersonAvoidanceConfig{}};
    bool moving = false;
    for (int i = 0; i < 15; ++i) {
      const double t = 0.1 * i;
      const double r = 3.5 - 0.6 * t;
      std::vector<Point2> points;
      for (int k = 20; k >= 1; --k) {  // -10 .. -0.5 degrees at range r
        const double a = -k * kPi / 360.0;
        points.push_back({r * std::cos(a), r * std::sin(a)});
      }
      if (occluder) {
        for (int k = 0; k <= 10; ++k) {  // a short object at 1.5 m from 0 to 5 degrees
          const double a = k * kPi / 360.0;
          points.push_back({1.5 * std::cos(a), 1.5 * std::sin(a)});
        }
      }
      tracker.update(t, Pose2D{}, points, std::vector<std::uint8_t>(points.size(), 0), 4.0);
      moving = moving || !tracker.moving().empty();
    }
    EXPECT_EQ(moving, !occluder);
  }
}

TEST(MovingObstacleTracker, AStandingObjectAndAMappedOneDoNotMove) {
  MovingObstacleTracker tracker{PersonAvoidanceConfig{}};
  for (int i = 0; i < 10; ++i) {
    const double t = 0.1 * i;
    // A box standing still (unmapped) and a small mapped thing that seems to slide (a wall's end
    // cut by an occluder): neither is a moving obstacle.
    std::vector<Point2> points = personReturns(2.0, 0.0);
    const std::vector<Point2> sliding = personReturns(-2.0, 1.0 + 0.8 * t);
    points.insert(points.end(), sliding.begin(), sliding.end());
    std::vector<std::uint8_t> unmapped(points.size(), 0);
    for (std::size_t k = 0; k < 13; ++k) unmapped[k] = 1;
    tracker.update(t, Pose2D{}, points, unmapped, 4.0);
  }
  EXPECT_EQ(tracker.tracks().size(), 2U);
  EXPECT_TRUE(tracker.moving().empty());
}

TEST(MovingObstacleTracker, DropsTracksNotSeenAndRefusesBadConfigs) {
  MovingObstacleTracker tracker{PersonAvoidanceConfig{}};
  const std::vector<Point2> points = personReturns(2.0, 0.0);
  tracker.update(0.0, Pose2D{}, points, std::vector<std::uint8_t>(points.size(), 1), 4.0);
  EXPECT_EQ(tracker.tracks().size(), 1U);
  tracker.update(1.0, Pose2D{}, {}, {}, 4.0);
  EXPECT_TRUE(tracker.tracks().empty());
  // A cluster at the edge of the checked range may be cut by it: not tracked.
  const std::vector<Point2> far = personReturns(3.9, 0.0);
  tracker.update(1.1, Pose2D{}, far, std::vector<std::uint8_t>(far.size(), 1), 4.0);
  EXPECT_TRUE(tracker.tracks().empty());
  PersonAvoidanceConfig bad;
  bad.horizon = 0.0;
  EXPECT_THROW(MovingObstacleTracker{bad}, std::invalid_argument);
  bad = PersonAvoidanceConfig{};
  bad.velocity_smoothing = 1.5;
  EXPECT_NE(bad.validate().find("velocity_smoothing"), std::string::npos);
  bad = PersonAvoidanceConfig{};
  bad.moving_distance = 0.0;
  EXPECT_NE(bad.validate().find("moving_distance"), std::string::npos);
}

TEST(PersonAvoidance, PredictedClearanceMatchesAHandComputedEncounter) {
  PersonAvoidanceConfig config;
  config.horizon = 2.0;
  FollowerConfig body;  // 0.612 x 0.580 m
  // A person 3 m ahead walking straight at a robot standing still reaches it after
  // (3 - 0.306 - 0.35) / 0.7 = 3.35 s, beyond the 2 s horizon: 3 - 0.306 - 0.35 - 1.4 m remain.
  MovingObstacle person;
  person.position = {3.0, 0.0};
  person.velocity = {-0.7, 0.0};
  EXPECT_NEAR(predictedClearance(0.0, 0.0, Pose2D{}, {person}, config, body),
              3.0 - 0.306 - 0.35 - 1.4, 1e-9);
  // Driving towards each other at 0.5 m/s they touch.
  EXPECT_EQ(predictedClearance(0.5, 0.0, Pose2D{}, {person}, config, body), 0.0);
  // Walking away from a robot that stands still: the clearance now is the smallest.
  person.velocity = {0.7, 0.0};
  EXPECT_NEAR(predictedClearance(0.0, 0.0, Pose2D{}, {person}, config, body), 3.0 - 0.306 - 0.35,
              1e-9);
  EXPECT_TRUE(std::isinf(predictedClearance(0.0, 0.0, Pose2D{}, {}, config, body)));
}

TEST(PersonAvoidance, StepsAsideFromAPersonWalkingAtTheRobotButNotIntoAWall) {
  PersonAvoidanceConfig config;
  PathFollower follower{FollowerConfig{}};
  MovingObstacle person;
  person.position = {2.0, 0.0};
  person.velocity = {-0.7, 0.0};
  // Standing still, the person would walk into it; the dodge keeps the clearance.
  Obstacles none;
  const DodgeCommand d = dodgePeople(0.0, 0.0, Pose2D{}, {person}, none, follower, config);
  EXPECT_TRUE(d.dodged);
  EXPECT_GE(d.clearance, config.clearance);
  EXPECT_GE(predictedClearance(d.linear, d.angular, Pose2D{}, {person}, config, follower.config()),
            config.clearance);
  // With a wall right behind it must not back off into it: whatever it does passes the swept
  // check against the wall.
  Obstacles walls;
  walls.scan = wallReturns(-0.45, -3.0, -0.45, 3.0);
  const DodgeCommand r = dodgePeople(0.0, 0.0, Pose2D{}, {person}, walls, follower, config);
  EXPECT_TRUE(follower.safe(r.linear, r.angular, walls));
  EXPECT_GE(r.linear, 0.0);
  // Boxed in on every side, nothing is safe but standing: no dodge into a wall.
  Obstacles box = walls;
  for (const auto& side : {wallReturns(-0.4, 0.33, 0.4, 0.33), wallReturns(-0.4, -0.33, 0.4, -0.33),
                           wallReturns(0.35, -0.4, 0.35, 0.4)}) {
    box.scan.insert(box.scan.end(), side.begin(), side.end());
  }
  const DodgeCommand boxed = dodgePeople(0.0, 0.0, Pose2D{}, {person}, box, follower, config);
  EXPECT_TRUE(follower.safe(boxed.linear, boxed.angular, box));
  // A person walking away needs no dodge: the wanted command stays.
  person.velocity = {0.7, 0.0};
  const DodgeCommand keep = dodgePeople(0.8, 0.1, Pose2D{}, {person}, none, follower, config);
  EXPECT_FALSE(keep.dodged);
  EXPECT_EQ(keep.linear, 0.8);
  EXPECT_EQ(keep.angular, 0.1);
}

TEST(PersonAvoidance, BacksAwayFromAPersonWhenNoCommandAvoidsThem) {
  // A 1.4 m corridor, a person 1.6 m ahead walking straight at the robot: no command keeps
  // clear of them within the 3 s horizon. The dodge used to give up and keep the wanted command
  // (here a turn on the spot); it must take the one that touches latest: backing away.
  PersonAvoidanceConfig config;
  PathFollower follower{FollowerConfig{}};
  MovingObstacle person;
  person.position = {1.6, 0.0};
  person.velocity = {-0.7, 0.0};
  Obstacles corridor;
  corridor.scan = wallReturns(-6.0, 0.7, 6.0, 0.7);
  const std::vector<Point2> south = wallReturns(-6.0, -0.7, 6.0, -0.7);
  corridor.scan.insert(corridor.scan.end(), south.begin(), south.end());
  const double turn = -follower.config().max_angular_speed;
  const PredictedEncounter standing =
      predictEncounter(0.0, turn, Pose2D{}, {person}, config, follower.config());
  ASSERT_TRUE(std::isfinite(standing.contact_time));
  const DodgeCommand d = dodgePeople(0.0, turn, Pose2D{}, {person}, corridor, follower, config);
  EXPECT_TRUE(d.dodged);
  EXPECT_LT(d.linear, -0.5);
  EXPECT_TRUE(follower.safe(d.linear, d.angular, corridor));
  EXPECT_GT(d.contact_time, standing.contact_time + 1.0);
  // The encounter's contact time: closing at 0.7 m/s from 1.6 - 0.306 - 0.35 m.
  EXPECT_NEAR(standing.contact_time, 1.4, 0.1 + 1e-9);
  EXPECT_EQ(standing.clearance, 0.0);
  person.velocity = {0.7, 0.0};
  EXPECT_TRUE(std::isinf(
      predictEncounter(0.0, 0.0, Pose2D{}, {person}, config, follower.config()).contact_time));
}

}  // namespace
}  // namespace lidar_active_slam::exploration
