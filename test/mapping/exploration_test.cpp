#include "lidar_active_slam/mapping/exploration.hpp"

#include <memory>

#include <gtest/gtest.h>

namespace lidar_active_slam::mapping {
namespace {

/// A w x h region of explorable cells from (x0, y0).
std::shared_ptr<ExplorableRegion> rectangle(int x0, int y0, int w, int h) {
  auto region = std::make_shared<ExplorableRegion>();
  region->min_x = x0;
  region->min_y = y0;
  region->width = w;
  region->height = h;
  region->cells.assign(static_cast<std::size_t>(w * h), 1);
  region->count = static_cast<std::size_t>(w * h);
  return region;
}

TEST(Exploration, ThreeStateEntropyCountsUnknownCells) {
  OccupancyGrid2D grid(OccupancyGridConfig{});  // 0.2 m cells
  // A 10 m x 10 m square observed once (2500 cells), 50 of them occupied.
  for (int y = 0; y < 50; ++y) {
    for (int x = 0; x < 50; ++x) grid.update({x, y}, y == 0);
  }
  const ExplorationStats stats = computeExploration(grid, 400.0);
  EXPECT_NEAR(stats.explored_area, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(stats.explorable_area, 400.0);
  EXPECT_NEAR(stats.explored_ratio, 0.25, 1e-12);
  // 10,000 cells in 400 m^2; each of the 2500 known ones holds nothing after one scan.
  EXPECT_NEAR(stats.entropy, 7500.0, 1e-9);
  EXPECT_NEAR(stats.unknown_area, 300.0, 1e-9);
}

TEST(Exploration, ANewCellGetsItsWholeCreditAtOnce) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  const double before = computeExploration(grid, 100.0).entropy;
  grid.update({0, 0}, false);
  const double after_one = computeExploration(grid, 100.0).entropy;
  EXPECT_DOUBLE_EQ(before - after_one, 1.0);  // binary entropy gave 0.03 bit here
  for (int i = 0; i < 5; ++i) grid.update({0, 0}, false);
  EXPECT_DOUBLE_EQ(computeExploration(grid, 100.0).entropy, after_one);  // no credit spread
}

TEST(Exploration, WithoutRegionRatioIsClampedAndUnknownAreaGivesZero) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  for (int x = 0; x < 100; ++x) grid.update({x, 0}, false);  // 4 m^2
  EXPECT_DOUBLE_EQ(computeExploration(grid, 2.0).explored_ratio, 1.0);
  EXPECT_DOUBLE_EQ(computeExploration(grid, 2.0).entropy, 0.0);
  EXPECT_DOUBLE_EQ(computeExploration(grid, 10.0).entropy, 150.0);
  const ExplorationStats unknown = computeExploration(grid, 0.0);
  EXPECT_DOUBLE_EQ(unknown.explored_ratio, 0.0);
  EXPECT_NEAR(unknown.explored_area, 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(unknown.entropy, -100.0);
}

TEST(Exploration, RegionCountsOnlyKnownCellsInsideIt) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  grid.setExplorableRegion(rectangle(0, 0, 10, 10));  // 100 cells = 4 m^2
  // 20 x 20 cells known, a quarter of them inside the region, plus far-away cells (seen through a
  // window, say): before the fix all 400 + 1000 counted against the 4 m^2 and rho read 1.
  for (int y = -5; y < 15; ++y) {
    for (int x = -5; x < 15; ++x) grid.update({x, y}, false);
  }
  for (int x = 1000; x < 2000; ++x) grid.update({x, 0}, x % 2 == 0);
  ExplorationStats stats = computeExploration(grid, 4.0);
  EXPECT_NEAR(stats.explorable_area, 4.0, 1e-12);
  EXPECT_NEAR(stats.explored_area, 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(stats.explored_ratio, 1.0);
  grid.clear();
  for (int y = 0; y < 10; ++y) grid.update({y, y}, y == 3);  // the diagonal: 10 of 100
  grid.update({-1, 3}, false);                               // outside
  stats = computeExploration(grid, 4.0);
  EXPECT_DOUBLE_EQ(stats.explored_ratio, 0.1);
  EXPECT_DOUBLE_EQ(stats.entropy, 90.0);
  EXPECT_EQ(grid.knownExplorableCells(), grid.recomputeKnownExplorableCells());
}

TEST(Exploration, RegionSetAfterMappingRecounts) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  for (int x = 0; x < 20; ++x) grid.update({x, 0}, false);
  auto region = rectangle(0, 0, 10, 1);
  region->cells[3] = 0;
  region->count = 9;
  grid.setExplorableRegion(region);
  EXPECT_EQ(grid.knownExplorableCells(), 9U);
  EXPECT_DOUBLE_EQ(computeExploration(grid, 0.0).explored_ratio, 1.0);
  // A known cell that turns unknown again leaves the count.
  grid.setLogOdds({5, 0}, 0.0F);
  EXPECT_EQ(grid.knownExplorableCells(), 8U);
  EXPECT_EQ(grid.recomputeKnownExplorableCells(), 8U);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
