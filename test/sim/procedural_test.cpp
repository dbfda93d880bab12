// The seeded procedural generator.
#include <gtest/gtest.h>

#include "lidar_active_slam/sim/collision_world.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"

namespace lidar_active_slam::sim {
namespace {

TEST(ProceduralWorld, SameSeedSameWorldOtherSeedOtherWorld) {
  ProceduralWorldConfig config;
  config.seed = 12;
  const World a = generateProceduralWorld(config);
  const World b = generateProceduralWorld(config);
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    ASSERT_EQ(a.shapes[i].name, b.shapes[i].name);
    ASSERT_TRUE(a.shapes[i].pose.isApprox(b.shapes[i].pose, 0.0));
  }
  config.seed = 13;
  const World c = generateProceduralWorld(config);
  EXPECT_FALSE(c.shapes.size() == a.shapes.size() &&
               c.shapes[5].pose.isApprox(a.shapes[5].pose, 0.0));
}

TEST(ProceduralWorld, HasRoomsCorridorsClutterAndAFreeStart) {
  for (double size : {20.0, 60.0, 200.0}) {
    ProceduralWorldConfig config;
    config.size_x = size;
    config.size_y = size;
    config.seed = 3;
    const World world = generateProceduralWorld(config);
    ASSERT_TRUE(world.start.has_value());
    EXPECT_EQ(world.count(ShapeType::kPlane), 1U);
    EXPECT_GT(world.count(ShapeType::kCylinder), 0U) << size;
    std::size_t walls = 0;
    for (const WorldShape& shape : world.shapes) {
      walls += shape.name.find("_clutter_") == std::string::npos && shape.type == ShapeType::kBox;
      if (shape.type == ShapeType::kPlane) continue;
      const Eigen::Vector3d centre = shape.pose.translation();
      EXPECT_LE(std::abs(centre.x()), 0.5 * size + 0.5) << shape.name;
      EXPECT_LE(std::abs(centre.y()), 0.5 * size + 0.5) << shape.name;
    }
    EXPECT_GT(walls, 4U) << "rooms have walls besides the outer four";
    CollisionWorld collision(world, DriveConfig{});
    EXPECT_EQ(collision.robotContact(*world.start), "") << "size " << size;
    if (size == 200.0) {
      EXPECT_GE(collision.obstacleCount(), 1000U);
    }
  }
}

TEST(ProceduralWorld, PeopleWalkInCorridors) {
  ProceduralWorldConfig config;
  config.pedestrians = 3;
  const World world = generateProceduralWorld(config);
  ASSERT_EQ(world.pedestrians.size(), 3U);
  for (const PedestrianRoute& route : world.pedestrians) EXPECT_EQ(route.waypoints.size(), 2U);
}

TEST(ProceduralWorld, RefusesBadConfigs) {
  ProceduralWorldConfig config;
  config.size_x = 10.0;
  EXPECT_THROW(generateProceduralWorld(config), std::invalid_argument);
  config = ProceduralWorldConfig{};
  config.open_fraction = 1.5;
  EXPECT_THROW(generateProceduralWorld(config), std::invalid_argument);
  config = ProceduralWorldConfig{};
  config.block_max = 6.0;
  EXPECT_THROW(generateProceduralWorld(config), std::invalid_argument);
  // No room for a block beside a corridor across the shorter side.
  config = ProceduralWorldConfig{};
  config.size_y = 20.0;
  config.block_min = 19.0;  // 19 + 2 m corridor > 20
  config.block_max = 40.0;
  EXPECT_THROW(generateProceduralWorld(config), std::invalid_argument);
  config.block_min = 18.0;  // 18 + 2 = 20: just fits
  EXPECT_NO_THROW(generateProceduralWorld(config));
}

// Regression (fuzz input test/fuzz/regressions/procedural_world/): a place no larger than
// block_max was never split, had no corridor, and the start pose was read from an empty vector.
TEST(ProceduralWorld, APlaceTooSmallToSplitStillHasACorridorToStartIn) {
  for (double block_max : {60.0, 1.2360555385073479e308}) {
    ProceduralWorldConfig config;
    config.size_x = 48.6;
    config.size_y = 50.4;
    config.block_max = block_max;
    config.pedestrians = 2;
    const World world = generateProceduralWorld(config);
    ASSERT_TRUE(world.start.has_value());
    EXPECT_NEAR(world.start->y, -0.5 * config.size_y + 0.5 * config.corridor_width, 1e-9);
    ASSERT_EQ(world.pedestrians.size(), 2U);
    for (const PedestrianRoute& route : world.pedestrians) {
      ASSERT_EQ(route.waypoints.size(), 2U);
      EXPECT_NEAR(route.waypoints[0].y(), world.start->y, 1e-9);
    }
    CollisionWorld collision(world, DriveConfig{});
    EXPECT_EQ(collision.robotContact(*world.start), "");
  }
}

}  // namespace
}  // namespace lidar_active_slam::sim
