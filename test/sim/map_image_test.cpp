// map_server maps: reading YAML + image, extruding occupied pixels, writing maps back.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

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
  const MapImage map = loadMapImage(writeRoomMap("room"));
  EXPECT_EQ(map.width, 40);
  EXPECT_EQ(map.height, 30);
  EXPECT_DOUBLE_EQ(map.resolution, 0.1);
  EXPECT_DOUBLE_EQ(map.origin_x, -2.0);
  EXPECT_TRUE(map.occupied(0, 0));
  EXPECT_TRUE(map.occupied(22, 11));
  EXPECT_FALSE(map.occupied(6, 22)) << "unknown is not occupied";
  EXPECT_FALSE(map.occupied(10, 10));
}

TEST(MapImageWorld, ExtrudesOccupiedPixelsIntoMergedWalls) {
  const MapImage map = loadMapImage(writeRoomMap("room2"));
  const World world = extrudeMapImage(map, 2.0);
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

TEST(MapImageWorld, NegateAndThresholdsFollowMapServer) {
  MapImage negated = loadMapImage(writeRoomMap("neg", "negate: 1\n"));
  EXPECT_TRUE(negated.negate);
  negated.negate = true;
  EXPECT_FALSE(negated.occupied(0, 0));
  EXPECT_TRUE(negated.occupied(10, 10));
}

TEST(MapImageWorld, BadFilesAreRefusedWithTheReason) {
  const std::string dir = ::testing::TempDir();
  const auto refuses = [&](const std::string& yaml, const std::string& reason) {
    std::ofstream(dir + "bad_map.yaml") << yaml;
    try {
      loadMapImage(dir + "bad_map.yaml");
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(reason), std::string::npos) << error.what();
    }
  };
  refuses("resolution: 0.1\norigin: [0, 0, 0]\n", "image");
  refuses("image: x.pgm\norigin: [0, 0, 0]\n", "resolution");
  refuses("image: x.pgm\nresolution: 0.1\norigin: [0, 0]\n", "origin");
  refuses("image: x.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "resolution");
  refuses("image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "cannot read");
  refuses("image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "missing.pgm");
  refuses("image: x.pgm\nresolution: 0.1\norigin: [.nan, 0, 0]\n", "origin");
  refuses("image: x.pgm\nresolution: .inf\norigin: [0, 0, 0]\n", "resolution");
  std::ofstream(dir + "garbage.pgm") << "P5\n10 10\n255\n";  // a header without its pixels
  refuses("image: garbage.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "garbage.pgm");
  // Every refusal names the YAML file it came from.
  refuses("image: x.pgm\norigin: [0, 0, 0]\n", "bad_map.yaml");
  try {
    loadMapImage(dir + "no_such_map.yaml");
    ADD_FAILURE() << "a missing YAML file was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("no_such_map.yaml"), std::string::npos)
        << error.what();
  }
  refuses("image: [\n", "bad_map.yaml");
}

TEST(MapImageWorld, WrittenMapsReadBackCellForCell) {
  const int width = 7;
  const int height = 5;
  std::vector<std::int8_t> cells(width * height, 0);
  cells[0] = 100;                  // bottom-left
  cells[width * height - 1] = -1;  // top-right
  const std::string path = ::testing::TempDir() + "written.yaml";
  writeMapImage(path, cells, width, height, 0.2, -1.0, 2.0);
  const MapImage map = loadMapImage(path);
  EXPECT_EQ(map.width, width);
  EXPECT_EQ(map.height, height);
  EXPECT_DOUBLE_EQ(map.origin_y, 2.0);
  EXPECT_TRUE(map.occupied(0, height - 1));  // image rows run top-down
  EXPECT_FALSE(map.occupied(width - 1, 0));
  EXPECT_EQ(map.pixels[width - 1], 205);
  // The origin keeps its digits (6 significant digits turned -1234.56789 into -1234.57).
  writeMapImage(path, cells, width, height, 0.05, -1234.56789, 9876.54321);
  const MapImage far = loadMapImage(path);
  EXPECT_DOUBLE_EQ(far.origin_x, -1234.56789);
  EXPECT_DOUBLE_EQ(far.origin_y, 9876.54321);
  EXPECT_DOUBLE_EQ(far.resolution, 0.05);
}

// Saves are atomic: a process killed at random moments while it writes map after map (two sizes)
// always leaves a map whose YAML and image load whole and agree (never a torn image, never a YAML
// naming an image of the other size).
TEST(MapImageWorld, AKillDuringASaveLeavesAWholeMap) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("map_image_kill_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "map.yaml").string();
  const std::vector<std::int8_t> a(1500U * 1100U, 0);
  const std::vector<std::int8_t> b(1100U * 1600U, 100);
  writeMapImage(path, a, 1500, 1100, 0.2, 0.0, 0.0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> delay_us(0, 40000);
  for (int round = 0; round < 12; ++round) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int i = 0;; ++i) {
        if (i % 2 == 0) {
          writeMapImage(path, b, 1100, 1600, 0.1, 1.0, 0.0);
        } else {
          writeMapImage(path, a, 1500, 1100, 0.2, 0.0, 0.0);
        }
      }
    }
    ::usleep(static_cast<useconds_t>(delay_us(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    MapImage map;
    ASSERT_NO_THROW(map = loadMapImage(path)) << "round " << round << ": a torn map";
    ASSERT_EQ(map.pixels.size(), static_cast<std::size_t>(map.width) * map.height);
    // The image that is there belongs to the YAML that is there: the image is renamed first, so
    // the image may be newer than the YAML, but both maps keep their sizes, and the pixels are
    // whole (all one value).
    EXPECT_TRUE((map.width == 1500 && map.height == 1100) ||
                (map.width == 1100 && map.height == 1600))
        << map.width << " x " << map.height;
    const std::uint8_t first = map.pixels.front();
    EXPECT_TRUE(first == 254 || first == 0) << int(first);
    EXPECT_EQ(std::count(map.pixels.begin(), map.pixels.end(), first),
              static_cast<std::ptrdiff_t>(map.pixels.size()))
        << "round " << round << ": the image is torn";
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lidar_active_slam::sim
