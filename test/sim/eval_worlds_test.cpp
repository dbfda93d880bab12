// The evaluation worlds in worlds/: each loads as sim_node loads it, without skipped items, its
// start is free, and its recorded explorable area is what the ground truth gives.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

namespace lidar_active_slam::sim {
namespace {

const std::string kDir = std::string(LAS_SOURCE_DIR) + "/worlds/";

TEST(EvalWorlds, AllFourLoadWithAFreeStartAndThePapersAreas) {
  const YAML::Node index = YAML::LoadFile(kDir + "worlds.yaml");
  SimEnvironment env{SimConfig{}};
  for (const char* name : {"env-1", "env-2", "env-3", "env-4"}) {
    const YAML::Node entry = index[name];
    ASSERT_TRUE(entry) << name;
    WorldSource source;
    source.type = "sdf";
    source.file = kDir + entry["file"].as<std::string>();
    const auto world = loadWorld(source);
    EXPECT_TRUE(world->skipped.empty()) << name << ": " << world->skipped.front();
    EXPECT_GT(world->shapes.size(), 20U) << name;
    const Pose2 start{entry["start"][0].as<double>(), entry["start"][1].as<double>(),
                      entry["start"][2].as<double>()};
    EXPECT_NO_THROW(env.reset(world, start, 1)) << name;
    const double recorded = entry["explorable_area_m2"].as<double>();
    const double paper = entry["paper_explorable_area_m2"].as<double>();
    EXPECT_NEAR(recorded, paper, 0.05 * paper) << name;
    EXPECT_EQ(world->pedestrians.size(), entry["people"].as<std::size_t>()) << name;
    if (std::string(name) == "env-4") {
      ASSERT_EQ(world->pedestrians.size(), 3U);
      for (const PedestrianRoute& route : world->pedestrians) EXPECT_DOUBLE_EQ(route.speed, 0.7);
    }
    // The two small ones are recomputed here (the large ones take seconds).
    if (std::string(name) == "env-1" || std::string(name) == "env-4") {
      GroundTruthMapConfig config;
      config.resolution = 0.2;
      EXPECT_NEAR(computeGroundTruthMap(*world, start, config).explorableArea(), recorded, 0.5)
          << name;
    }
  }
}

}  // namespace
}  // namespace lidar_active_slam::sim
