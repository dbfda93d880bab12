#include "lidar_active_slam/exploration/map_picture.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace lidar_active_slam::exploration {
namespace {

GridPicture threeByTwo() {
  // Row 0 (y in [0, 1)): unknown, free, occupied; row 1 (y in [1, 2)): free, occupied, unknown.
  GridPicture grid;
  grid.width = 3;
  grid.height = 2;
  grid.resolution = 1.0;
  grid.cells = {-1, 0, 100, 10, 65, -1};
  return grid;
}

TEST(MapPicture, CellsKeepTheirMeaningAndNorthIsUp) {
  const cv::Mat picture = drawExplorationMap(threeByTwo(), {}, {});
  ASSERT_EQ(picture.rows, 2);
  ASSERT_EQ(picture.cols, 3);
  // Image row 1 is grid row 0.
  EXPECT_EQ(picture.at<cv::Vec3b>(1, 0), cv::Vec3b(128, 128, 128));
  EXPECT_EQ(picture.at<cv::Vec3b>(1, 1), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(picture.at<cv::Vec3b>(1, 2), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(picture.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(picture.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
}

TEST(MapPicture, ConvertsToTheTrinaryMapAndBack) {
  const GridPicture grid = threeByTwo();
  const mapping::MapServerMap m = toMapServerMap(grid, 60);
  ASSERT_EQ(m.cells.size(), 6U);
  using mapping::CellState;
  const CellState want[] = {CellState::kUnknown, CellState::kFree,     CellState::kOccupied,
                            CellState::kFree,    CellState::kOccupied, CellState::kUnknown};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(m.cells[i], want[i]) << i;
  // 65 % is free under a threshold of 70 %.
  EXPECT_EQ(toMapServerMap(grid, 70).cells[4], CellState::kFree);
  const GridPicture back = toGridPicture(m);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_DOUBLE_EQ(back.resolution, 1.0);
  const std::vector<std::int8_t> cells = {-1, 0, 100, 0, 100, -1};
  EXPECT_EQ(back.cells, cells);
}

TEST(MapPicture, PathIsDrawnWhereTheRobotWent) {
  GridPicture grid;
  grid.width = 40;
  grid.height = 20;
  grid.resolution = 0.5;
  grid.origin_x = -10.0;
  grid.origin_y = -5.0;
  grid.cells.assign(800, 0);
  const cv::Mat picture = drawExplorationMap(grid, {{0, -8.0, 0.0}, {1, 8.0, 0.0}}, {});
  // y = 0 is grid row 10, image row 9; x = 0 is column 20. The line is red (BGR).
  EXPECT_EQ(picture.at<cv::Vec3b>(9, 20), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(picture.at<cv::Vec3b>(2, 20), cv::Vec3b(255, 255, 255));
}

TEST(MapPicture, BadGridIsRefused) {
  GridPicture grid = threeByTwo();
  grid.cells.pop_back();
  EXPECT_THROW(drawExplorationMap(grid, {}, {}), std::invalid_argument);
  grid = threeByTwo();
  grid.resolution = 0.0;
  EXPECT_THROW(drawExplorationMap(grid, {}, {}), std::invalid_argument);
  EXPECT_THROW(writePng(drawExplorationMap(threeByTwo(), {}, {}), "/nonexistent-dir/map.png"),
               std::runtime_error);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
