// The guide of a card with `inputs.map.guide: frontier_path`: the path drawn into the local map
// by known answers, and the explorer behind it planning on a small map.
#include "lidar_active_slam/exploration/frontier_guide.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lidar_active_slam/nn/model_card.hpp"

namespace lidar_active_slam::exploration {
namespace {

mapping::LocalMap blankMap(int size, double resolution, float value) {
  mapping::LocalMap map;
  map.size = size;
  map.resolution = resolution;
  map.cells.assign(static_cast<std::size_t>(size) * size, value);
  return map;
}

int countGuide(const mapping::LocalMap& map) {
  int n = 0;
  for (const float v : map.cells) n += v == nn::kGuidePathValue ? 1 : 0;
  return n;
}

TEST(DrawGuidePath, AStraightPathAheadFillsTheCentreColumnOfBlocksUpToItsEnd) {
  // 16 x 16 cells of 0.5 m, blocks of 4 (2 m): the robot at the centre looking along +y; a path
  // 3.5 m straight ahead. Ahead = rows above the centre; left of the robot = low columns.
  mapping::LocalMap map = blankMap(16, 0.5, 0.0F);
  const Pose2D pose{10.0, -3.0, M_PI / 2};
  drawGuidePath({{10.0, -3.0}, {10.0, -1.0}, {10.0, 0.5}}, pose, 4, &map);
  // Forward 0..3.5 m: rows 8 - f / 0.5, i.e. rows 1..8 -> block rows 0, 1, 2; lateral 0 sits on
  // the column boundary 8 (left of 0 is column 7, at 0 exactly column 8): block column 2.
  for (int r = 0; r < 16; ++r) {
    for (int c = 0; c < 16; ++c) {
      const bool on = r / 4 <= 2 && c / 4 == 2;
      EXPECT_EQ(map.at(r, c) == nn::kGuidePathValue, on) << "cell " << r << ", " << c;
    }
  }
}

TEST(DrawGuidePath, OccupiedCellsStayAndThePathBehindTheRobotIsNotDrawn) {
  mapping::LocalMap map = blankMap(16, 0.5, 0.5F);
  map.cells[static_cast<std::size_t>(2 * 16 + 9)] = 1.0F;  // an occupied cell in a path block
  // The path started 3 m behind the robot (heading +x), passes it, and goes 3 m ahead.
  const Pose2D pose{0.0, 0.0, 0.0};
  drawGuidePath({{-3.0, 0.0}, {-1.5, 0.0}, {0.0, 0.0}, {1.5, 0.0}, {3.0, 0.0}}, pose, 4, &map);
  EXPECT_EQ(map.at(2, 9), 1.0F);
  for (int r = 12; r < 16; ++r) {
    for (int c = 0; c < 16; ++c) EXPECT_NE(map.at(r, c), nn::kGuidePathValue) << r << ", " << c;
  }
  // Ahead: rows 2..8 (f up to 3 m) -> block rows 0..2 in block column 2, minus the occupied cell.
  EXPECT_EQ(countGuide(map), 3 * 16 - 1);
}

TEST(DrawGuidePath, NothingForAnEmptyPathOrABlockThatDoesNotDivideTheMap) {
  mapping::LocalMap map = blankMap(16, 0.5, 0.0F);
  drawGuidePath({}, Pose2D{}, 4, &map);
  EXPECT_EQ(countGuide(map), 0);
  drawGuidePath({{0.0, 0.0}, {2.0, 0.0}}, Pose2D{}, 5, &map);
  EXPECT_EQ(countGuide(map), 0);
  // Beyond the map: clipped, not wrapped.
  drawGuidePath({{0.0, 0.0}, {40.0, 0.0}}, Pose2D{}, 1, &map);
  EXPECT_EQ(countGuide(map), 9);  // rows 0..8 of column 8
}

TEST(DrawGuideBearing, MarksTheColumnsTowardsThePathBetweenNearAndFarAlongIt) {
  // The sensor at (1, 1) looking along +y; the path runs 5 m along +x from it: 90 degrees to the
  // right, azimuth -pi/2, column floor(0.5 (1 + 0.5) 256) = 192, and its neighbours.
  std::vector<float> row(256, 80.0F);
  drawGuideBearing({{1.0, 1.0}, {6.0, 1.0}}, Pose2D{1.0, 1.0, M_PI / 2}, -80.0F, 256, row.data());
  for (int c = 0; c < 256; ++c) EXPECT_EQ(row[c] == -80.0F, c >= 191 && c <= 193) << c;
  // A path that turns left after 1 m: its points 0.8-1 m along lie straight ahead (azimuth 0,
  // column 128), the later ones up to 3 m ahead-left, the last at atan2(2, 1) = 63.4 deg
  // (column floor(0.5 (1 - 1.107 / pi) 256) = 82); each with its two neighbours.
  std::vector<float> turn(256, 80.0F);
  drawGuideBearing({{1.0, 0.0}, {1.0, 4.0}}, Pose2D{0.0, 0.0, 0.0}, -80.0F, 256, turn.data());
  int first = 256;
  int last = -1;
  for (int c = 0; c < 256; ++c) {
    if (turn[c] != -80.0F) continue;
    first = std::min(first, c);
    last = std::max(last, c);
  }
  EXPECT_EQ(first, 81);
  EXPECT_EQ(last, 129);
  // Column wrap-around at the back, an empty path and a path shorter than `near` draw nothing
  // outside the row.
  std::vector<float> back(256, 80.0F);
  drawGuideBearing({{0.0, 0.0}, {-3.0, 0.0}}, Pose2D{}, -80.0F, 256, back.data());
  EXPECT_EQ(back[0], -80.0F);
  EXPECT_EQ(back[1], -80.0F);
  EXPECT_EQ(back[255], -80.0F);
  std::vector<float> none(256, 80.0F);
  drawGuideBearing({}, Pose2D{}, -80.0F, 256, none.data());
  drawGuideBearing({{0.0, 0.0}, {0.5, 0.0}}, Pose2D{}, -80.0F, 256, none.data());
  for (const float v : none) EXPECT_EQ(v, 80.0F);
}

/// A 0.2 m grid that knows a free 6 x 6 m room around the origin, walled but for its east side,
/// beyond which nothing is known.
void knowRoom(mapping::OccupancyGrid2D* grid) {
  for (double x = -3.0; x <= 3.0; x += 0.1) {
    for (double y = -3.0; y <= 3.0; y += 0.1) {
      const bool wall = std::abs(y) > 2.8 || x < -2.8;
      grid->setLogOdds(grid->cellOf(x, y), wall ? 3.0F : -3.0F);
    }
  }
}

TEST(FrontierGuide, PlansToTheOpenSideAndDrawsThePathThere) {
  FrontierGuide guide{FrontierExplorerConfig{}};
  mapping::OccupancyGrid2D grid{mapping::OccupancyGridConfig{}};
  knowRoom(&grid);
  const Pose2D pose{0.0, 0.0, 0.0};
  const ExplorerDecision& d = guide.update(0.0, pose, grid, nullptr, {});
  ASSERT_TRUE(guide.explorer().plan().found) << guide.explorer().plan().reason;
  EXPECT_GT(guide.explorer().plan().goal.x, 2.5);  // the frontier is the open east side
  EXPECT_NE(d.state, ExplorerState::kDone);
  mapping::LocalMap map = blankMap(64, 0.2, 0.0F);
  guide.draw(pose, 4, &map);
  // The east is ahead: path blocks only in the upper half of the map and in the block row the
  // robot stands on (rows 32-35: forward 0 falls on row 32).
  int ahead = 0;
  int behind = 0;
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) {
      if (map.at(r, c) != nn::kGuidePathValue) continue;
      if (r < 32) ++ahead;
      if (r >= 36) ++behind;
    }
  }
  EXPECT_GT(ahead, 16);
  EXPECT_EQ(behind, 0);
  guide.reset();
  mapping::LocalMap after = blankMap(64, 0.2, 0.0F);
  guide.draw(pose, 4, &after);
  EXPECT_EQ(countGuide(after), 0);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
