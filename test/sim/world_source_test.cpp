// loadWorld: the three world types and the people file beside a world.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lidar_active_slam/common/testing/shared_data.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

namespace lidar_active_slam::sim {
namespace {

namespace fs = std::filesystem;

TEST(WorldSource, MapWorldPicksUpThePeopleBesideIt) {
  const fs::path dir = fs::path(::testing::TempDir()) / "world_source_test";
  fs::create_directories(dir);
  {
    std::ofstream pgm(dir / "yard.pgm", std::ios::binary);
    pgm << "P5\n4 3\n255\n";
    const unsigned char pixels[12] = {0, 0, 0, 0, 0, 254, 254, 0, 0, 0, 0, 0};
    pgm.write(reinterpret_cast<const char*>(pixels), 12);
  }
  std::ofstream(dir / "yard.yaml") << "image: yard.pgm\nresolution: 1.0\norigin: [0, 0, 0]\n";
  std::ofstream(dir / "yard.pedestrians.yaml")
      << "pedestrians:\n  - {name: bob, waypoints: [[1, 1], [2, 1]]}\n";
  WorldSource source;
  source.type = "map";
  source.file = (dir / "yard.yaml").string();
  source.wall_height = 3.0;
  const auto world = loadWorld(source);
  EXPECT_GT(world->count(ShapeType::kBox), 0U);
  ASSERT_EQ(world->pedestrians.size(), 1U);
  EXPECT_EQ(world->pedestrians[0].name, "bob");
  // An explicit file wins; a bad one is refused.
  source.pedestrians_file = (dir / "missing.yaml").string();
  EXPECT_THROW(loadWorld(source), std::invalid_argument);
}

TEST(WorldSource, SdfAndProceduralWorlds) {
  WorldSource sdf;
  sdf.type = "sdf";
  sdf.file = common::testing::sharedDataDir() + "/worlds/TD3.world";
  EXPECT_EQ(loadWorld(sdf)->count(ShapeType::kBox), 27U);
  WorldSource procedural;
  procedural.procedural.seed = 9;
  const auto world = loadWorld(procedural);
  EXPECT_TRUE(world->start.has_value());
  EXPECT_TRUE(world->pedestrians.empty());
}

TEST(WorldSource, RefusesBadSources) {
  WorldSource source;
  source.type = "gazebo";
  EXPECT_NE(source.validate().find("world_type"), std::string::npos);
  source.type = "map";
  EXPECT_NE(source.validate().find("world_file"), std::string::npos);
  source.file = "x.yaml";
  source.wall_height = 0.0;
  EXPECT_NE(source.validate().find("wall_height"), std::string::npos);
  EXPECT_THROW(loadWorld(source), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::sim
