#include "lidar_active_slam/mapping/occupancy_grid.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace lidar_active_slam::mapping {
namespace {

TEST(CellEntropy, BinaryEntropyInBits) {
  EXPECT_DOUBLE_EQ(binaryEntropyBits(0.5), 1.0);
  EXPECT_DOUBLE_EQ(binaryEntropyBits(0.0), 0.0);
  EXPECT_DOUBLE_EQ(binaryEntropyBits(1.0), 0.0);
  EXPECT_NEAR(binaryEntropyBits(0.25), 0.811278124459, 1e-12);
  EXPECT_DOUBLE_EQ(binaryEntropyBits(0.3), binaryEntropyBits(0.7));
}

TEST(CellEntropy, TableMatchesTheFormula) {
  const CellInformationTable table(logOddsOf(0.12), logOddsOf(0.97));
  EXPECT_EQ(table.information(0.0F), 0);
  for (double p = 0.12; p <= 0.97; p += 0.01) {
    const double exact = 1.0 - binaryEntropyBits(p);
    const double looked_up = static_cast<double>(table.information(logOddsOf(p))) /
                             static_cast<double>(CellInformationTable::kInformationOne);
    EXPECT_NEAR(looked_up, exact, 1e-6) << "p = " << p;
  }
}

TEST(OccupancyGrid, HitsAndMissesAreClampedLogOdds) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  const CellIndex cell{3, -7};
  EXPECT_EQ(grid.state(cell), CellState::kUnknown);
  grid.update(cell, true);
  EXPECT_NEAR(grid.logOdds(cell), std::log(0.7 / 0.3), 1e-6);
  EXPECT_EQ(grid.state(cell), CellState::kOccupied);
  for (int i = 0; i < 50; ++i) grid.update(cell, true);
  EXPECT_NEAR(probabilityOf(grid.logOdds(cell)), 0.97, 1e-6);
  for (int i = 0; i < 50; ++i) grid.update(cell, false);
  EXPECT_NEAR(probabilityOf(grid.logOdds(cell)), 0.12, 1e-6);
  EXPECT_EQ(grid.state(cell), CellState::kFree);
  EXPECT_EQ(grid.state({4, -7}), CellState::kUnknown);
}

TEST(OccupancyGrid, TilesGrowInAllFourDirections) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  const CellIndex cells[] = {{0, 0}, {5000, 0}, {-5000, 0}, {0, 5000}, {0, -5000}, {-1, -1}};
  for (const CellIndex& c : cells) grid.update(c, true);
  EXPECT_EQ(grid.tileCount(), 6U);  // (-1, -1) is in tile (-1, -1), not (0, 0)
  CellIndex min_cell;
  CellIndex max_cell;
  ASSERT_TRUE(grid.bounds(&min_cell, &max_cell));
  EXPECT_LE(min_cell.x, -5000);
  EXPECT_GE(max_cell.x, 5000);
  EXPECT_LE(min_cell.y, -5000);
  EXPECT_GE(max_cell.y, 5000);
  for (const CellIndex& c : cells) EXPECT_EQ(grid.state(c), CellState::kOccupied);
  EXPECT_EQ(grid.state({1, 0}), CellState::kUnknown);
  EXPECT_EQ(grid.state({-5000, 1}), CellState::kUnknown);
  // A 1 km square site visited only along two lines costs a few tiles, not 25 M cells.
  EXPECT_LT(grid.memoryBytes(), 6U * (sizeof(OccupancyGrid2D::Tile) + 2048U) + 4096U);
}

TEST(OccupancyGrid, IncrementalEntropyEqualsFullRecomputation) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> coordinate(-300, 300);
  std::bernoulli_distribution hit(0.3);
  std::uniform_real_distribution<float> log_odds(-3.0F, 4.0F);
  for (int i = 0; i < 200000; ++i) {
    const CellIndex cell{coordinate(rng), coordinate(rng)};
    if (i % 97 == 0) {
      grid.setLogOdds(cell, log_odds(rng));
    } else {
      grid.update(cell, hit(rng));
    }
  }
  EXPECT_EQ(grid.informationFixed(), grid.recomputeInformationFixed());
  EXPECT_EQ(grid.knownCells(), grid.recomputeKnownCells());
  // And against eq. 12 evaluated exactly in double precision.
  double exact = 0.0;
  grid.forEachTile([&exact](const OccupancyGrid2D::Tile& tile) {
    for (const float l : tile.log_odds) exact += 1.0 - binaryEntropyBits(probabilityOf(l));
  });
  EXPECT_NEAR(grid.informationBits(), exact, 1e-6 * exact);
}

TEST(OccupancyGrid, PooledLevelIsOccupiedThenFreeThenUnknown) {
  OccupancyGridConfig config;
  config.pooling = 4;
  OccupancyGrid2D grid(config);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coordinate(-100, 100);
  std::bernoulli_distribution hit(0.2);
  for (int i = 0; i < 50000; ++i) grid.update({coordinate(rng), coordinate(rng)}, hit(rng));
  for (int by = -26; by <= 26; ++by) {
    for (int bx = -26; bx <= 26; ++bx) {
      int occupied = 0;
      int free = 0;
      for (int y = by * 4; y < by * 4 + 4; ++y) {
        for (int x = bx * 4; x < bx * 4 + 4; ++x) {
          occupied += grid.state({x, y}) == CellState::kOccupied;
          free += grid.state({x, y}) == CellState::kFree;
        }
      }
      const CellState expected = occupied > 0 ? CellState::kOccupied
                                 : free > 0   ? CellState::kFree
                                              : CellState::kUnknown;
      ASSERT_EQ(grid.pooledState(bx, by), expected) << bx << ", " << by;
    }
  }
}

TEST(OccupancyGrid, ConfigErrorsNameTheField) {
  OccupancyGridConfig config;
  EXPECT_EQ(config.validate(), "");
  config.resolution = -1.0;
  EXPECT_NE(config.validate().find("resolution = -1"), std::string::npos);
  config = OccupancyGridConfig{};
  config.hit_probability = 0.4;
  EXPECT_NE(config.validate().find("hit_probability"), std::string::npos);
  config = OccupancyGridConfig{};
  config.free_threshold = 0.6;
  EXPECT_NE(config.validate().find("free_threshold"), std::string::npos);
  config = OccupancyGridConfig{};
  config.pooling = 3;
  EXPECT_NE(config.validate().find("pooling = 3"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
