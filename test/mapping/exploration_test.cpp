#include "lidar_active_slam/mapping/exploration.hpp"

#include <gtest/gtest.h>

namespace lidar_active_slam::mapping {
namespace {

TEST(Exploration, KnownSquareGivesAreaRatioAndEntropy) {
  OccupancyGrid2D grid(OccupancyGridConfig{});  // 0.2 m cells
  // A 10 m x 10 m square observed free (2500 cells), 50 of them occupied.
  for (int y = 0; y < 50; ++y) {
    for (int x = 0; x < 50; ++x) grid.update({x, y}, y == 0);
  }
  const ExplorationStats stats = computeExploration(grid, 400.0);
  EXPECT_NEAR(stats.explored_area, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(stats.explorable_area, 400.0);
  EXPECT_NEAR(stats.explored_ratio, 0.25, 1e-12);
  // 10,000 cells in the explorable area, each one bit unless observed.
  const double expected =
      10000.0 - 2450.0 * (1.0 - binaryEntropyBits(0.4)) - 50.0 * (1.0 - binaryEntropyBits(0.7));
  EXPECT_NEAR(stats.entropy, expected, 1e-3);
  EXPECT_LT(stats.entropy, 10000.0);
}

TEST(Exploration, MoreObservationsLowerTheEntropy) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  grid.update({0, 0}, false);
  const double before = computeExploration(grid, 100.0).entropy;
  grid.update({0, 0}, false);
  grid.update({1, 0}, false);
  EXPECT_LT(computeExploration(grid, 100.0).entropy, before);
}

TEST(Exploration, RatioIsClampedAndUnknownAreaGivesZero) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  for (int x = 0; x < 100; ++x) grid.update({x, 0}, false);  // 4 m^2
  EXPECT_DOUBLE_EQ(computeExploration(grid, 2.0).explored_ratio, 1.0);
  // One miss leaves p = 0.4: the cells hold little information, so H stays near 2 m^2 of bits.
  EXPECT_NEAR(computeExploration(grid, 2.0).entropy, 50.0 - 100.0 * (1.0 - binaryEntropyBits(0.4)),
              1e-3);
  for (int i = 0; i < 20; ++i) {
    for (int x = 0; x < 100; ++x) grid.update({x, 0}, false);
  }
  // Clamped at p = 0.12 each cell holds 0.47 bit: 47 bits exceed the 25 cells of a 1 m^2 area.
  EXPECT_DOUBLE_EQ(computeExploration(grid, 1.0).entropy, 0.0);
  const ExplorationStats unknown = computeExploration(grid, 0.0);
  EXPECT_DOUBLE_EQ(unknown.explored_ratio, 0.0);
  EXPECT_NEAR(unknown.explored_area, 4.0, 1e-9);
  EXPECT_LT(unknown.entropy, 0.0);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
