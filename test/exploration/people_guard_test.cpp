#include "lidar_active_slam/exploration/people_guard.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

// The returns of a person (a 0.3 m circle's near side) `d` m straight ahead of the robot.
std::vector<Point2> personAhead(double d) {
  std::vector<Point2> points;
  for (int k = -4; k <= 4; ++k) {
    const double a = 0.25 * k;
    points.push_back({d - 0.3 * std::cos(a), 0.3 * std::sin(a)});
  }
  return points;
}

TEST(PeopleGuard, SlowsAndStepsACommandOutOfTheWayOfAPersonWalkingHeadOn) {
  // policy_node's guard: a person walks at the robot from 3 m ahead at 0.7 m/s; a command
  // straight at them is slowed, then replaced by a way out that keeps more room, as the frontier
  // explorer's guard does (the same rule, guardAgainst).
  const FrontierExplorerConfig config;
  PeopleGuard guard(config);
  const Pose2D pose{1.0, 1.5, 0.0};
  // Nobody: the command as it is.
  guard.update(0.0, pose, {}, {}, 0.4);
  DodgeCommand free = guard.guard(1.5, 0.2, pose);
  EXPECT_FALSE(free.dodged);
  EXPECT_DOUBLE_EQ(free.linear, 1.5);
  bool slowed = false;
  bool dodged = false;
  for (int i = 1; i <= 20; ++i) {
    guard.update(0.1 * i, pose, personAhead(3.0 - 0.07 * i), {}, 0.4);
    const std::vector<MovingObstacle> people = guard.tracker().moving();
    if (people.empty()) continue;
    const DodgeCommand d = guard.guard(1.5, 0.0, pose);
    if (!d.dodged) {
      EXPECT_LE(d.linear, config.avoidance.slow_speed + 1e-9);
      slowed = true;
    } else {
      dodged = true;
      EXPECT_GT(
          predictedClearance(d.linear, d.angular, pose, people, config.avoidance, config.follower),
          predictedClearance(config.avoidance.slow_speed, 0.0, pose, people, config.avoidance,
                             config.follower));
    }
  }
  EXPECT_TRUE(slowed || dodged) << "the person was never tracked as moving";
  EXPECT_TRUE(dodged);
  // A static thing (the same returns, not moving) is no person; after a reset nothing is tracked.
  PeopleGuard still(config);
  for (int i = 0; i <= 20; ++i) still.update(0.1 * i, pose, personAhead(2.0), {}, 0.4);
  EXPECT_TRUE(still.tracker().moving().empty());
  EXPECT_DOUBLE_EQ(still.guard(1.5, 0.0, pose).linear, 1.5);
  guard.reset();
  EXPECT_TRUE(guard.tracker().moving().empty());
  // Avoidance off: the command as it is, whoever walks.
  FrontierExplorerConfig off = config;
  off.avoidance.enabled = false;
  PeopleGuard blind(off);
  for (int i = 0; i <= 20; ++i) blind.update(0.1 * i, pose, personAhead(3.0 - 0.07 * i), {}, 0.4);
  EXPECT_DOUBLE_EQ(blind.guard(1.5, 0.0, pose).linear, 1.5);
}

TEST(PeopleGuard, AWayOutIsChosenAmongTheCommandsTheCheckAllows) {
  // policy_node passes its safety filter's verdict: a dodge the filter would stop leaves the robot
  // standing in the person's way, so the guard takes the best of the commands the filter keeps.
  const FrontierExplorerConfig config;
  PeopleGuard guard(config);
  const Pose2D pose{1.0, 1.5, 0.0};
  DodgeCommand first;
  for (int i = 1; i <= 20 && !first.dodged; ++i) {
    guard.update(0.1 * i, pose, personAhead(3.0 - 0.07 * i), {}, 0.4);
    first = guard.guard(1.5, 0.0, pose);
  }
  ASSERT_TRUE(first.dodged) << "the person never made the guard step aside";
  // Refuse that way out (and everything turning the same way): another one, which passes.
  int asked = 0;
  const CommandCheck not_that_way = [&](double linear, double angular) {
    ++asked;
    return !(angular * first.angular > 0.0 || (angular == first.angular && linear == first.linear));
  };
  const DodgeCommand other = guard.guard(1.5, 0.0, pose, not_that_way);
  EXPECT_GT(asked, 1);
  EXPECT_TRUE(other.dodged);
  EXPECT_TRUE(not_that_way(other.linear, other.angular))
      << other.linear << " m/s, " << other.angular << " rad/s";
  // Nothing allowed: the wanted command (slowed near the person), no dodge: the filter stops it.
  const DodgeCommand none = guard.guard(1.5, 0.0, pose, [](double, double) { return false; });
  EXPECT_FALSE(none.dodged);
  EXPECT_LE(none.linear, config.avoidance.slow_speed + 1e-9);
  // An empty check is no check: the same dodge as without one.
  const DodgeCommand same = guard.guard(1.5, 0.0, pose, CommandCheck{});
  EXPECT_DOUBLE_EQ(same.linear, first.linear);
  EXPECT_DOUBLE_EQ(same.angular, first.angular);
}

TEST(PeopleGuard, TheLocalMapsOccupiedCellsComeInTheRobotFrame) {
  // 10 x 10 cells of 0.4 m, row 0 ahead, column 0 to the left: the robot between rows and
  // columns 4 and 5.
  std::vector<float> cells(100, 0.0F);
  cells[2 * 10 + 4] = 1.0F;  // ahead, a little to the left
  cells[7 * 10 + 9] = 0.8F;  // behind, far right
  cells[0] = 0.5F;           // unknown: not an obstacle
  const std::vector<Point2> out = localMapObstacles(cells, 10, 0.4, 4.0);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[0].x, 1.8 - 0.8, 1e-9);
  EXPECT_NEAR(out[0].y, 1.8 - 1.6, 1e-9);
  EXPECT_NEAR(out[1].x, 1.8 - 2.8, 1e-9);
  EXPECT_NEAR(out[1].y, 1.8 - 3.6, 1e-9);
  // Only within the range.
  EXPECT_EQ(localMapObstacles(cells, 10, 0.4, 1.2).size(), 1U);
  EXPECT_THROW(localMapObstacles(cells, 9, 0.4, 4.0), std::invalid_argument);
  EXPECT_THROW(localMapObstacles(cells, 10, 0.0, 4.0), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
