// Ground-truth occupancy and explorable area.
#include <gtest/gtest.h>

#include "box_room_world.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/map_image_world.hpp"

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

TEST(GroundTruthMap, ExportsMapServerMaps) {
  const auto world = testing::boxRoomWorld(common::BoxRoom{-2.0, 2.0, -1.0, 1.0, 2.0});
  const GroundTruthMap map = computeGroundTruthMap(*world, Pose2{}, GroundTruthMapConfig{});
  const std::string stem = ::testing::TempDir() + "ground_truth";
  writeGroundTruthMaps(map, stem);
  const MapImage occupancy = loadMapImage(stem + "_occupancy.yaml");
  const MapImage explorable = loadMapImage(stem + "_explorable.yaml");
  EXPECT_EQ(occupancy.width, map.width);
  EXPECT_EQ(explorable.height, map.height);
  EXPECT_NEAR(occupancy.origin_x, map.origin_x, 1e-9);
  std::size_t occupied = 0;
  std::size_t occupied_cells = 0;
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      occupied += occupancy.occupied(c, r);
      occupied_cells +=
          map.occupancy[static_cast<std::size_t>(map.height - 1 - r) * map.width + c] == 100;
    }
  }
  EXPECT_EQ(occupied, occupied_cells);
}

TEST(GroundTruthMap, RefusesBadConfigs) {
  GroundTruthMapConfig config;
  config.band_high = 0.0;
  EXPECT_THROW(computeGroundTruthMap(World{}, Pose2{}, config), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::sim
