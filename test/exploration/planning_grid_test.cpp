#include "lidar_active_slam/exploration/planning_grid.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

CostmapConfig costmap() {
  CostmapConfig c;
  c.robot_radius = 0.3;
  c.inflation_radius = 0.8;
  c.inflation_cost = 50.0;
  return c;
}

// The plain twin of the incremental costs: the nearest occupied cell by brute force.
std::uint8_t naiveCost(const PlanningGrid& g, std::int32_t x, std::int32_t y) {
  double best = std::numeric_limits<double>::infinity();
  for (std::int32_t oy = g.originY(); oy < g.originY() + g.height(); ++oy) {
    for (std::int32_t ox = g.originX(); ox < g.originX() + g.width(); ++ox) {
      if (g.state(g.indexOf(ox, oy)) != PlanningGrid::kOccupied) continue;
      best = std::min(best, std::hypot(ox - x, oy - y) * g.resolution());
    }
  }
  const CostmapConfig& c = g.config();
  if (best <= c.robot_radius) return PlanningGrid::kLethal;
  if (best > c.inflation_radius) return 0;
  const double v =
      c.inflation_cost * (1.0 - (best - c.robot_radius) / (c.inflation_radius - c.robot_radius));
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 254L));
}

// A neighbour that is unknown and was never known (outside the window: never known).
bool naiveUnseen(const PlanningGrid& g, std::int32_t x, std::int32_t y) {
  if (!g.contains(x, y)) return true;
  return g.stateAt(x, y) == PlanningGrid::kUnknown && !g.seen(g.indexOf(x, y));
}

bool naiveFrontier(const PlanningGrid& g, std::int32_t x, std::int32_t y) {
  if (g.stateAt(x, y) != PlanningGrid::kFree) return false;
  return naiveUnseen(g, x + 1, y) || naiveUnseen(g, x - 1, y) || naiveUnseen(g, x, y + 1) ||
         naiveUnseen(g, x, y - 1);
}

void expectMatchesNaive(const PlanningGrid& g) {
  std::size_t frontiers = 0;
  std::size_t known = 0;
  for (std::int32_t y = g.originY(); y < g.originY() + g.height(); ++y) {
    for (std::int32_t x = g.originX(); x < g.originX() + g.width(); ++x) {
      const int i = g.indexOf(x, y);
      ASSERT_EQ(g.cost(i), naiveCost(g, x, y)) << x << ", " << y;
      ASSERT_EQ(g.frontier(i), naiveFrontier(g, x, y)) << x << ", " << y;
      frontiers += g.frontier(i) ? 1 : 0;
      known += g.state(i) != PlanningGrid::kUnknown ? 1 : 0;
    }
  }
  EXPECT_EQ(g.frontierCells(), frontiers);
  EXPECT_EQ(g.knownCells(), known);
  std::int64_t blocks = 0;
  for (const auto b : g.frontierBlocks()) blocks += b;
  EXPECT_EQ(static_cast<std::size_t>(blocks), frontiers);
}

TEST(PlanningGrid, FrontierIsTheRimOfTheKnownFreeSpace) {
  PlanningGrid g(0.2, costmap());
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) g.setState(x, y, PlanningGrid::kFree);
  }
  g.settle();
  EXPECT_EQ(g.frontierCells(), 36U);  // the border of a 10 x 10 square
  EXPECT_TRUE(g.frontier(g.indexOf(0, 5)));
  EXPECT_FALSE(g.frontier(g.indexOf(5, 5)));
  // A wall along one side: occupied cells are never frontiers, and the free cells behind it see
  // no unknown neighbour there.
  for (int y = 0; y < 10; ++y) g.setState(-1, y, PlanningGrid::kOccupied);
  g.settle();
  EXPECT_FALSE(g.frontier(g.indexOf(0, 5)));
  EXPECT_FALSE(g.frontier(g.indexOf(-1, 5)));
  expectMatchesNaive(g);
}

TEST(PlanningGrid, CellsKnownOnceAndUnknownAgainBorderNoFrontier) {
  // env-4: a person's trail (occupied, then cleared to unknown by the rays through it) and cells
  // flickering in clutter made frontiers that sent the robot back and forth; what was known once
  // hides nothing new.
  PlanningGrid g(0.2, costmap());
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) g.setState(x, y, PlanningGrid::kFree);
  }
  for (int y = -1; y <= 10; ++y) {  // a known rim around it
    for (const int x : {-1, 10}) g.setState(x, y, PlanningGrid::kOccupied);
  }
  for (int x = 0; x < 10; ++x) {
    g.setState(x, -1, PlanningGrid::kOccupied);
    g.setState(x, 10, PlanningGrid::kOccupied);
  }
  g.settle();
  EXPECT_EQ(g.frontierCells(), 0U);
  // The cell in the middle falls back to unknown (and a rim cell too): still no frontier.
  g.setState(5, 5, PlanningGrid::kUnknown);
  g.setState(10, 5, PlanningGrid::kUnknown);
  g.settle();
  EXPECT_TRUE(g.seen(g.indexOf(5, 5)));
  EXPECT_EQ(g.frontierCells(), 0U);
  expectMatchesNaive(g);
  // A cell never known next to the free space is a frontier.
  g.setState(10, 5, PlanningGrid::kFree);
  g.setState(11, 5, PlanningGrid::kFree);
  g.settle();
  EXPECT_TRUE(g.frontier(g.indexOf(11, 5)));  // its east neighbour was never known
  EXPECT_FALSE(g.frontier(g.indexOf(4, 5)));  // beside the cell known once
  expectMatchesNaive(g);
}

TEST(PlanningGrid, IncrementalUpdatesEqualTheNaiveTwinOnRandomMaps) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(-40, 90);
  std::uniform_int_distribution<int> kind(0, 9);
  PlanningGrid g(0.2, costmap());
  for (int round = 0; round < 6; ++round) {
    // Random rectangles of free space with random obstacles, in several batches (the window
    // grows across tiles, and cells turn from occupied to free and back).
    for (int r = 0; r < 6; ++r) {
      const int x0 = coord(rng);
      const int y0 = coord(rng);
      for (int y = y0; y < y0 + 12; ++y) {
        for (int x = x0; x < x0 + 15; ++x) {
          const int k = kind(rng);
          g.setState(x, y,
                     k == 0 ? PlanningGrid::kOccupied
                            : (k == 1 ? PlanningGrid::kUnknown : PlanningGrid::kFree));
        }
      }
    }
    g.settle();
    expectMatchesNaive(g);
  }
}

TEST(PlanningGrid, RefreshReadsTheMappingGridRectangleOnly) {
  mapping::OccupancyGridConfig config;
  mapping::OccupancyGrid2D grid(config);
  for (int i = 0; i < 5; ++i) {
    for (int x = 0; x < 20; ++x) grid.update({x, 3}, false);
    grid.update({10, 5}, true);
  }
  PlanningGrid g(0.2, costmap());
  g.refresh(grid, CellRect{0, 0, 9, 9});  // only half of the free row
  EXPECT_EQ(g.stateAt(5, 3), PlanningGrid::kFree);
  EXPECT_EQ(g.stateAt(15, 3), PlanningGrid::kUnknown);
  EXPECT_EQ(g.stateAt(10, 5), PlanningGrid::kUnknown);
  g.refreshAll(grid);
  EXPECT_EQ(g.stateAt(15, 3), PlanningGrid::kFree);
  EXPECT_EQ(g.stateAt(10, 5), PlanningGrid::kOccupied);
  EXPECT_EQ(g.cost(g.indexOf(10, 4)), PlanningGrid::kLethal);
  expectMatchesNaive(g);
}

TEST(PlanningGrid, PictureUpdatesReportWhatChanged) {
  PlanningGrid g(0.2, costmap());
  GridPicture p;
  p.width = 4;
  p.height = 3;
  p.resolution = 0.2;
  p.origin_x = -0.4;
  p.origin_y = 0.2;
  p.cells.assign(12, 0);
  p.cells[5] = 100;
  p.cells[6] = -1;
  CellRect changed = g.updateFromPicture(p);
  EXPECT_FALSE(changed.empty());
  EXPECT_EQ(g.stateAt(-2, 1), PlanningGrid::kFree);
  EXPECT_EQ(g.stateAt(-1, 2), PlanningGrid::kOccupied);
  EXPECT_EQ(g.stateAt(0, 2), PlanningGrid::kUnknown);
  changed = g.updateFromPicture(p);
  EXPECT_TRUE(changed.empty());
  p.cells[0] = 100;
  changed = g.updateFromPicture(p);
  EXPECT_EQ(changed.min_x, -2);
  EXPECT_EQ(changed.max_x, -2);
  EXPECT_EQ(changed.min_y, 1);
  expectMatchesNaive(g);
}

TEST(PlanningGrid, BadInputIsRefused) {
  EXPECT_THROW(PlanningGrid(0.0, costmap()), std::invalid_argument);
  CostmapConfig bad = costmap();
  bad.inflation_radius = 0.1;  // below robot_radius
  EXPECT_NE(bad.validate().find("inflation_radius"), std::string::npos);
  EXPECT_THROW(PlanningGrid(0.2, bad), std::invalid_argument);
  PlanningGrid g(0.2, costmap());
  GridPicture p;
  p.width = 2;
  p.height = 2;
  p.resolution = 0.1;
  p.cells.assign(4, 0);
  EXPECT_THROW(g.updateFromPicture(p), std::invalid_argument);  // resolution
  p.resolution = 0.2;
  p.cells.assign(3, 0);
  EXPECT_THROW(g.updateFromPicture(p), std::invalid_argument);  // size
  p.cells.assign(4, 0);
  p.origin_x = 0.05;
  EXPECT_THROW(g.updateFromPicture(p), std::invalid_argument);  // off the lattice
}

}  // namespace
}  // namespace lidar_active_slam::exploration
