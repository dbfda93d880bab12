// The SDF writer: what it writes loads back as the same shapes and people.
#include "lidar_active_slam/sim/sdf_world_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lidar_active_slam/sim/world_source.hpp"

namespace lidar_active_slam::sim {
namespace {

TEST(SdfWorldWriter, RoundTripsBoxesCylindersSpheresAndPeople) {
  World world;
  world.name = "round::trip";
  world.addGroundPlane();
  world.addBox("wall", 1.0, 2.0, 0.7, 3.0, 0.2, 2.5);
  world.addBox("beam", -1.0, 0.5, -0.3, 2.0, 0.3, 0.2, 1.5);
  world.addCylinder("pillar", 4.0, -1.0, 0.3, 2.0);
  WorldShape ball;
  ball.name = "ball";
  ball.type = ShapeType::kSphere;
  ball.radius = 0.4;
  ball.pose =
      Eigen::Translation3d(0.0, -3.0, 0.4) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX());
  world.shapes.push_back(ball);
  PedestrianRoute person;
  person.name = "walker";
  person.waypoints = {{0.0, 0.0}, {5.0, 0.0}, {5.0, 3.0}};
  world.pedestrians.push_back(person);
  const std::string dir = testing::TempDir();
  const std::string path = dir + "/round_trip.world";
  writeSdfWorld(world, path);
  ASSERT_TRUE(std::filesystem::exists(dir + "/round_trip.pedestrians.yaml"));

  WorldSource source;
  source.type = "sdf";
  source.file = path;
  const auto loaded = loadWorld(source);
  EXPECT_TRUE(loaded->skipped.empty());
  ASSERT_EQ(loaded->shapes.size(), world.shapes.size());
  for (std::size_t i = 0; i < world.shapes.size(); ++i) {
    const WorldShape& a = world.shapes[i];
    const WorldShape& b = loaded->shapes[i];
    EXPECT_EQ(a.type, b.type) << a.name;
    EXPECT_TRUE(a.pose.isApprox(b.pose, 1e-8)) << a.name;
    EXPECT_TRUE(a.size.isApprox(b.size, 1e-9) || a.type != ShapeType::kBox) << a.name;
    EXPECT_NEAR(a.radius, b.radius, 1e-9) << a.name;
    EXPECT_NEAR(a.length, b.length, 1e-9) << a.name;
  }
  ASSERT_EQ(loaded->pedestrians.size(), 1U);
  EXPECT_EQ(loaded->pedestrians[0].waypoints.size(), 3U);
  EXPECT_DOUBLE_EQ(loaded->pedestrians[0].speed, 0.7);
}

TEST(SdfWorldWriter, UnwritablePathThrows) {
  World world;
  world.addBox("box", 0.0, 0.0, 0.0, 1.0, 1.0, 1.0);
  EXPECT_THROW(writeSdfWorld(world, "/nonexistent_dir/x.world"), std::runtime_error);
}

}  // namespace
}  // namespace lidar_active_slam::sim
