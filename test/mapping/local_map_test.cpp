#include "lidar_active_slam/mapping/local_map.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace lidar_active_slam::mapping {
namespace {

void markDisc(OccupancyGrid2D* grid, double x, double y, double radius, bool hit) {
  for (double dy = -radius; dy <= radius; dy += 0.1) {
    for (double dx = -radius; dx <= radius; dx += 0.1) {
      if (dx * dx + dy * dy <= radius * radius) grid->update(grid->cellOf(x + dx, y + dy), hit);
    }
  }
}

TEST(LocalMap, EmptyGridIsUnknownEverywhere) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  LocalMap map;
  extractLocalMap(grid, {3.0, -2.0, 0.0, 1.0}, LocalMapConfig{}, &map);
  ASSERT_EQ(map.size, 256);
  ASSERT_EQ(map.cells.size(), 65536U);
  for (const float v : map.cells) ASSERT_EQ(v, kLocalMapUnknown);
}

TEST(LocalMap, AnObstacleAheadIsAtTheTopCentreWhateverTheHeading) {
  for (const double yaw : {0.0, 0.7, M_PI / 2.0, M_PI, -2.0, 3.0}) {
    OccupancyGrid2D grid(OccupancyGridConfig{});
    const RobotPose robot{12.3, -4.1, 0.0, yaw};
    // Free ground around the robot, an obstacle 10 m ahead and one 8 m to its left.
    markDisc(&grid, robot.x, robot.y, 3.0, false);
    markDisc(&grid, robot.x + 10.0 * std::cos(yaw), robot.y + 10.0 * std::sin(yaw), 0.5, true);
    markDisc(&grid, robot.x - 8.0 * std::sin(yaw), robot.y + 8.0 * std::cos(yaw), 0.5, true);
    LocalMap map;
    extractLocalMap(grid, robot, LocalMapConfig{}, &map);
    // 10 m ahead = 25 pixels above the centre (rows 127/128 straddle the robot).
    EXPECT_EQ(map.at(128 - 25, 127), kLocalMapOccupied) << "yaw " << yaw;
    EXPECT_EQ(map.at(128 - 25, 128), kLocalMapOccupied) << "yaw " << yaw;
    // 8 m to the left = 20 pixels left of the centre columns.
    EXPECT_EQ(map.at(127, 128 - 20), kLocalMapOccupied) << "yaw " << yaw;
    EXPECT_EQ(map.at(127, 127 + 20), kLocalMapUnknown) << "yaw " << yaw;
    EXPECT_EQ(map.at(128 + 25, 127), kLocalMapUnknown) << "yaw " << yaw;
    EXPECT_EQ(map.at(127, 127), kLocalMapFree) << "yaw " << yaw;
    EXPECT_EQ(map.at(128, 128), kLocalMapFree) << "yaw " << yaw;
    EXPECT_EQ(map.at(0, 0), kLocalMapUnknown) << "yaw " << yaw;
  }
}

TEST(LocalMap, FastExtractionEqualsTheReference) {
  OccupancyGrid2D grid(OccupancyGridConfig{});
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coordinate(-400, 400);
  std::bernoulli_distribution hit(0.3);
  for (int i = 0; i < 300000; ++i) grid.update({coordinate(rng), coordinate(rng)}, hit(rng));
  std::uniform_real_distribution<double> position(-60.0, 60.0);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  for (int trial = 0; trial < 10; ++trial) {
    const RobotPose robot{position(rng), position(rng), 0.0, heading(rng)};
    LocalMap fast;
    LocalMap reference;
    extractLocalMap(grid, robot, LocalMapConfig{}, &fast);
    extractLocalMapReference(grid, robot, LocalMapConfig{}, &reference);
    ASSERT_EQ(fast.cells, reference.cells) << "trial " << trial;
  }
}

TEST(LocalMap, FastExtractionEqualsTheReferenceForEveryPoolingSizeAndHeading) {
  // The fast path's chunks (64 pixels), its bisection of tile runs and its word-wise scan of the
  // pooled bytes against the plain twin: poolings 1 to 8, sizes that are not a multiple of the
  // chunk, pixels smaller and larger than a block, axis-aligned and oblique headings.
  std::mt19937 rng(23);
  std::uniform_int_distribution<int> coordinate(-300, 300);
  std::bernoulli_distribution hit(0.25);
  std::uniform_real_distribution<double> position(-40.0, 40.0);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  for (const int pooling : {1, 2, 4, 8}) {
    OccupancyGridConfig grid_config;
    grid_config.pooling = pooling;
    OccupancyGrid2D grid(grid_config);
    for (int i = 0; i < 120000; ++i) grid.update({coordinate(rng), coordinate(rng)}, hit(rng));
    for (const int size : {2, 64, 100, 256}) {
      for (const double resolution : {0.25, 0.4, 1.6}) {
        LocalMapConfig config;
        config.size = size;
        config.resolution = resolution;
        for (const double yaw : {0.0, M_PI / 2.0, -M_PI, heading(rng), heading(rng)}) {
          const RobotPose robot{position(rng), position(rng), 0.0, yaw};
          LocalMap fast;
          LocalMap reference;
          extractLocalMap(grid, robot, config, &fast);
          extractLocalMapReference(grid, robot, config, &reference);
          ASSERT_EQ(fast.cells, reference.cells) << "pooling " << pooling << " size " << size
                                                 << " resolution " << resolution << " yaw " << yaw;
        }
      }
    }
  }
}

TEST(LocalMap, FastExtractionEqualsTheReferenceAtTheEdgesOfASmallMap) {
  // A mapped patch smaller than the local map, the robot inside, beside and far from it: the fast
  // path looks up only the columns of a row that can reach an allocated tile and fills the rest
  // unknown; every heading, axis-aligned ones included (a column step of zero in x or y).
  std::mt19937 rng(41);
  std::uniform_int_distribution<int> cell_x(-120, 180);
  std::uniform_int_distribution<int> cell_y(-60, 20);
  std::bernoulli_distribution hit(0.3);
  std::uniform_real_distribution<double> position(-70.0, 70.0);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  for (const int pooling : {1, 4}) {
    OccupancyGridConfig grid_config;
    grid_config.pooling = pooling;
    OccupancyGrid2D grid(grid_config);
    for (int i = 0; i < 40000; ++i) grid.update({cell_x(rng), cell_y(rng)}, hit(rng));
    for (const int size : {256, 100}) {
      for (const double resolution : {0.4, 0.25}) {
        LocalMapConfig config;
        config.size = size;
        config.resolution = resolution;
        for (int trial = 0; trial < 24; ++trial) {
          const double yaw = trial < 8 ? trial * M_PI / 4.0 - M_PI : heading(rng);
          const RobotPose robot{position(rng), position(rng), 0.0, yaw};
          LocalMap fast;
          LocalMap reference;
          extractLocalMap(grid, robot, config, &fast);
          extractLocalMapReference(grid, robot, config, &reference);
          ASSERT_EQ(fast.cells, reference.cells)
              << "pooling " << pooling << " size " << size << " resolution " << resolution
              << " pose " << robot.x << " " << robot.y << " " << yaw;
        }
      }
    }
  }
}

TEST(LocalMap, EverySingleBlockObstacleShowsAtObliqueHeadings) {
  // One occupied 0.2 m cell (one 0.4 m block) at a time, on free ground, at 20-45 deg: sampling
  // pixel centres alone lost 8-17 % of them.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> offset(-50.0, 50.0);
  for (const double degrees : {20.0, 30.0, 37.0, 45.0}) {
    const RobotPose robot{0.37, -0.21, 0.0, degrees * M_PI / 180.0};
    int missing = 0;
    for (int trial = 0; trial < 200; ++trial) {
      OccupancyGrid2D grid(OccupancyGridConfig{});
      // Anywhere inside the map (robot frame), placed in the world.
      const double forward = offset(rng);
      const double left = offset(rng);
      const double x = robot.x + forward * std::cos(robot.yaw) - left * std::sin(robot.yaw);
      const double y = robot.y + forward * std::sin(robot.yaw) + left * std::cos(robot.yaw);
      markDisc(&grid, x, y, 1.0, false);
      grid.setLogOdds(grid.cellOf(x, y), 4.0F);
      LocalMap map;
      extractLocalMap(grid, robot, LocalMapConfig{}, &map);
      int occupied = 0;
      for (const float v : map.cells) occupied += v == kLocalMapOccupied;
      missing += occupied == 0;
      ASSERT_LE(occupied, 2) << "the pixel sampling the block and the one under its centre";
    }
    EXPECT_EQ(missing, 0) << degrees << " deg";
  }
}

TEST(LocalMap, CellEncodingIsFreeZeroUnknownHalfOccupiedOne) {
  EXPECT_EQ(localMapValue(CellState::kFree), 0.0F);
  EXPECT_EQ(localMapValue(CellState::kUnknown), 0.5F);
  EXPECT_EQ(localMapValue(CellState::kOccupied), 1.0F);
  LocalMapConfig config;
  EXPECT_EQ(config.validate(), "");
  config.size = 255;
  EXPECT_NE(config.validate().find("size = 255"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::mapping
