#include "lidar_active_slam/exploration/action_mask.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

// The compact_masked card's tables: linear 0 (stop / turn on the spot) to 1.8 m/s, 9 turns.
const std::vector<double> kLinear = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 1.8};
const std::vector<double> kAngular = {
    -1.0471975511965976, -0.7853981633974483, -0.5235987755982988, -0.2617993877991494, 0.0,
    0.2617993877991494,  0.5235987755982988,  0.7853981633974483,  1.0471975511965976};

/// A wall of points across the path at x = distance (base_link), from y = -3 to 3 m.
std::vector<float> wallAhead(double distance) {
  std::vector<float> xy;
  for (double y = -3.0; y <= 3.0; y += 0.02) {
    xy.push_back(static_cast<float>(distance));
    xy.push_back(static_cast<float>(y));
  }
  return xy;
}

bool allowedAt(const std::vector<std::uint8_t>& mask, int i, int j) {
  return mask[static_cast<std::size_t>(i) * kAngular.size() + static_cast<std::size_t>(j)] != 0;
}

mapping::OccupancyGridConfig gridConfig() {
  mapping::OccupancyGridConfig config;
  config.resolution = 0.4;  // the exploration env's grid
  return config;
}

TEST(ActionMask, FreeSpaceMasksNothing) {
  ActionMasker masker(ActionMaskConfig{}, kLinear, kAngular);
  masker.setObstacles(std::vector<float>{});
  for (double speed : {0.0, 0.5, 1.8}) {
    const std::vector<std::uint8_t> mask = masker.allowed(speed);
    ASSERT_EQ(mask.size(), kLinear.size() * kAngular.size());
    for (std::uint8_t a : mask) EXPECT_EQ(a, 1);
  }
  // Far obstacles (a wall 5 m ahead) mask nothing either.
  masker.setObstacles(wallAhead(5.0));
  for (std::uint8_t a : masker.allowed(1.8)) EXPECT_EQ(a, 1);
}

TEST(ActionMask, AWallAheadMasksTheForwardActionsThatCannotStop) {
  const ActionMaskConfig config;
  ActionMasker masker(config, kLinear, kAngular);
  // The front is 0.305 m ahead of base_link, the margin 0.05: a wall at 0.8 m leaves 0.445 m.
  masker.setObstacles(wallAhead(0.8));
  const std::vector<std::uint8_t> mask = masker.allowed(0.0);
  const SafetyFilterConfig& f = config.filter;
  const double free = 0.8 - f.footprint_front - f.stop_margin;
  for (std::size_t i = 0; i < kLinear.size(); ++i) {
    const double v = kLinear[i];
    const double stop = f.reaction_time * v + v * v / (2.0 * f.linear_deceleration);
    // Straight ahead: allowed exactly while the stopping distance fits into the free travel
    // (2 cm path steps; actions within a step of the edge are not asserted).
    if (std::abs(stop - free) < 0.03) continue;
    EXPECT_EQ(allowedAt(mask, static_cast<int>(i), 4), stop < free) << "v " << v;
  }
  // The fastest ones are masked whatever the turn: the wall spans the whole front.
  for (std::size_t j = 0; j < kAngular.size(); ++j) EXPECT_FALSE(allowedAt(mask, 8, int(j)));
  // Turning on the spot stays allowed (the wall is beyond the corners' circle, 0.42 m).
  for (std::size_t j = 0; j < kAngular.size(); ++j) EXPECT_TRUE(allowedAt(mask, 0, int(j)));
}

TEST(ActionMask, AgreesWithTheSafetyFilterThatLimitsTheChosenCommand) {
  // The mask of training (5 cm margin) allows driving at a wall 0.8 m ahead that policy_node's
  // safety filter (15 cm margin, 1 m/s^2, people closing in at 0.7 m/s) stops or slows.
  ActionMasker masker(ActionMaskConfig{}, kLinear, kAngular);
  masker.setObstacles(wallAhead(0.8));
  std::vector<std::uint8_t> mask = masker.allowed(0.0);
  SafetyFilter filter{SafetyFilterConfig{}};
  filter.setObstacles(wallAhead(0.8));
  const std::vector<std::uint8_t> before = mask;
  const double min_scale = 0.5;
  const int masked = maskWhatTheFilterLimits(filter, kLinear, kAngular, min_scale, &mask);
  int count = 0;
  for (std::size_t i = 0; i < kLinear.size(); ++i) {
    for (std::size_t j = 0; j < kAngular.size(); ++j) {
      const bool was = allowedAt(before, int(i), int(j));
      const bool is = allowedAt(mask, int(i), int(j));
      const SafeCommand safe = filter.limit(kLinear[i], kAngular[j]);
      const bool kept = !safe.stopped && !(safe.limited && safe.scale < min_scale);
      // Nothing the mask left out comes back; what stays allowed the filter keeps (nearly) whole.
      EXPECT_EQ(is, was && kept) << kLinear[i] << " " << kAngular[j];
      if (was && !is) ++count;
    }
  }
  EXPECT_EQ(masked, count);
  EXPECT_GT(masked, 0) << "the wall must make the two disagree somewhere";
  // Straight at the wall at 0.6 m/s the mask allows it and the filter slows it to about 0.26.
  EXPECT_TRUE(allowedAt(before, 3, 4));
  EXPECT_FALSE(allowedAt(mask, 3, 4));
  // Turning on the spot stays allowed: the filter lets it through.
  for (std::size_t j = 0; j < kAngular.size(); ++j) EXPECT_TRUE(allowedAt(mask, 0, int(j)));

  // A disabled filter masks nothing; a wrong size or scale is refused.
  SafetyFilterConfig off;
  off.enabled = false;
  std::vector<std::uint8_t> all(kLinear.size() * kAngular.size(), 1);
  EXPECT_EQ(maskWhatTheFilterLimits(SafetyFilter{off}, kLinear, kAngular, 0.5, &all), 0);
  std::vector<std::uint8_t> short_mask(3, 1);
  EXPECT_THROW(maskWhatTheFilterLimits(filter, kLinear, kAngular, 0.5, &short_mask),
               std::invalid_argument);
  EXPECT_THROW(maskWhatTheFilterLimits(filter, kLinear, kAngular, 1.5, &all),
               std::invalid_argument);
  EXPECT_THROW(maskWhatTheFilterLimits(filter, kLinear, kAngular, std::nan(""), &all),
               std::invalid_argument);
}

TEST(ActionMask, TheSpeedDrivenNowCountsEvenForASlowAction) {
  ActionMasker masker(ActionMaskConfig{}, kLinear, kAngular);
  masker.setObstacles(wallAhead(1.0));
  // Standing: 0.2 m/s straight on is fine; at 1.5 m/s the drive needs 0.15 + 0.5625 m to stop
  // and has 0.645 m, so every forward action and even the stop action are masked.
  EXPECT_TRUE(allowedAt(masker.allowed(0.0), 1, 4));
  const std::vector<std::uint8_t> fast = masker.allowed(1.5);
  EXPECT_FALSE(allowedAt(fast, 1, 4));
  EXPECT_FALSE(allowedAt(fast, 0, 4));
}

TEST(ActionMask, AnObstacleBesideTheFlankMasksTheTurnTowardsIt) {
  ActionMasker masker(ActionMaskConfig{}, kLinear, kAngular);
  // A thin table leg 2 cm outside the grown left flank (0.29 + 0.05 m), near the front: a turn
  // on the spot to the left sweeps the front-left corner into it within 0.08 rad; turning right
  // would reach it with the rear-left corner only after 1.3 rad, beyond any stopping angle.
  masker.setObstacles({0.25F, 0.36F});
  const std::vector<std::uint8_t> mask = masker.allowed(0.0);
  for (int j = 5; j < 9; ++j) EXPECT_FALSE(allowedAt(mask, 0, j)) << j;  // left on the spot
  for (int j = 0; j < 4; ++j) EXPECT_TRUE(allowedAt(mask, 0, j)) << j;   // right on the spot
  EXPECT_TRUE(allowedAt(mask, 0, 4));                                    // standing still
  EXPECT_TRUE(allowedAt(mask, 1, 4));  // straight on at 0.2 m/s: the leg passes beside
}

TEST(ActionMask, TheGridRemembersWhatTheBlindZoneHides) {
  ActionMasker masker(ActionMaskConfig{}, kLinear, kAngular);
  mapping::OccupancyGrid2D grid(gridConfig());
  // The robot at (10, 10) facing +y; an occupied 0.4 m cell 0.8 m ahead of it, no scan returns.
  const mapping::CellIndex cell = grid.cellOf(10.0, 10.8);
  grid.setLogOdds(cell, 3.0F);
  masker.setObstacles(grid, 10.0, 10.0, M_PI / 2.0, {});
  EXPECT_GT(masker.obstacleCount(), 0U);
  const std::vector<std::uint8_t> mask = masker.allowed(0.0);
  EXPECT_FALSE(allowedAt(mask, 8, 4));
  EXPECT_TRUE(allowedAt(mask, 0, 4));
  // Facing away from it (-y) nothing forward is masked.
  masker.setObstacles(grid, 10.0, 10.0, -M_PI / 2.0, {});
  for (std::uint8_t a : masker.allowed(0.0)) EXPECT_EQ(a, 1);
  // A free or unknown cell masks nothing.
  grid.setLogOdds(cell, -3.0F);
  masker.setObstacles(grid, 10.0, 10.0, M_PI / 2.0, {});
  EXPECT_EQ(masker.obstacleCount(), 0U);
}

TEST(ActionMask, RecentReturnsAreRememberedForASecond) {
  ActionMaskConfig config;
  config.recent_scans = 3;
  ActionMasker masker(config, kLinear, kAngular);
  mapping::OccupancyGrid2D grid(gridConfig());  // empty: the leg never made it into the grid
  // A table leg seen once, 2 cm outside the grown left flank of the robot at (5, 5) facing +x.
  masker.rememberReturns({5.25F, 5.36F});
  masker.setObstacles(grid, 5.0, 5.0, 0.0, {});
  EXPECT_EQ(masker.obstacleCount(), 1U);
  EXPECT_FALSE(allowedAt(masker.allowed(0.0), 0, 8));  // turning left on the spot sweeps into it
  // Two more scans without it: still remembered; a third pushes it out.
  masker.rememberReturns({});
  masker.rememberReturns({});
  masker.setObstacles(grid, 5.0, 5.0, 0.0, {});
  EXPECT_FALSE(allowedAt(masker.allowed(0.0), 0, 8));
  masker.rememberReturns({});
  masker.setObstacles(grid, 5.0, 5.0, 0.0, {});
  EXPECT_EQ(masker.obstacleCount(), 0U);
  // Returns closer together than memory_resolution merge into one point; forgetReturns clears.
  masker.rememberReturns({5.251F, 5.361F, 5.252F, 5.362F, 7.0F, 5.0F});
  masker.setObstacles(grid, 5.0, 5.0, 0.0, {});
  EXPECT_EQ(masker.obstacleCount(), 2U);
  masker.forgetReturns();
  masker.setObstacles(grid, 5.0, 5.0, 0.0, {});
  EXPECT_EQ(masker.obstacleCount(), 0U);
  config.recent_scans = 0;
  EXPECT_NE(config.validate().find("recent_scans"), std::string::npos);
}

TEST(ActionMask, TheLocalMapOfPolicyNodeGivesTheSameObstacles) {
  ActionMasker from_map(ActionMaskConfig{}, kLinear, kAngular);
  ActionMasker from_grid(ActionMaskConfig{}, kLinear, kAngular);
  // 256 x 256 at 0.4 m, robot-centred, heading-up: row 126, column 127 is the cell 0.4-0.8 m
  // ahead and 0-0.4 m to the left.
  std::vector<float> cells(256 * 256, 0.0F);
  cells[126 * 256 + 127] = 1.0F;
  cells[10 * 256 + 10] = 1.0F;  // far away (beyond map_radius): ignored
  from_map.setObstaclesFromLocalMap(cells, 256, 0.4, {});
  EXPECT_EQ(from_map.obstacleCount(), 4U);
  // The same cell in a grid, the robot at the origin facing +x.
  mapping::OccupancyGrid2D grid(gridConfig());
  grid.setLogOdds(grid.cellOf(0.6, 0.2), 3.0F);
  from_grid.setObstacles(grid, 0.0, 0.0, 0.0, {});
  EXPECT_EQ(from_map.allowed(0.0), from_grid.allowed(0.0));
  EXPECT_FALSE(allowedAt(from_map.allowed(0.0), 8, 4));
  EXPECT_THROW(from_map.setObstaclesFromLocalMap(cells, 255, 0.4, {}), std::invalid_argument);
  EXPECT_THROW(from_map.setObstaclesFromLocalMap(cells, 256, 0.0, {}), std::invalid_argument);
}

TEST(ActionMask, TheStopActionIsTheSlowestAndTheSmallestTurn) {
  ActionMasker masker(ActionMaskConfig{}, kLinear, kAngular);
  EXPECT_EQ(masker.stopLinear(), 0);
  EXPECT_EQ(masker.stopAngular(), 4);
  ActionMasker paper(ActionMaskConfig{}, {0.1, 0.2, 0.4}, {-1.0, -0.2, 0.1, 1.0});
  EXPECT_EQ(paper.stopLinear(), 0);
  EXPECT_EQ(paper.stopAngular(), 2);
}

TEST(ActionMask, ObstaclePointsKeepOnlyObstacleHeights) {
  const ActionMaskConfig config;
  std::vector<common::LidarPoint> points(3);
  points[0].x = 1.0F;  // a wall point 0.5 m above the ground (sensor 0.32 m up)
  points[0].z = 0.18F;
  points[1].x = 2.0F;  // the floor
  points[1].z = -0.32F;
  points[2].x = NAN;
  std::vector<float> xy;
  appendObstaclePoints(points, config.filter, 0.1, 0.0, 0.32, &xy);
  ASSERT_EQ(xy.size(), 2U);
  EXPECT_FLOAT_EQ(xy[0], 1.1F);
  EXPECT_FLOAT_EQ(xy[1], 0.0F);
}

TEST(ActionMask, BadConfigsAreRefusedWithTheField) {
  ActionMaskConfig config;
  config.map_radius = 0.0;
  EXPECT_NE(config.validate().find("map_radius"), std::string::npos);
  EXPECT_THROW(ActionMasker(config, kLinear, kAngular), std::invalid_argument);
  config = ActionMaskConfig{};
  config.cell_samples = 0;
  EXPECT_NE(config.validate().find("cell_samples"), std::string::npos);
  config = ActionMaskConfig{};
  config.min_lookahead = NAN;
  EXPECT_NE(config.validate().find("min_lookahead"), std::string::npos);
  config = ActionMaskConfig{};
  config.filter.linear_deceleration = -1.0;
  EXPECT_NE(config.validate().find("linear_deceleration"), std::string::npos);
  EXPECT_TRUE(ActionMaskConfig{}.validate().empty());
  EXPECT_THROW(ActionMasker(ActionMaskConfig{}, {}, kAngular), std::invalid_argument);
}

// A slot: walls 0.35 m to either side (inside the 0.42 m corner radius: no turn on the spot gets
// far) and one 0.13 m ahead of the front. The 5 cm margin masks every forward action; the bare
// footprint lets the slowest one through.
std::vector<float> slot() {
  std::vector<float> xy = wallAhead(0.305 + 0.13);
  for (double x = -1.0; x <= 0.43; x += 0.02) {
    for (const double y : {-0.35, 0.35}) {
      xy.push_back(static_cast<float>(x));
      xy.push_back(static_cast<float>(y));
    }
  }
  return xy;
}

bool drives(const std::vector<std::uint8_t>& mask) {
  for (std::size_t i = 1; i < kLinear.size(); ++i) {
    for (std::size_t j = 0; j < kAngular.size(); ++j) {
      if (allowedAt(mask, static_cast<int>(i), static_cast<int>(j))) return true;
    }
  }
  return false;
}

TEST(ActionMask, ATrappedRobotIsCheckedWithTheBareFootprint) {
  const ActionMaskConfig config;
  ActionMasker plain(config, kLinear, kAngular);
  ActionMasker relaxed(config, kLinear, kAngular);
  relaxed.relaxWhenTrapped(true);
  EXPECT_TRUE(relaxed.relaxesWhenTrapped());
  EXPECT_FALSE(plain.relaxesWhenTrapped());
  plain.setObstacles(slot());
  relaxed.setObstacles(slot());
  const std::vector<std::uint8_t> trapped = plain.allowed(0.0);
  EXPECT_FALSE(drives(trapped));
  const std::vector<std::uint8_t> freed = relaxed.allowed(0.0);
  // 0.2 and 0.4 m/s straight on need min_lookahead 0.1 m + a path step of the bare front free;
  // 0.6 m/s needs its stopping distance 0.15 m + a path step, more than 0.13 m.
  EXPECT_TRUE(allowedAt(freed, 1, 4));
  EXPECT_TRUE(allowedAt(freed, 2, 4));
  EXPECT_FALSE(allowedAt(freed, 3, 4));
  // The bare check allows everything the margin's did.
  for (std::size_t k = 0; k < trapped.size(); ++k) {
    if (trapped[k] != 0) {
      EXPECT_NE(freed[k], 0) << k;
    }
  }
  // Still rolling: no relaxation (the mask must stop it first).
  EXPECT_EQ(relaxed.allowed(0.2), plain.allowed(0.2));
  // Not trapped (an open slot): the same mask as without the rule.
  plain.setObstacles(wallAhead(1.0));
  relaxed.setObstacles(wallAhead(1.0));
  EXPECT_EQ(relaxed.allowed(0.0), plain.allowed(0.0));
  // A bad trapped margin names the field.
  ActionMaskConfig bad;
  bad.trapped_margin = 0.2;
  EXPECT_NE(bad.validate().find("trapped_margin"), std::string::npos);
  bad.trapped_margin = -0.01;
  EXPECT_NE(bad.validate().find("trapped_margin"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
