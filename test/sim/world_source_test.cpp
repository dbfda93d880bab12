// loadWorld: the three world types and the people file beside a world.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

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

TEST(WorldSource, SdfWorlds) {
  LAS_SKIP_WITHOUT_SHARED("worlds/TD3.world");
  WorldSource sdf;
  sdf.type = "sdf";
  sdf.file = common::testing::sharedDataDir() + "/worlds/TD3.world";
  EXPECT_EQ(loadWorld(sdf)->count(ShapeType::kBox), 27U);
}

TEST(WorldSource, ProceduralWorlds) {
  WorldSource procedural;
  procedural.procedural.seed = 9;
  const auto world = loadWorld(procedural);
  EXPECT_TRUE(world->start.has_value());
  EXPECT_TRUE(world->pedestrians.empty());
}

TEST(WorldSource, FromYamlReadsProceduralSpecsAndMaps) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("las_world_yaml_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&dir](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  WorldSource top = worldSourceFromYaml(write("top.yaml", "size_x: 30\nseed: 7\npedestrians: 2\n"));
  EXPECT_EQ(top.type, "procedural");
  EXPECT_TRUE(top.file.empty());
  EXPECT_EQ(top.procedural.size_x, 30.0);
  EXPECT_EQ(top.procedural.size_y, ProceduralWorldConfig{}.size_y);
  EXPECT_EQ(top.procedural.seed, 7U);
  EXPECT_EQ(top.procedural.pedestrians, 2);
  const WorldSource nested =
      worldSourceFromYaml(write("nested.yaml", "procedural:\n  size_y: 12.5\n"));
  EXPECT_EQ(nested.procedural.size_y, 12.5);
  const std::string map_file = write("map.yaml", "image: a.pgm\nresolution: 0.05\n");
  const WorldSource map = worldSourceFromYaml(map_file);
  EXPECT_EQ(map.type, "map");
  EXPECT_EQ(map.file, map_file);
  // Refused with the file and the reason, never another exception type: a scalar document
  // (yaml-cpp's BadSubscript before), a sequence (a procedural world of defaults before), fields
  // of the wrong type, a missing file.
  const auto refused = [&](const std::string& name, const std::string& text,
                           const std::string& reason) {
    const std::string path = write(name, text);
    try {
      worldSourceFromYaml(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find(reason), std::string::npos) << error.what();
    }
  };
  refused("scalar.yaml", "hello\n", "not a YAML mapping");
  refused("sequence.yaml", "- size_x: 10\n", "not a YAML mapping");
  refused("nested_scalar.yaml", "procedural: 5\n", "not a YAML mapping");
  refused("types.yaml", "size_x: [1, 2]\n", "bad procedural spec");
  refused("pedestrians.yaml", "pedestrians: many\n", "bad procedural spec");
  refused("syntax.yaml", "size_x: [1, 2\n", "world ");
  EXPECT_THROW(worldSourceFromYaml((dir / "missing.yaml").string()), std::invalid_argument);
  std::filesystem::remove_all(dir);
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
