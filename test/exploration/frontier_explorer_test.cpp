#include "lidar_active_slam/exploration/frontier_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

// A known 8 x 3 m room (walls around), open to the unknown through a door at its far end.
PlanningGrid room(bool door_open) {
  PlanningGrid g(0.2, CostmapConfig{});
  for (int x = -1; x <= 40; ++x) {
    for (int y = -1; y <= 15; ++y) {
      const bool wall = x == -1 || x == 40 || y == -1 || y == 15;
      const bool door = door_open && x == 40 && y >= 5 && y <= 9;
      g.setState(
          x, y,
          door ? PlanningGrid::kUnknown : (wall ? PlanningGrid::kOccupied : PlanningGrid::kFree));
    }
  }
  g.settle();
  return g;
}

TEST(FrontierExplorer, HeadsForTheDoorAndStopsWhenNothingIsLeft) {
  FrontierExplorerConfig config;
  FrontierExplorer explorer(config);
  PlanningGrid g = room(true);
  Pose2D pose{1.0, 1.5, 0.0};
  const ExplorerDecision first = explorer.decide(0.0, pose, g, {});
  EXPECT_TRUE(first.replanned);
  ASSERT_TRUE(explorer.plan().found) << explorer.plan().reason;
  EXPECT_NEAR(explorer.plan().goal.x, 7.9, 0.21);
  EXPECT_EQ(first.state, ExplorerState::kFollowing);
  EXPECT_GT(first.linear, 0.0);
  // Drive it (a kinematic robot) until it gets there.
  double t = 0.0;
  ExplorerDecision d = first;
  for (int i = 0; i < 200 && std::hypot(pose.x - 7.9, pose.y - 1.5) > 0.6; ++i) {
    pose.x += d.linear * 0.1 * std::cos(pose.yaw);
    pose.y += d.linear * 0.1 * std::sin(pose.yaw);
    pose.yaw += d.angular * 0.1;
    t += 0.1;
    d = explorer.decide(t, pose, g, {});
    EXPECT_LE(d.linear, 1.8);
    EXPECT_LE(std::fabs(d.angular), 1.0471975512 + 1e-9);
  }
  EXPECT_LT(std::hypot(pose.x - 7.9, pose.y - 1.5), 0.6);
  // The door turns out to be a wall: no frontier, the robot stops and says so.
  g = room(false);
  d = explorer.decide(t + 0.1, pose, g, {});
  EXPECT_EQ(d.state, ExplorerState::kDone);
  EXPECT_EQ(d.linear, 0.0);
  EXPECT_EQ(d.angular, 0.0);
  EXPECT_TRUE(explorer.done());
}

TEST(FrontierExplorer, ReplansAtItsRateAndWhenTheGoalVanishes) {
  FrontierExplorerConfig config;
  config.planner_frequency = 1.0;
  FrontierExplorer explorer(config);
  PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};
  EXPECT_TRUE(explorer.decide(0.0, pose, g, {}).replanned);
  EXPECT_FALSE(explorer.planDue(0.5));
  EXPECT_FALSE(explorer.decide(0.5, pose, g, {}).replanned);
  EXPECT_TRUE(explorer.planDue(1.0));
  EXPECT_TRUE(explorer.decide(1.0, pose, g, {}).replanned);
  // Half the door is seen to be wall: the goal cell is no frontier any more.
  const Point2 goal = explorer.plan().goal;
  const mapping::CellIndex c = g.cellOf(goal.x, goal.y);
  for (int dy = -2; dy <= 2; ++dy) g.setState(c.x + 1, c.y + dy, PlanningGrid::kOccupied);
  g.settle();
  EXPECT_TRUE(explorer.decide(1.1, pose, g, {}).replanned);
}

TEST(FrontierExplorer, BlacklistsAGoalItCannotGetNearerToAndRecovers) {
  FrontierExplorerConfig config;
  config.blacklist_retries = 0;  // the retries: GivesEveryBlacklistedFrontierAnotherTry
  config.progress_timeout = 3.0;
  config.stuck_timeout = 100.0;
  FrontierExplorer explorer(config);
  PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};  // the robot never moves (wheels spinning in sand)
  ExplorerDecision d;
  for (int i = 0; i <= 40; ++i) d = explorer.decide(0.1 * i, pose, g, {});
  ASSERT_EQ(explorer.blacklist().size(), 1U);
  EXPECT_NEAR(explorer.blacklist()[0].x, 7.9, 0.21);
  config.stuck_timeout = 2.0;
  config.progress_timeout = 100.0;
  FrontierExplorer stuck(config);
  bool recovered = false;
  for (int i = 0; i <= 40; ++i) {
    d = stuck.decide(0.1 * i, pose, g, {});
    recovered = recovered || d.state == ExplorerState::kRecovering;
  }
  EXPECT_TRUE(recovered);
}

TEST(PathFollower, AWayOutStraightOnOrBackIsKeptNotFlippedEveryScan) {
  // env-1 seed 3 (2026-12-18): beside a wall it could not turn away from, with its path square
  // to its right, the robot chose straight on, then (the path now a hair behind the square)
  // straight back, and so on at 10 Hz for 200 s, 2 cm either way. The way out chosen is kept
  // while it stays safe: the robot drives past the wall's end and turns.
  PathFollower f{FollowerConfig{}};
  f.setPath({{0.0, 0.0}, {0.0, -2.0}, {0.0, -4.0}});
  std::vector<Point2> wall;  // in the world: along the left side, ending 0.2 m ahead
  for (int k = 0; k <= 64; ++k) wall.emplace_back(Point2{-3.0 + 0.05 * k, 0.29 + 0.042});
  Pose2D pose{0.0, 0.0, 0.0};
  int flips = 0;
  double last_linear = 0.0;
  bool turned = false;
  for (int i = 0; i < 60 && !turned; ++i) {
    Obstacles o;
    o.scan.reserve(wall.size());
    const double c = std::cos(pose.yaw);
    const double s = std::sin(pose.yaw);
    for (const Point2& p : wall) {
      const double dx = p.x - pose.x;
      const double dy = p.y - pose.y;
      o.scan.emplace_back(Point2{c * dx + s * dy, -s * dx + c * dy});
    }
    const FollowCommand cmd = f.follow(pose, o);
    ASSERT_EQ(cmd.status, FollowStatus::kFollowing) << cmd.reason;
    if (cmd.linear * last_linear < 0.0) ++flips;
    if (cmd.linear != 0.0) last_linear = cmd.linear;
    pose.x += cmd.linear * 0.1 * std::cos(pose.yaw);
    pose.y += cmd.linear * 0.1 * std::sin(pose.yaw);
    pose.yaw += cmd.angular * 0.1;
    turned = pose.yaw < -0.5;
  }
  EXPECT_LE(flips, 1);
  EXPECT_TRUE(turned) << "still at (" << pose.x << ", " << pose.y << ", " << pose.yaw << ")";
}

TEST(FrontierExplorer, GivesEveryBlacklistedFrontierAnotherTry) {
  // A robot that never moves gives up the only frontier after progress_timeout; with two retries
  // it is tried twice more (a goal given up while people were in the way may be reachable now)
  // before the explorer stops.
  FrontierExplorerConfig config;
  config.progress_timeout = 3.0;
  config.stuck_timeout = 100.0;
  FrontierExplorer explorer(config);
  const PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};
  int retries = 0;
  double done_at = -1.0;
  for (int i = 0; i <= 150 && done_at < 0.0; ++i) {
    const ExplorerDecision d = explorer.decide(0.1 * i, pose, g, {});
    if (d.note.find("trying them again") != std::string::npos) ++retries;
    if (explorer.done()) done_at = 0.1 * i;
  }
  EXPECT_EQ(retries, 2);
  ASSERT_GT(done_at, 0.0) << "never stopped";
  EXPECT_GE(done_at, 3.0 * config.progress_timeout - 0.05);
  EXPECT_LE(done_at, 3.0 * config.progress_timeout + 0.35);
  config.blacklist_retries = 0;
  FrontierExplorer at_once(config);
  done_at = -1.0;
  for (int i = 0; i <= 150 && done_at < 0.0; ++i) {
    at_once.decide(0.1 * i, pose, g, {});
    if (at_once.done()) done_at = 0.1 * i;
  }
  EXPECT_LE(done_at, config.progress_timeout + 0.35);
}

// The returns of a person (a 0.3 m circle's near side) `d` m straight ahead of the robot.
std::vector<Point2> personAhead(double d) {
  std::vector<Point2> points;
  for (int k = -4; k <= 4; ++k) {
    const double a = 0.25 * k;
    points.push_back({d - 0.3 * std::cos(a), 0.3 * std::sin(a)});
  }
  return points;
}

// Seconds until a robot that never moves gives up room(true)'s door, with one person after
// another walking at it down its path (each from 2.6 m to 1.3 m ahead at 0.7 m/s); -1: not
// within 8 s.
double blacklistedWhilePeopleComeHeadOn(bool avoid_people) {
  FrontierExplorerConfig config;
  config.blacklist_retries = 0;
  config.progress_timeout = 3.0;
  config.stuck_timeout = 100.0;
  config.avoidance.enabled = avoid_people;
  FrontierExplorer explorer(config);
  const PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};
  for (int i = 0; i <= 80; ++i) {
    const double t = 0.1 * i;
    const double walked = std::fmod(0.7 * t, 1.3);
    explorer.decide(t, pose, g, personAhead(2.6 - walked));
    if (!explorer.blacklist().empty()) return t;
  }
  return -1.0;
}

TEST(FrontierExplorer, DrivesSlowlyNearPeopleAndAsAmongPeopleForAWhileAfter) {
  FrontierExplorerConfig config;
  config.avoidance.people_memory = 2.0;
  FrontierExplorer explorer(config);
  const PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};
  EXPECT_FALSE(explorer.amongPeople());
  double fastest_near = 0.0;
  for (int i = 0; i <= 30; ++i) {  // a person 1.25 m to the left walking the same way for 3 s
    std::vector<Point2> person;
    for (int k = -4; k <= 4; ++k) {
      const double a = 0.25 * k;
      person.push_back({0.5 + 0.07 * i + 0.3 * std::sin(a), 1.25 - 0.3 * std::cos(a)});
    }
    const ExplorerDecision d = explorer.decide(0.1 * i, pose, g, person);
    if (i >= 10 && !d.dodged) fastest_near = std::max(fastest_near, std::fabs(d.linear));
  }
  EXPECT_FALSE(explorer.tracker().moving().empty());
  EXPECT_GT(fastest_near, 0.0);
  EXPECT_LE(fastest_near, config.avoidance.slow_speed + 1e-9);
  FrontierExplorer alone(config);  // the same without the person: faster
  for (int i = 0; i < 10; ++i) alone.decide(0.1 * i, pose, g, {});
  EXPECT_GT(alone.decide(1.0, pose, g, {}).linear, 2.0 * config.avoidance.slow_speed);
  explorer.decide(3.1, pose, g, {});
  EXPECT_TRUE(explorer.amongPeople());  // the person is gone from the scan, not from memory
  for (int i = 32; i <= 60; ++i) explorer.decide(0.1 * i, pose, g, {});
  EXPECT_FALSE(explorer.amongPeople());  // 2 s later
  // Something taken for moving for a few scans only (seen 5 times) starts no memory.
  FrontierExplorer brief(config);
  for (int i = 0; i <= 5; ++i) {
    std::vector<Point2> person;
    for (int k = -4; k <= 4; ++k) {
      const double a = 0.25 * k;
      person.push_back({0.5 + 0.07 * i + 0.3 * std::sin(a), 1.25 - 0.3 * std::cos(a)});
    }
    brief.decide(0.1 * i, pose, g, person);
  }
  EXPECT_FALSE(brief.tracker().moving().empty());
  brief.decide(0.6, pose, g, {});
  EXPECT_FALSE(brief.amongPeople());
}

TEST(FrontierExplorer, GuardsAnotherPlannersCommandAgainstPeopleAsItsOwn) {
  // A person walking head-on at the robot (from 2.6 m ahead at 0.7 m/s): another planner's
  // command straight at them is slowed and then replaced by a step out of the way, exactly as the
  // explorer treats its own; nobody about, or avoidance off, leaves the command as it is.
  FrontierExplorerConfig config;
  FrontierExplorer explorer(config);
  const PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};
  explorer.decide(0.0, pose, g, {});
  const DodgeCommand free = explorer.guardAgainstPeople(1.5, 0.2, pose);
  EXPECT_FALSE(free.dodged);
  EXPECT_DOUBLE_EQ(free.linear, 1.5);
  EXPECT_DOUBLE_EQ(free.angular, 0.2);
  bool dodged = false;
  bool slowed = false;
  for (int i = 1; i <= 12; ++i) {
    const double t = 0.1 * i;
    const ExplorerDecision own = explorer.decide(t, pose, g, personAhead(2.6 - 0.07 * i));
    const DodgeCommand guarded = explorer.guardAgainstPeople(1.5, 0.0, pose);
    if (explorer.tracker().moving().empty()) continue;
    EXPECT_LE(std::abs(guarded.linear), std::max(config.avoidance.slow_speed, 1.5) + 1e-9);
    if (!guarded.dodged) {
      EXPECT_LE(guarded.linear, config.avoidance.slow_speed + 1e-9) << "t " << t;
      slowed = true;
    } else {
      dodged = true;
      // Its way out keeps more room than driving on at the person.
      const std::vector<MovingObstacle> people = explorer.tracker().moving();
      EXPECT_GT(predictedClearance(guarded.linear, guarded.angular, pose, people, config.avoidance,
                                   config.follower),
                predictedClearance(config.avoidance.slow_speed, 0.0, pose, people, config.avoidance,
                                   config.follower))
          << "t " << t;
    }
    (void)own;
  }
  EXPECT_TRUE(slowed || dodged) << "the person was never tracked as moving";
  EXPECT_TRUE(dodged);
  FrontierExplorerConfig off = config;
  off.avoidance.enabled = false;
  FrontierExplorer blind(off);
  for (int i = 0; i <= 12; ++i) blind.decide(0.1 * i, pose, g, personAhead(2.6 - 0.07 * i));
  const DodgeCommand unguarded = blind.guardAgainstPeople(1.5, 0.0, pose);
  EXPECT_FALSE(unguarded.dodged);
  EXPECT_DOUBLE_EQ(unguarded.linear, 1.5);
}

TEST(FrontierExplorer, TimeSpentSteppingOutOfPeoplesWayIsNoLackOfProgress) {
  // env-4: people kept a robot dodging at a junction for 20 s and its goal was blacklisted as
  // if unreachable; every frontier left then was, and it stopped at rho 0.85.
  EXPECT_LT(blacklistedWhilePeopleComeHeadOn(true), 0.0);
  const double without = blacklistedWhilePeopleComeHeadOn(false);
  EXPECT_GT(without, 0.0);
  EXPECT_LE(without, 6.5);
}

// A known 8 x 3 m room with a door in each end wall; `open_west` says which one is open (the
// other is wall), so the only frontier, and the goal, changes ends when it flips.
PlanningGrid twoDoors(bool open_west) {
  PlanningGrid g(0.2, CostmapConfig{});
  for (int x = -1; x <= 40; ++x) {
    for (int y = -1; y <= 15; ++y) {
      const bool wall = x == -1 || x == 40 || y == -1 || y == 15;
      const bool door = y >= 5 && y <= 9 && (open_west ? x == -1 : x == 40);
      g.setState(
          x, y,
          door ? PlanningGrid::kUnknown : (wall ? PlanningGrid::kOccupied : PlanningGrid::kFree));
    }
  }
  g.settle();
  return g;
}

TEST(FrontierExplorer, TwoGoalsTakingTurnsWithoutProgressAreStillGivenUp) {
  // The env-1 stall: the robot cannot move (a wheel in a ditch) while two goals take turns; each
  // switch used to restart progress_timeout, so nothing was ever blacklisted.
  FrontierExplorerConfig config;
  config.blacklist_retries = 0;
  config.progress_timeout = 3.0;
  config.stuck_timeout = 100.0;
  FrontierExplorer explorer(config);
  const PlanningGrid west = twoDoors(true);
  const PlanningGrid east = twoDoors(false);
  const Pose2D pose{4.0, 1.5, 0.0};
  double blacklisted_at = -1.0;
  int switches = 0;
  Point2 last_goal{1e9, 1e9};
  for (int i = 0; i <= 100 && blacklisted_at < 0.0; ++i) {
    const double t = 0.1 * i;
    // The open door flips every 1.5 s, well inside the timeout.
    const bool open_west = static_cast<int>(t / 1.5) % 2 == 0;
    explorer.decide(t, pose, open_west ? west : east, {});
    if (explorer.plan().found && std::fabs(explorer.plan().goal.x - last_goal.x) > 1.0) {
      ++switches;
      last_goal = explorer.plan().goal;
    }
    if (!explorer.blacklist().empty()) blacklisted_at = t;
  }
  EXPECT_GE(switches, 2);  // the goals did take turns
  ASSERT_GT(blacklisted_at, 0.0) << "never given up";
  EXPECT_LE(blacklisted_at, config.progress_timeout + 0.2);
}

TEST(FrontierExplorer, CellsFlickeringAroundTakingTurnsGoalsAreNoProgress) {
  // env-1's second stall: as above, and beyond both doors 60 cells flicker between unknown and
  // known every 0.7 s (noisy returns). Measured against a baseline restarted at each switch they
  // looked like map gained; against one kept per goal region they give at most one credit.
  FrontierExplorerConfig config;
  config.blacklist_retries = 0;
  config.progress_timeout = 3.0;
  config.stuck_timeout = 100.0;
  FrontierExplorer explorer(config);
  PlanningGrid g[2][2] = {{twoDoors(false), twoDoors(false)}, {twoDoors(true), twoDoors(true)}};
  for (int w = 0; w < 2; ++w) {
    for (int x = 0; x < 4; ++x) {
      for (int y = 0; y < 15; ++y) {
        g[w][1].setState(-5 + x, y, PlanningGrid::kOccupied);
        g[w][1].setState(42 + x, y, PlanningGrid::kOccupied);
      }
    }
    g[w][1].settle();
  }
  const Pose2D pose{4.0, 1.5, 0.0};
  double blacklisted_at = -1.0;
  for (int i = 0; i <= 150 && blacklisted_at < 0.0; ++i) {
    const double t = 0.1 * i;
    const int open_west = static_cast<int>(t / 1.5) % 2 == 0 ? 1 : 0;
    const int flicker = static_cast<int>(t / 0.7) % 2;
    explorer.decide(t, pose, g[open_west][flicker], {});
    if (!explorer.blacklist().empty()) blacklisted_at = t;
  }
  ASSERT_GT(blacklisted_at, 0.0) << "never given up";
  // At most one credit (the first flicker up, within 2.1 s), then the whole timeout.
  EXPECT_LE(blacklisted_at, config.progress_timeout + 2.2);
}

// Drives a robot that never moves for 6 s towards room(true)'s door while, every second, a row
// of 31 cells (1.24 m^2) south of the room at `row_x0` .. + 30 becomes known; returns the
// blacklist's size.
std::size_t blacklistedWhileTheMapGrows(int row_x0) {
  FrontierExplorerConfig config;
  config.blacklist_retries = 0;
  config.progress_timeout = 3.0;
  config.progress_area = 1.0;
  config.stuck_timeout = 100.0;
  FrontierExplorer explorer(config);
  PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};
  for (int i = 0; i <= 60; ++i) {
    if (i % 10 == 0) {
      for (int k = 0; k <= 30; ++k) g.setState(row_x0 + k, -2 - i / 10, PlanningGrid::kOccupied);
      g.settle();
    }
    explorer.decide(0.1 * i, pose, g, {});
  }
  return explorer.blacklist().size();
}

TEST(FrontierExplorer, NewlyKnownMapNearTheGoalCountsAsProgress) {
  // The robot does not come nearer its goal (the door, x = 7.9 m), but it sees more of the map
  // around it (as when it drives along a wall towards it): progress, nothing is blacklisted.
  EXPECT_EQ(blacklistedWhileTheMapGrows(25), 0U);
  // The same gain far from the goal (returns through a window while the robot turns on the spot)
  // is none: the goal is given up.
  EXPECT_EQ(blacklistedWhileTheMapGrows(-80), 1U);
}

// The returns a scan gets of a person (a 0.3 m disc at (px, py) in the map frame): the half that
// faces the robot, in the robot frame, in angular order as scanObstacles() gives them.
// One 0.1 s step of a decision's command from `pose`.
void drive(const ExplorerDecision& d, Pose2D* pose) {
  pose->x += d.linear * 0.1 * std::cos(pose->yaw);
  pose->y += d.linear * 0.1 * std::sin(pose->yaw);
  pose->yaw += d.angular * 0.1;
}

// The gap between the robot's body at `pose` and a person (a 0.3 m circle) at (px, py).
double bodyGap(const Pose2D& pose, double px, double py) {
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  const double bx = c * (px - pose.x) + s * (py - pose.y);
  const double by = -s * (px - pose.x) + c * (py - pose.y);
  const double dx = std::max(std::fabs(bx) - 0.306, 0.0);
  const double dy = std::max(std::fabs(by) - 0.29, 0.0);
  return std::hypot(dx, dy) - 0.3;
}

std::vector<Point2> personSeenFrom(const Pose2D& robot, double px, double py) {
  const double c = std::cos(robot.yaw);
  const double s = std::sin(robot.yaw);
  const double bx = c * (px - robot.x) + s * (py - robot.y);
  const double by = -s * (px - robot.x) + c * (py - robot.y);
  std::vector<Point2> out;
  const double facing = std::atan2(-by, -bx);
  for (int k = -6; k <= 6; ++k) {
    const double a = facing + k * 3.14159265358979 / 14.0;
    out.push_back({bx + 0.3 * std::cos(a), by + 0.3 * std::sin(a)});
  }
  std::sort(out.begin(), out.end(), [](const Point2& a, const Point2& b) {
    return std::atan2(a.y, a.x) < std::atan2(b.y, b.x);
  });
  return out;
}

// A known 20 x 20 m hall (walls around), open to the unknown through a door in its east wall.
PlanningGrid hall() {
  PlanningGrid g(0.2, CostmapConfig{});
  for (int x = -1; x <= 100; ++x) {
    for (int y = -1; y <= 100; ++y) {
      const bool wall = x == -1 || x == 100 || y == -1 || y == 100;
      const bool door = x == 100 && y >= 45 && y <= 55;
      g.setState(
          x, y,
          door ? PlanningGrid::kUnknown : (wall ? PlanningGrid::kOccupied : PlanningGrid::kFree));
    }
  }
  g.settle();
  return g;
}

// A person walks across the hall straight at the robot (0.7 m/s, on the robot's way to the door);
// returns the smallest gap between the body and the person over 10 s.
double personEncounter(bool avoid) {
  FrontierExplorerConfig config;
  config.avoidance.enabled = avoid;
  FrontierExplorer explorer(config);
  const PlanningGrid g = hall();
  Pose2D pose{10.0, 10.0, 0.0};
  double gap = 1e9;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.1 * i;
    const double px = 14.5 - 0.7 * t;
    const double py = 10.0;
    const ExplorerDecision d = explorer.decide(t, pose, g, personSeenFrom(pose, px, py));
    EXPECT_LE(d.linear, 1.8);
    EXPECT_LE(std::fabs(d.angular), 1.0471975512 + 1e-9);
    drive(d, &pose);
    gap = std::min(gap, bodyGap(pose, px, py));
    // The robot stays inside the hall.
    EXPECT_GT(pose.x, 0.31);
    EXPECT_GT(pose.y, 0.31);
    EXPECT_LT(pose.y, 20.0 - 0.31);
  }
  return gap;
}

TEST(FrontierExplorer, StepsOutOfTheWayOfAPersonWalkingAtIt) {
  // Without the avoidance the robot stops before the person, who walks into it. With it, it
  // backs away in the open (it does not plan a way past a person: backed against a wall in a
  // corridor it can still be reached).
  EXPECT_LE(personEncounter(false), 0.0);
  EXPECT_GT(personEncounter(true), 0.1);
}

// A known corridor 2.8 m wide and 20 m long (walls along it), open to the unknown at its east
// end, as env-4's west corridor.
PlanningGrid corridor(int rows = 14) {
  PlanningGrid g(0.2, CostmapConfig{});
  for (int x = -1; x <= 100; ++x) {
    for (int y = -1; y <= rows; ++y) {
      const bool wall = x == -1 || y == -1 || y == rows;
      g.setState(x, y,
                 x == 100 ? PlanningGrid::kUnknown
                          : (wall ? PlanningGrid::kOccupied : PlanningGrid::kFree));
    }
  }
  g.settle();
  return g;
}

// env-4's collisions: a person walks down the corridor's centre line straight at the robot,
// which drives the other way to the frontier, and the map gets every pass of his as obstacle
// cells (the mapper's trail), so his returns are all "explained" by the map. Returns the
// smallest gap between the body and the person over 8 s, and whether the robot left his line.
// The walls of a corridor `width` m wide as the scan sees them from `robot` (robot frame, within
// 6 m), with the person's returns, in the order of their bearings.
std::vector<Point2> corridorSeenFrom(const Pose2D& robot, double px, double py, double width) {
  std::vector<Point2> out = personSeenFrom(robot, px, py);
  const double c = std::cos(robot.yaw);
  const double s = std::sin(robot.yaw);
  for (const double wy : {0.0, width}) {
    for (double wx = 0.0; wx <= 20.0; wx += 0.1) {
      const double bx = c * (wx - robot.x) + s * (wy - robot.y);
      const double by = -s * (wx - robot.x) + c * (wy - robot.y);
      if (std::hypot(bx, by) <= 6.0) out.push_back({bx, by});
    }
  }
  std::sort(out.begin(), out.end(), [](const Point2& a, const Point2& b) {
    return std::atan2(a.y, a.x) < std::atan2(b.y, b.x);
  });
  return out;
}

double corridorEncounter(bool avoid, double* offset) {
  FrontierExplorerConfig config;
  config.avoidance.enabled = avoid;
  FrontierExplorer explorer(config);
  PlanningGrid g = corridor();
  Pose2D pose{6.0, 1.4, 0.0};
  double gap = 1e9;
  *offset = 0.0;
  for (int i = 0; i < 140; ++i) {
    const double t = 0.1 * i;
    const double px = 13.0 - 0.7 * t;
    const double py = 1.4;
    // His trail: the cells his body covered are occupied in the map from now on.
    for (int y = 6; y <= 7; ++y) {
      for (int x = static_cast<int>(std::floor((px - 0.35) / 0.2));
           x <= static_cast<int>(std::floor((px + 0.35) / 0.2)); ++x) {
        g.setState(x, y, PlanningGrid::kOccupied);
      }
    }
    g.settle();
    const ExplorerDecision d = explorer.decide(t, pose, g, personSeenFrom(pose, px, py));
    drive(d, &pose);
    gap = std::min(gap, bodyGap(pose, px, py));
    *offset = std::max(*offset, std::fabs(pose.y - py));
    // Inside the corridor, never through a wall.
    EXPECT_GT(pose.y, 0.25);
    EXPECT_LT(pose.y, 2.8 - 0.25);
  }
  return gap;
}

TEST(FrontierExplorer, YieldsToAPersonWalkingHeadOnDownACorridorOnHisMappedTrail) {
  double offset = 0.0;
  // Without the avoidance he walks into it.
  EXPECT_LE(corridorEncounter(false, &offset), 0.0);
  // With it, the robot steps aside out of his line (the corridor leaves room beside him).
  EXPECT_GT(corridorEncounter(true, &offset), 0.05);
  EXPECT_GT(offset, 0.5);
}

TEST(FrontierExplorer, WithTheSafetyFilterOnTheWayOutIsOneTheFilterKeeps) {
  // A person walks at the robot down the centre of corridors 1.6-2.8 m wide whose walls the scan
  // shows; the safety filter is on. Before, the guard could choose a way out the filter then
  // stopped dead (towards a wall), and the robot stood in his way: 16, 7 and 8 such decisions in
  // the 1.6, 1.8 and 2.0 m corridors, and he reached the robot in the 2.0 and 2.2 m ones, where it
  // now steps aside (checked 2026-12-18 with the check taken out; env-4 on the full stack). Now no
  // way out is one the filter stops. (In the other widths he still reaches it, with the check or
  // without: what is left is the guard's, not the filter's.)
  for (int rows = 8; rows <= 14; ++rows) {
    const double width = 0.2 * rows;
    FrontierExplorerConfig config;
    config.safety.enabled = true;
    FrontierExplorer explorer(config);
    const PlanningGrid g = corridor(rows);
    const double centre = 0.5 * width;
    Pose2D pose{6.0, centre, 0.0};
    double gap = 1e9;
    int dodges = 0;
    for (int i = 0; i < 140; ++i) {
      const double t = 0.1 * i;
      const double px = 13.0 - 0.7 * t;
      const ExplorerDecision d =
          explorer.decide(t, pose, g, corridorSeenFrom(pose, px, centre, width));
      if (d.dodged) {
        ++dodges;
        // (Standing still may be the guard's own choice; then the filter has nothing to stop.)
        EXPECT_FALSE(d.safety_limited && d.linear == 0.0 && d.angular == 0.0)
            << "a way out the filter stopped, " << width << " m corridor, t " << t;
      }
      drive(d, &pose);
      gap = std::min(gap, bodyGap(pose, px, centre));
    }
    EXPECT_GT(dodges, 0) << width << " m corridor";
    if (rows == 10 || rows == 11) {
      EXPECT_GT(gap, 0.05) << width << " m corridor";
    }
  }
}

TEST(FrontierExplorer, TheSafetyFilterLimitsItsCommandsWhenOn) {
  FrontierExplorerConfig config;
  EXPECT_FALSE(config.safety.enabled);  // off by default: evaluations stay the paper's
  config.avoidance.enabled = false;
  const PlanningGrid g = room(true);
  const Pose2D pose{1.0, 1.5, 0.0};
  // A box 1.0 m ahead that only the scan shows (the map does not have it yet) and is off the
  // planned path's 0.25 m check: the follower slows for it, the filter stops short of it.
  const std::vector<Point2> box = {{1.0, 0.3}, {1.0, 0.35}, {1.0, 0.4}};
  FrontierExplorer plain(config);
  ExplorerDecision off;
  for (int i = 0; i < 3; ++i) off = plain.decide(0.1 * i, pose, g, box);
  config.safety.enabled = true;
  FrontierExplorer filtered(config);
  ExplorerDecision on;
  for (int i = 0; i < 3; ++i) on = filtered.decide(0.1 * i, pose, g, box);
  EXPECT_FALSE(off.safety_limited);
  EXPECT_LE(on.linear, off.linear);
  if (off.linear > 0.0) {
    SafetyFilter reference(config.safety);
    std::vector<float> xy;
    for (const Point2& p : box) {
      xy.push_back(static_cast<float>(p.x));
      xy.push_back(static_cast<float>(p.y));
    }
    reference.setObstacles(xy);
    const SafeCommand want = reference.limit(off.linear, off.angular);
    EXPECT_NEAR(on.linear, want.linear, 1e-9);
    EXPECT_EQ(on.safety_limited, want.limited);
  }
}

TEST(FrontierExplorer, ScanObstaclesKeepTheBodyBand) {
  FrontierExplorerConfig config;
  std::vector<common::LidarPoint> points(4);
  points[0].x = 1.0F;  // z = 0.32 above the ground: kept
  points[1].x = 2.0F;
  points[1].z = -0.31F;  // 1 cm above the ground: the ground
  points[2].x = 3.0F;
  points[2].z = 1.0F;  // above the body
  points[3].x = 9.0F;  // beyond obstacle_range
  const std::vector<Point2> kept = scanObstacles(points, 0.0, 0.0, 0.32, config);
  ASSERT_EQ(kept.size(), 1U);
  EXPECT_NEAR(kept[0].x, 1.0, 1e-6);
}

TEST(FrontierExplorerConfig, BadValuesAreNamed) {
  FrontierExplorerConfig c;
  c.planner_frequency = 0.0;
  EXPECT_NE(c.validate().find("planner_frequency"), std::string::npos);
  EXPECT_THROW(FrontierExplorer{c}, std::invalid_argument);
  c = FrontierExplorerConfig{};
  c.planner.min_frontier_size = -1.0;
  EXPECT_NE(c.validate().find("min_frontier_size"), std::string::npos);
  c = FrontierExplorerConfig{};
  c.obstacle_max_height = 0.0;
  EXPECT_NE(c.validate().find("obstacle_max_height"), std::string::npos);
  for (const double bad : {-0.1, 1.5, std::nan("")}) {
    c = FrontierExplorerConfig{};
    c.avoidance.dodge_min_safety_scale = bad;
    EXPECT_NE(c.validate().find("dodge_min_safety_scale"), std::string::npos) << bad;
  }
  EXPECT_EQ(FrontierExplorerConfig{}.validate(), "");
}

}  // namespace
}  // namespace lidar_active_slam::exploration
