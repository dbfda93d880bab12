// Ground-truth occupancy and explorable area.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "box_room_world.hpp"
#include "lidar_active_slam/common/map_server_io.hpp"
#include "lidar_active_slam/sim/grid_visibility.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"

namespace lidar_active_slam::sim {
namespace {

TEST(GroundTruthMap, ABoxRoomIsItsInteriorAndWalls) {
  const common::BoxRoom room{-4.0, 4.0, -3.0, 3.0, 2.5};
  const auto world = testing::boxRoomWorld(room);
  GroundTruthMapConfig config;
  config.resolution = 0.1;
  const GroundTruthMap map = computeGroundTruthMap(*world, Pose2{0.0, 0.0, 0.0}, config);
  EXPECT_EQ(map.occupancyAt(0.0, 0.0), 0);
  EXPECT_EQ(map.occupancyAt(3.85, 0.0), 0);
  EXPECT_EQ(map.occupancyAt(4.2, 0.0), 100) << "inside the east wall";
  EXPECT_EQ(map.occupancyAt(0.0, -3.3), 100);
  // Floor and ceiling are outside the band, so the interior is free: 8 x 6 m, give or take the
  // half cell every obstacle is grown by.
  EXPECT_NEAR(map.explorableArea(), 48.0, 48.0 * 0.06);
  EXPECT_EQ(map.explorableAt(0.0, 0.0), 0);
  EXPECT_EQ(map.explorableAt(5.0, 0.0), -1) << "beyond the wall";
}

TEST(GroundTruthMap, ClosedRoomsAndHollowsAreNotExplorable) {
  World world;
  world.addGroundPlane();
  // A 10 x 10 m yard, with a closed 2 x 2 m shed inside and a table whose top is above the band.
  world.addBox("n", 0.0, 5.0, 0.0, 10.2, 0.2, 2.0);
  world.addBox("s", 0.0, -5.0, 0.0, 10.2, 0.2, 2.0);
  world.addBox("e", 5.0, 0.0, 0.0, 0.2, 10.2, 2.0);
  world.addBox("w", -5.0, 0.0, 0.0, 0.2, 10.2, 2.0);
  world.addBox("shed_n", 2.0, 3.0, 0.0, 2.2, 0.2, 2.0);
  world.addBox("shed_s", 2.0, 1.0, 0.0, 2.2, 0.2, 2.0);
  world.addBox("shed_e", 3.0, 2.0, 0.0, 0.2, 2.2, 2.0);
  world.addBox("shed_w", 1.0, 2.0, 0.0, 0.2, 2.2, 2.0);
  world.addBox("table_top", -2.0, -2.0, 0.0, 1.0, 1.0, 0.05, 0.7);
  GroundTruthMapConfig config;
  const GroundTruthMap map = computeGroundTruthMap(world, Pose2{-3.0, 3.0, 0.0}, config);
  EXPECT_EQ(map.explorableAt(2.0, 2.0), -1) << "inside the closed shed";
  EXPECT_EQ(map.occupancyAt(2.0, 2.0), 0) << "the shed's inside is free, just unreachable";
  EXPECT_EQ(map.occupancyAt(-2.0, -2.0), 0) << "the table top is above the band";
  EXPECT_EQ(map.explorableAt(-2.0, -2.0), 0);
  // The 9.8 x 9.8 m inside of the yard minus the shed's 2.2 x 2.2 m footprint, to the grid.
  EXPECT_NEAR(map.explorableArea(), 9.8 * 9.8 - 4.84, 1.5);
}

TEST(GroundTruthMap, SpaceSeenThroughASlitCountsAndSpaceHiddenBehindWallsDoesNot) {
  World world;
  // Two 10 x 5 m rooms, one above the other, split at y = 0 by a wall with a 0.3 m slit at x = 0:
  // the robot (0.3 m radius) cannot pass, the LiDAR sees through.
  world.addBox("n", 0.0, 5.1, 0.0, 10.4, 0.2, 2.0);
  world.addBox("s", 0.0, -5.1, 0.0, 10.4, 0.2, 2.0);
  world.addBox("e", 5.1, 0.0, 0.0, 0.2, 10.4, 2.0);
  world.addBox("w", -5.1, 0.0, 0.0, 0.2, 10.4, 2.0);
  world.addBox("split_w", -2.575, 0.0, 0.0, 4.85, 0.2, 2.0);
  world.addBox("split_e", 2.575, 0.0, 0.0, 4.85, 0.2, 2.0);
  // Dense viewpoints, so that some stand close enough to the slit to look through it steeply.
  GroundTruthMapConfig config;
  config.viewpoint_spacing = 0.5;
  config.visibility_rays = 720;
  const GroundTruthMap map = computeGroundTruthMap(world, Pose2{0.0, -3.0, 0.0}, config);
  EXPECT_EQ(map.explorableAt(0.0, -3.0), 0);
  EXPECT_EQ(map.explorableAt(0.0, 3.0), 0) << "straight through the slit";
  EXPECT_EQ(map.explorableAt(1.0, 4.5), 0) << "at a steep angle through the slit";
  EXPECT_EQ(map.explorableAt(4.5, 0.4), -1) << "just behind the wall, far to the side: hidden";
  EXPECT_EQ(map.explorableAt(-4.5, 0.4), -1);
}

TEST(GridVisibility, MatchesANaiveSampledRayWalk) {
  // A 60 x 40 grid with scattered blocks. The naive twin walks the same rays in steps of 0.001
  // cell; the traversal must mark the same cells (up to rays that graze a cell corner).
  const int width = 60;
  const int height = 40;
  std::vector<std::int8_t> blocked(width * height, 0);
  for (int i = 0; i < width * height; i += 7) blocked[static_cast<std::size_t>(i)] = (i % 3 == 0);
  const double x = 30.37;
  const double y = 20.61;
  blocked[20 * width + 30] = 0;
  const int rays = 500;
  const double range = 25.0;
  std::vector<std::uint8_t> visible(blocked.size(), 0);
  markVisibleCells(blocked, width, height, x, y, range, rays, &visible);
  std::vector<std::uint8_t> naive(blocked.size(), 0);
  for (int k = 0; k < rays; ++k) {
    const double angle = 2.0 * M_PI * k / rays;
    for (double s = 0.0; s <= range; s += 0.001) {
      const int c = static_cast<int>(std::floor(x + s * std::cos(angle)));
      const int r = static_cast<int>(std::floor(y + s * std::sin(angle)));
      if (c < 0 || r < 0 || c >= width || r >= height) break;
      naive[static_cast<std::size_t>(r) * width + c] = 1;
      if (blocked[static_cast<std::size_t>(r) * width + c]) break;
    }
  }
  int differ = 0;
  int marked = 0;
  for (std::size_t i = 0; i < visible.size(); ++i) {
    differ += visible[i] != naive[i];
    marked += visible[i];
  }
  EXPECT_GT(marked, 300);
  EXPECT_LE(differ, marked / 200) << differ << " of " << marked << " cells differ";
}

TEST(GroundTruthMap, ExportsMapServerMaps) {
  const auto world = testing::boxRoomWorld(common::BoxRoom{-2.0, 2.0, -1.0, 1.0, 2.0});
  const GroundTruthMap map = computeGroundTruthMap(*world, Pose2{}, GroundTruthMapConfig{});
  const std::string stem = ::testing::TempDir() + "ground_truth";
  writeGroundTruthMaps(map, stem);
  const common::MapServerMap occupancy = common::loadMapServer(stem + "_occupancy.yaml");
  const common::MapServerMap explorable = common::loadMapServer(stem + "_explorable.yaml");
  EXPECT_EQ(occupancy.width, map.width);
  EXPECT_EQ(explorable.height, map.height);
  EXPECT_EQ(occupancy.origin_x, map.origin_x);
  EXPECT_EQ(occupancy.origin_y, map.origin_y);
  // Cell for cell, both rasters row 0 at the bottom.
  std::size_t occupied = 0;
  std::size_t explorable_cells = 0;
  for (std::size_t i = 0; i < map.occupancy.size(); ++i) {
    const bool wall = map.occupancy[i] == 100;
    EXPECT_EQ(occupancy.cells[i] == common::CellState::kOccupied, wall) << i;
    occupied += wall;
    explorable_cells += explorable.cells[i] == common::CellState::kFree;
  }
  EXPECT_GT(occupied, 0U);
  EXPECT_EQ(explorable_cells, map.explorable_cells);
}

TEST(GroundTruthMap, CreatesTheStemsFolder) {
  const auto world = testing::boxRoomWorld(common::BoxRoom{-2.0, 2.0, -1.0, 1.0, 2.0});
  const GroundTruthMap map = computeGroundTruthMap(*world, Pose2{}, GroundTruthMapConfig{});
  const std::string folder = ::testing::TempDir() + "ground_truth_new_folder/inner";
  std::filesystem::remove_all(::testing::TempDir() + "ground_truth_new_folder");
  writeGroundTruthMaps(map, folder + "/world");
  EXPECT_TRUE(std::filesystem::is_regular_file(folder + "/world_occupancy.pgm"));
  EXPECT_TRUE(std::filesystem::is_regular_file(folder + "/world_explorable.yaml"));
}

TEST(GroundTruthMap, RefusesBadConfigs) {
  GroundTruthMapConfig config;
  config.band_high = 0.0;
  EXPECT_THROW(computeGroundTruthMap(World{}, Pose2{}, config), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::sim
