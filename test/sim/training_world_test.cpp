// The training worlds: seeded, the paper's size, doors never blocked, tables the robot passes
// under.
#include "lidar_active_slam/sim/training_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lidar_active_slam/sim/collision_world.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"

namespace lidar_active_slam::sim {
namespace {

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// Points 0.8 m in front of and behind every door: the centre of the gap between a wall's "_a"
/// and "_b" parts.
std::vector<Eigen::Vector2d> doorSides(const World& world, double door_width) {
  std::vector<Eigen::Vector2d> points;
  for (const WorldShape& a : world.shapes) {
    if (!endsWith(a.name, "_a")) continue;
    const Eigen::Vector3d axis = a.pose.linear().col(0);
    const Eigen::Vector3d end = a.pose.translation() + 0.5 * a.size.x() * axis;
    const Eigen::Vector3d door = end + 0.5 * door_width * axis;
    const Eigen::Vector3d normal = a.pose.linear().col(1);
    points.push_back((door + 0.8 * normal).head<2>());
    points.push_back((door - 0.8 * normal).head<2>());
  }
  return points;
}

TEST(TrainingWorld, SameSeedSameWorld) {
  const World a = generateTrainingWorld(TrainingWorldConfig{});
  const World b = generateTrainingWorld(TrainingWorldConfig{});
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    ASSERT_EQ(a.shapes[i].name, b.shapes[i].name);
    ASSERT_TRUE(a.shapes[i].pose.isApprox(b.shapes[i].pose, 0.0));
  }
  TrainingWorldConfig other;
  other.seed = 2;
  const World c = generateTrainingWorld(other);
  EXPECT_FALSE(c.shapes.size() == a.shapes.size() &&
               c.shapes[5].pose.isApprox(a.shapes[5].pose, 0.0));
}

TEST(TrainingWorld, PaperSizeHasAboutThePapersExplorableAreaAndOpenDoors) {
  for (std::uint64_t seed : {1U, 2U, 3U}) {
    TrainingWorldConfig config;
    config.seed = seed;
    const World world = generateTrainingWorld(config);
    ASSERT_TRUE(world.start.has_value());
    CollisionWorld collision(world, DriveConfig{});
    EXPECT_EQ(collision.robotContact(*world.start), "");
    GroundTruthMapConfig truth_config;
    truth_config.resolution = 0.2;
    const GroundTruthMap truth = computeGroundTruthMap(world, *world.start, truth_config);
    // 85 x 32 m = 2720 m^2 of floor; walls, clutter and what cannot be seen take the rest.
    EXPECT_GT(truth.explorableArea(), 1700.0) << "seed " << seed;
    EXPECT_LT(truth.explorableArea(), 2600.0) << "seed " << seed;
    const std::vector<Eigen::Vector2d> doors = doorSides(world, config.door_width);
    EXPECT_GT(doors.size(), 8U);
    for (const Eigen::Vector2d& p : doors) {
      EXPECT_TRUE(truth.reachableAt(p.x(), p.y()))
          << "seed " << seed << ": door side at " << p.transpose() << " cut off";
    }
  }
}

TEST(TrainingWorld, SizesFrom15mToBeyond85mAndVariedClutter) {
  int tables = 0;
  int low = 0;
  int beams = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const TrainingWorldConfig config = trainingWorldConfig(seed, 15.0, 100.0);
    EXPECT_GE(config.size_x, 15.0);
    EXPECT_LE(config.size_x, 100.0);
    const World world = generateTrainingWorld(config);
    CollisionWorld collision(world, DriveConfig{});
    EXPECT_EQ(collision.robotContact(*world.start), "") << "seed " << seed;
    for (const WorldShape& shape : world.shapes) {
      tables += endsWith(shape.name, "_top");
      const double bottom = shape.pose.translation().z() - 0.5 * shape.size.z();
      low += shape.type == ShapeType::kBox && shape.size.z() < 0.4 && bottom < 0.01;
      beams += shape.type == ShapeType::kBox && bottom > 0.9;
    }
  }
  EXPECT_GT(tables, 0);
  EXPECT_GT(low, 0);
  EXPECT_GT(beams, 0);
  TrainingWorldConfig smallest;
  smallest.size_x = 15.0;
  smallest.size_y = 15.0;
  EXPECT_NO_THROW(generateTrainingWorld(smallest));
  smallest.size_x = 14.0;
  EXPECT_THROW(generateTrainingWorld(smallest), std::invalid_argument);
}

TEST(TrainingWorld, TableTopsAreAboveTheBandTheirLegsInIt) {
  TrainingWorldConfig config;
  config.hall_fraction = 1.0;
  config.hall_clutter = 0.1;
  const World world = generateTrainingWorld(config);
  GroundTruthMapConfig truth_config;
  truth_config.resolution = 0.1;
  truth_config.visibility_rays = 8;
  const GroundTruthMap truth = computeGroundTruthMap(world, *world.start, truth_config);
  int checked = 0;
  for (const WorldShape& shape : world.shapes) {
    if (!endsWith(shape.name, "_top")) continue;
    const Eigen::Vector3d c = shape.pose.translation();
    EXPECT_EQ(truth.occupancyAt(c.x(), c.y()), 0) << shape.name;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace lidar_active_slam::sim
