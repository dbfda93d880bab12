// map_server maps as worlds: occupied cells extruded into merged walls. (Reading and writing the
// files is common::loadMapServer / saveMapServer, tested in test/common/map_server_io_test.cpp.)
#include <gtest/gtest.h>

#include <fstream>

#include "lidar_active_slam/sim/collision_world.hpp"
#include "lidar_active_slam/sim/map_image_world.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"

namespace lidar_active_slam::sim {
namespace {

/// A 40 x 30 map at 0.1 m: a closed 4 x 3 m room (walls one pixel thick) with a 0.5 x 0.3 m
/// pillar inside; grey pixels (unknown) must not become walls.
std::string writeRoomMap(const std::string& name, const std::string& extra_yaml = "") {
  const int width = 40;
  const int height = 30;
  std::vector<std::uint8_t> pixels(width * height, 254);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      if (r == 0 || c == 0 || r == height - 1 || c == width - 1) pixels[r * width + c] = 0;
      if (r >= 10 && r < 13 && c >= 20 && c < 25) pixels[r * width + c] = 0;
      if (r >= 20 && r < 25 && c >= 5 && c < 8) pixels[r * width + c] = 205;
    }
  }
  const std::string dir = ::testing::TempDir();
  std::ofstream pgm(dir + name + ".pgm", std::ios::binary);
  pgm << "P5\n# a test map\n" << width << " " << height << "\n255\n";
  pgm.write(reinterpret_cast<const char*>(pixels.data()),
            static_cast<std::streamsize>(pixels.size()));
  pgm.close();
  std::ofstream yaml(dir + name + ".yaml");
  yaml << "image: " << name << ".pgm\nresolution: 0.1\norigin: [-2.0, -1.0, 0.0]\n"
       << "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
       << (extra_yaml.empty() ? "negate: 0\n" : extra_yaml);
  return dir + name + ".yaml";
}

TEST(MapImageWorld, ReadsTheYamlAndTheImage) {
  const common::MapServerMap map = common::loadMapServer(writeRoomMap("room"));
  EXPECT_EQ(map.width, 40);
  EXPECT_EQ(map.height, 30);
  EXPECT_DOUBLE_EQ(map.resolution, 0.1);
  EXPECT_DOUBLE_EQ(map.origin_x, -2.0);
  // Image row r is map row 29 - r.
  EXPECT_EQ(map.at(0, 29), common::CellState::kOccupied);
  EXPECT_EQ(map.at(22, 18), common::CellState::kOccupied);
  EXPECT_EQ(map.at(6, 7), common::CellState::kUnknown) << "grey is unknown";
  EXPECT_EQ(map.at(10, 19), common::CellState::kFree);
}

TEST(MapImageWorld, ExtrudesOccupiedPixelsIntoMergedWalls) {
  const World world = extrudeMapImage(common::loadMapServer(writeRoomMap("room2")), 2.0);
  // Top row, bottom row, left and right columns (between them) and the pillar: 5 rectangles.
  EXPECT_EQ(world.count(ShapeType::kBox), 5U);
  EXPECT_EQ(world.count(ShapeType::kPlane), 1U);
  double area = 0.0;
  for (const WorldShape& shape : world.shapes) {
    if (shape.type != ShapeType::kBox) continue;
    EXPECT_DOUBLE_EQ(shape.size.z(), 2.0);
    EXPECT_NEAR(shape.pose.translation().z(), 1.0, 1e-12);
    area += shape.size.x() * shape.size.y();
  }
  // Occupied pixels: 2 * 40 + 2 * 28 + 15 = 151, at 0.01 m^2 each.
  EXPECT_NEAR(area, 1.51, 1e-9);
  // The pillar covers pixel columns 20..24 and rows 10..12: x in [0, 0.5], y in [0.7, 1.0].
  RayScene scene(world, 32);
  EXPECT_NEAR(scene.cast({-1.0F, 0.85F, 1.0F}, {1, 0, 0}, 0.0F, 10.0F), 1.0F, 1e-5F);
  EXPECT_NEAR(scene.cast({0.25F, 0.0F, 1.0F}, {0, 1, 0}, 0.0F, 10.0F), 0.7F, 1e-5F);
  // The outer wall's inner face: column 39 starts at x = -2 + 3.9.
  EXPECT_NEAR(scene.cast({1.0F, 0.0F, 1.0F}, {1, 0, 0}, 0.0F, 10.0F), 0.9F, 1e-5F);
  // The top row (image row 0) is the world's +y end: y = -1 + 2.9 .. 3.0.
  EXPECT_NEAR(scene.cast({-1.0F, 0.0F, 1.0F}, {0, 1, 0}, 0.0F, 10.0F), 1.9F, 1e-5F);
  CollisionWorld collision(world, DriveConfig{});
  EXPECT_EQ(collision.robotContact(Pose2{-1.0, 0.0, 0.0}), "");
  EXPECT_NE(collision.robotContact(Pose2{0.25, 0.85, 0.0}), "");
}

TEST(MapImageWorld, NegatedMapsFollowMapServer) {
  // Negated (p = value / 255): the black walls and the pillar read free, the white floor and the
  // grey patch (205: p = 0.80) occupied.
  const World negated =
      extrudeMapImage(common::loadMapServer(writeRoomMap("neg", "negate: 1\n")), 2.0);
  double area = 0.0;
  for (const WorldShape& shape : negated.shapes) {
    if (shape.type == ShapeType::kBox) area += shape.size.x() * shape.size.y();
  }
  // Inside the outer wall: 38 * 28 pixels, less the 15 of the pillar, at 0.01 m^2 each.
  EXPECT_NEAR(area, 10.49, 1e-9);
  CollisionWorld collision(negated, DriveConfig{});
  EXPECT_NE(collision.robotContact(Pose2{-1.0, 0.0, 0.0}), "");
}

}  // namespace
}  // namespace lidar_active_slam::sim
