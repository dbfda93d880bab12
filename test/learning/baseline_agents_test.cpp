// The comparison agents' runner: the collision diagnosis (what was hit, how fast, what the depth
// image showed) on a synthetic image and on a drive into a wall.
#include "lidar_active_slam/learning/baseline_agents.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lidar_active_slam::learning {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 16 rows from +15 (row 0) to -15 deg; every pixel sees nothing (80 m) but the floor below the
// horizon, as a sensor 0.32 m up would.
encoding::DepthImage floorOnly(double lowest, double highest, double mount) {
  encoding::DepthImage image;
  image.height = 16;
  image.width = 256;
  image.range.assign(16 * 256, 80.0F);
  for (int r = 0; r < 16; ++r) {
    const double e = highest - (highest - lowest) * r / 15.0;
    if (e < -1e-6) {
      for (int c = 0; c < 256; ++c) {
        image.range[static_cast<std::size_t>(r * 256 + c)] =
            static_cast<float>(mount / std::sin(-e));
      }
    }
  }
  return image;
}

TEST(NearestObstacleAhead, SkipsTheFloorAndLooksOnlyAhead) {
  const double lo = -15.0 * kPi / 180.0;
  const double hi = 15.0 * kPi / 180.0;
  encoding::DepthImage image = floorOnly(lo, hi, 0.32);
  // Nothing but floor and sky: the sky's 80 m (no return) is the nearest "obstacle".
  EXPECT_NEAR(nearestObstacleAhead(image, lo, hi, 0.32, kPi / 4.0), 80.0 * std::cos(hi), 1e-3);
  // A low box 0.8 m straight ahead (column 128 looks along +x), seen by the lowest ring (11 cm
  // above the floor there) where the floor would be 1.19 m away.
  image.range[static_cast<std::size_t>(15 * 256 + 128)] = static_cast<float>(0.8 / std::cos(lo));
  EXPECT_NEAR(nearestObstacleAhead(image, lo, hi, 0.32, kPi / 4.0), 0.8, 1e-5);
  // The same ring at 1.5 m would be under the floor: that return is floor, not obstacle.
  image.range[static_cast<std::size_t>(15 * 256 + 128)] = static_cast<float>(1.5 / std::cos(lo));
  EXPECT_NEAR(nearestObstacleAhead(image, lo, hi, 0.32, kPi / 4.0), 80.0 * std::cos(hi), 1e-3);
  image.range[static_cast<std::size_t>(7 * 256 + 129)] = 1.5F;
  const double e7 = hi - (hi - lo) * 7.0 / 15.0;
  EXPECT_NEAR(nearestObstacleAhead(image, lo, hi, 0.32, kPi / 4.0), 1.5 * std::cos(e7), 1e-5);
  // Something 0.6 m away straight behind (column 0): not ahead, but all around.
  image.range[static_cast<std::size_t>(7 * 256 + 0)] = 0.6F;
  EXPECT_NEAR(nearestObstacleAhead(image, lo, hi, 0.32, kPi / 4.0), 1.5 * std::cos(e7), 1e-5);
  EXPECT_NEAR(nearestObstacleAhead(image, lo, hi, 0.32, kPi), 0.6 * std::cos(e7), 1e-5);
  // Non-finite pixels are skipped; an empty image has no obstacle.
  image.range[static_cast<std::size_t>(8 * 256 + 127)] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NEAR(nearestObstacleAhead(image, lo, hi, 0.32, kPi / 4.0), 1.5 * std::cos(e7), 1e-5);
  EXPECT_TRUE(std::isinf(nearestObstacleAhead(encoding::DepthImage{}, lo, hi, 0.32, kPi)));
}

// Full speed straight on, whatever it sees.
class Rammer : public Teacher {
 public:
  void reset(const ExplorationEnv&) override {}
  std::pair<int, int> act(ExplorationEnv& env) override {
    return {static_cast<int>(env.card().linear_actions.size()) - 1,
            static_cast<int>(env.card().angular_actions.size()) / 2};
  }
};

TEST(RunAgent, SaysWhatACollisionHitAndWhatTheImageShowedBefore) {
  const nn::ModelCard card =
      nn::ModelCard::fromFile(std::string(LAS_SOURCE_DIR) + "/models/compact.yaml");
  auto world = std::make_shared<sim::World>();
  // A 12 x 12 m room whose east wall (x = 6, y from -6 to 3) has a 3 m gap into a 24 x 12 m hall
  // the robot cannot see at the start, so that it is far from rho 0.9 when it hits the wall.
  world->name = "room_and_hall";
  world->addBox("wall_ahead", 6.0, -1.5, 0.0, 0.2, 9.0, 2.0);
  world->addBox("wall_behind", -6.0, 0.0, 0.0, 0.2, 12.2, 2.0);
  world->addBox("wall_far", 30.0, 0.0, 0.0, 0.2, 12.2, 2.0);
  world->addBox("wall_left", 12.0, 6.0, 0.0, 36.2, 0.2, 2.0);
  world->addBox("wall_right", 12.0, -6.0, 0.0, 36.2, 0.2, 2.0);
  ExplorationEnvConfig config;
  config.max_steps = 200;
  ExplorationEnv env(config, card);
  env.reset(world, sim::Pose2{-3.0, 0.0, 0.0}, 3);
  Rammer agent;
  const AgentRun run = runAgent(&env, &agent);
  ASSERT_TRUE(run.collision);
  EXPECT_FALSE(run.success);
  EXPECT_EQ(run.collided_with, "wall_ahead");
  EXPECT_DOUBLE_EQ(run.collision_command, card.linear_actions.back());
  EXPECT_GT(run.collision_speed, 1.0);
  // The wall's face is at x = 5.9; the body's front 0.306 m ahead of the sensor: within a step
  // or two of travel when it chose the last step, 1 s of travel farther one second before.
  EXPECT_LT(run.nearest_ahead, 0.306 + 0.5);
  EXPECT_GT(run.nearest_ahead, 0.2);
  EXPECT_GT(run.nearest_ahead_1s, run.nearest_ahead + 1.0);
  EXPECT_LE(run.nearest_around, run.nearest_ahead + 1e-9);
}

// The actions of `steps` decisions of the compact model in a 12 x 12 m room, from one start.
std::vector<std::pair<int, int>> policyActions(std::optional<std::uint64_t> noise_seed, int steps) {
  const std::string card = std::string(LAS_SOURCE_DIR) + "/models/compact.yaml";
  auto world = std::make_shared<sim::World>();
  world->name = "room";
  world->addBox("east", 6.0, 0.0, 0.0, 0.2, 12.2, 2.0);
  world->addBox("west", -6.0, 0.0, 0.0, 0.2, 12.2, 2.0);
  world->addBox("north", 0.0, 6.0, 0.0, 12.2, 0.2, 2.0);
  world->addBox("south", 0.0, -6.0, 0.0, 12.2, 0.2, 2.0);
  ExplorationEnvConfig config;
  config.max_steps = steps;
  ExplorationEnv env(config, nn::ModelCard::fromFile(card));
  env.reset(world, sim::Pose2{0.0, 0.0, 0.3}, 3);
  GreedyPolicyAgent agent(card, 0.05);
  if (noise_seed) agent.setNoise(*noise_seed);
  agent.reset(env);
  std::vector<std::pair<int, int>> out;
  while (!env.done() && static_cast<int>(out.size()) < steps) {
    out.push_back(agent.act(env));
    env.step(out.back().first, out.back().second);
  }
  return out;
}

TEST(GreedyPolicyAgent, ActsWithSeededNoiseOnlyWhenAsked) {
  const int steps = 40;
  const auto greedy = policyActions(std::nullopt, steps);
  EXPECT_EQ(policyActions(std::nullopt, steps), greedy);
  const auto noisy = policyActions(7, steps);
  EXPECT_EQ(policyActions(7, steps), noisy) << "the same noise seed acts the same";
  EXPECT_NE(noisy, greedy) << "fresh NoisyNet noise each decision changes some choices";
  EXPECT_NE(policyActions(8, steps), noisy);
}

}  // namespace
}  // namespace lidar_active_slam::learning
