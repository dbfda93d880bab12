// ExplorationEnv: reward eq. 11-14 by hand, observation shapes of both cards, episode ends,
// de-skew, determinism and random starts.
#include "lidar_active_slam/learning/exploration_env.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_active_slam/learning/frontier_teacher.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"

namespace lidar_active_slam::learning {
namespace {

nn::ModelCard card(const std::string& name) {
  return nn::ModelCard::fromFile(std::string(LAS_SOURCE_DIR) + "/models/" + name + ".yaml");
}

/// Two 15 x 10 m halls side by side (x from -15 to 15), joined by a 1.2 m door in the wall at
/// x = 0; walls 2 m high; a 0.6 m crate in the west hall.
std::shared_ptr<const sim::World> halls() {
  auto world = std::make_shared<sim::World>();
  world->name = "halls";
  world->addBox("wall_east", 15.0, 0.0, 0.0, 0.2, 10.2, 2.0);
  world->addBox("wall_west", -15.0, 0.0, 0.0, 0.2, 10.2, 2.0);
  world->addBox("wall_north", 0.0, 5.0, 0.0, 30.2, 0.2, 2.0);
  world->addBox("wall_south", 0.0, -5.0, 0.0, 30.2, 0.2, 2.0);
  world->addBox("middle_a", 0.0, -2.8, 0.0, 0.2, 4.4, 2.0);  // y from -5 to -0.6
  world->addBox("middle_b", 0.0, 2.8, 0.0, 0.2, 4.4, 2.0);   // y from 0.6 to 5
  world->addBox("crate", -7.0, 2.0, 0.0, 0.6, 0.6, 0.6);
  world->start = sim::Pose2{-10.0, 0.0, 0.0};
  return world;
}

/// m^2 of ground-truth explorable cells that the grid knows, counted cell by cell from the grid's
/// states at the cells' centres: not from the incremental counters the environment reports.
double knownExplorableArea(const ExplorationEnv& env) {
  const sim::GroundTruthMap& truth = env.groundTruth();
  const mapping::OccupancyGrid2D& grid = env.mapper().grid();
  std::size_t known = 0;
  for (int r = 0; r < truth.height; ++r) {
    for (int c = 0; c < truth.width; ++c) {
      if (truth.explorable[static_cast<std::size_t>(r) * truth.width + c] != 0) continue;
      const double x = truth.origin_x + (c + 0.5) * truth.resolution;
      const double y = truth.origin_y + (r + 0.5) * truth.resolution;
      known += grid.state(grid.cellOf(x, y)) != mapping::CellState::kUnknown;
    }
  }
  return static_cast<double>(known) * truth.resolution * truth.resolution;
}

int zeroTurn(const nn::ModelCard& c) {
  for (std::size_t i = 0; i < c.angular_actions.size(); ++i) {
    if (c.angular_actions[i] == 0.0) return static_cast<int>(i);
  }
  return -1;
}

TEST(Reward, HandComputedValuesOfEquations11To14) {
  const RewardConfig config;
  // R_control = v cos(lambda3 v w): 1.0 m/s at pi/3 rad/s -> cos(pi/3) = 0.5.
  EXPECT_NEAR(controlReward(config, 1.0, M_PI / 3.0), 0.5, 1e-12);
  EXPECT_NEAR(controlReward(config, 1.8, 0.0), 1.8, 1e-12);
  // 1.5 m/s at pi/4: 1.5 cos(1.5 pi / 4) = 1.5 * 0.382683 = 0.574025.
  EXPECT_NEAR(controlReward(config, 1.5, M_PI / 4.0), 0.5740251485, 1e-9);
  // Otherwise: 0.5 * 12 m^2 + 0.02 * 0.5 = 6.01.
  EXPECT_NEAR(episodeReward(config, false, 0.5, 12.0, 0.5), 6.01, 1e-12);
  EXPECT_DOUBLE_EQ(episodeReward(config, false, 0.91, 12.0, 0.5), 30.0);
  EXPECT_NEAR(episodeReward(config, false, 0.9, 12.0, 0.5), 6.01, 1e-12);  // rho must exceed 0.9
  EXPECT_DOUBLE_EQ(episodeReward(config, true, 0.5, 12.0, 0.5), -30.0);
  EXPECT_DOUBLE_EQ(episodeReward(config, true, 0.95, 12.0, 0.5), -30.0);  // a crash is no success
}

TEST(ExplorationEnvConfig, BadValuesAreNamed) {
  ExplorationEnvConfig config;
  EXPECT_EQ(config.validate(), "");
  config.max_steps = 0;
  EXPECT_NE(config.validate().find("max_steps = 0"), std::string::npos);
  config = ExplorationEnvConfig{};
  config.reward.finish_ratio = 1.5;
  EXPECT_NE(config.validate().find("reward: finish_ratio = 1.5"), std::string::npos);
  config = ExplorationEnvConfig{};
  config.sim.physics_rate = -1.0;
  EXPECT_NE(config.validate().find("sim: "), std::string::npos);
  EXPECT_THROW(ExplorationEnv(config, card("compact")), std::invalid_argument);
}

TEST(ExplorationEnv, CompactCardObservationRewardAndInfo) {
  const nn::ModelCard compact = card("compact");
  ExplorationEnv env(ExplorationEnvConfig{}, compact);
  env.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 5);
  EXPECT_EQ(env.depthObservation().shape(), (std::vector<int>{3, 16, 256}));
  EXPECT_EQ(env.mapObservation().shape(), (std::vector<int>{3, 64, 64}));
  EXPECT_EQ(env.localMap().size, 256);
  const StepInfo start = env.info();
  EXPECT_EQ(start.step, 0);
  // The first look shows the west hall and a slice of the east one through the door.
  EXPECT_GT(start.explored_ratio, 0.4);
  EXPECT_LT(start.explored_ratio, 0.8);
  EXPECT_NEAR(start.explorable_area, 30.0 * 10.0, 20.0);
  EXPECT_NEAR(start.explorable_area, env.groundTruth().explorableArea(), 1e-9);
  const double known0 = knownExplorableArea(env);
  EXPECT_NEAR(start.explored_area, known0, 1e-9);
  EXPECT_NEAR(start.entropy, start.explorable_area - known0, 1e-9);

  const EnvStep s = env.step(3, zeroTurn(compact));  // 0.6 m/s straight on
  EXPECT_FALSE(s.done);
  EXPECT_EQ(s.info.step, 1);
  EXPECT_NEAR(s.info.time, 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(s.info.commanded_linear, 0.6);
  // R_map (eq. 13) is the explorable area this step made known, recounted from the grid.
  const double known1 = knownExplorableArea(env);
  EXPECT_NEAR(s.info.reward_map, known1 - known0, 1e-9);
  EXPECT_NEAR(s.info.explored_area, known1, 1e-9);
  EXPECT_NEAR(s.info.reward_control, 0.6, 1e-12);
  EXPECT_NEAR(s.reward, 0.5 * s.info.reward_map + 0.02 * 0.6, 1e-9);
  EXPECT_GT(s.info.path_length, 0.0);
  EXPECT_LT(s.info.path_length, 0.07);  // accelerating at 2 m/s^2 from rest
  EXPECT_GT(s.info.linear_velocity, 0.0);
  EXPECT_NEAR(s.info.explored_ratio, known1 / env.groundTruth().explorableArea(), 1e-12);
  EXPECT_NEAR(s.info.entropy, env.groundTruth().explorableArea() - known1, 1e-9);
  // The 0.6 m crate 3 m ahead, 2 m left is in the map.
  EXPECT_EQ(env.mapper().grid().state(env.mapper().grid().cellOf(-7.0 - 0.25, 2.0)),
            mapping::CellState::kOccupied);
}

TEST(ExplorationEnv, TheGuidedCardSeesTheExplorersPathAndTheTeacherAdoptsItsDecision) {
  ExplorationEnv plain(ExplorationEnvConfig{}, card("compact_masked"));
  plain.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 5);
  EXPECT_EQ(plain.guideDecision(), nullptr);
  const auto guideCells = [](const nn::Tensor& map) {
    int n = 0;
    for (std::size_t i = 0; i < map.size(); ++i) n += map.data()[i] == nn::kGuidePathValue;
    return n;
  };
  EXPECT_EQ(guideCells(plain.mapObservation()), 0);

  ExplorationEnv env(ExplorationEnvConfig{}, card("compact_guided"));
  env.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 5);
  ASSERT_NE(env.guideDecision(), nullptr);
  // The west hall is seen from its middle; its frontiers (the door's far side, the corners the
  // crate hides) are planned to at once, and the path is in the newest map channel.
  ASSERT_TRUE(env.guideDecision()->replanned);
  const nn::Tensor& map = env.mapObservation();
  const std::size_t plane = 64 * 64;
  int newest = 0;
  for (std::size_t i = 0; i < plane; ++i) newest += map.data()[i] == nn::kGuidePathValue;
  EXPECT_GT(newest, 0);
  // The teacher reads the guide's decision, it does not plan again.
  FrontierTeacher teacher;
  teacher.reset(env);
  const std::pair<int, int> act = teacher.act(env);
  EXPECT_EQ(act.first, nearestAction(env.card().linear_actions, env.guideDecision()->linear));
  EXPECT_EQ(act.second, nearestAction(env.card().angular_actions, env.guideDecision()->angular));
  EXPECT_DOUBLE_EQ(teacher.lastLinear(), env.guideDecision()->linear);
  // The episode's steps keep the path in the map; a new episode starts a new plan.
  for (int i = 0; i < 10; ++i) env.step(act.first, act.second);
  EXPECT_GT(guideCells(env.mapObservation()), 0);
  env.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 6);
  EXPECT_TRUE(env.guideDecision()->replanned);
}

TEST(ExplorationEnv, TheBearingCardMarksTheTopRowOfTheDepthImageTowardsThePath) {
  ExplorationEnv env(ExplorationEnvConfig{}, card("compact_guided_bearing"));
  env.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 5);
  ASSERT_NE(env.guideDecision(), nullptr);
  const nn::Tensor& depth = env.depthObservation();
  int top = 0;
  int below = 0;
  for (int c = 0; c < 256; ++c) top += depth.data()[c] == -1.0F;
  for (int i = 256; i < 16 * 256; ++i) below += depth.data()[i] < 0.0F;
  EXPECT_GE(top, 3);
  EXPECT_LT(top, 128);
  EXPECT_EQ(below, 0);
  // The map carries the path as well.
  int path = 0;
  for (int i = 0; i < 64 * 64; ++i) path += env.mapObservation().data()[i] == nn::kGuidePathValue;
  EXPECT_GT(path, 0);
}

TEST(ExplorationEnv, PaperCardGetsTheFullLocalMap) {
  ExplorationEnv env(ExplorationEnvConfig{}, card("paper"));
  env.reset(halls(), sim::Pose2{0.0, 0.0, 1.0}, 1);
  EXPECT_EQ(env.mapObservation().shape(), (std::vector<int>{3, 256, 256}));
  EXPECT_EQ(env.depthObservation().shape(), (std::vector<int>{3, 16, 256}));
}

TEST(ExplorationEnv, CollisionEndsTheEpisodeWithThePenalty) {
  const nn::ModelCard compact = card("compact");
  ExplorationEnv env(ExplorationEnvConfig{}, compact);
  env.reset(halls(), sim::Pose2{13.8, 0.0, 0.0}, 2);  // 0.8 m from the east wall, facing it
  EnvStep s;
  int steps = 0;
  while (!s.done && steps < 40) {
    s = env.step(8, zeroTurn(compact));
    ++steps;
  }
  ASSERT_TRUE(s.done);
  EXPECT_EQ(s.end, EpisodeEnd::kCollision);
  EXPECT_DOUBLE_EQ(s.reward, -30.0);
  EXPECT_TRUE(s.info.collision);
  EXPECT_NE(s.info.collided_with.find("wall_east"), std::string::npos);
  EXPECT_THROW(env.step(0, 0), std::logic_error);
  env.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 2);
  EXPECT_FALSE(env.done());
  EXPECT_NO_THROW(env.step(0, 0));
}

TEST(ExplorationEnv, StepLimitAndBadActions) {
  ExplorationEnvConfig config;
  config.max_steps = 3;
  ExplorationEnv env(config, card("compact"));
  env.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 3);
  EXPECT_THROW(env.step(9, 0), std::out_of_range);
  EXPECT_THROW(env.step(0, -1), std::out_of_range);
  EXPECT_FALSE(env.step(0, 4).done);
  EXPECT_FALSE(env.step(0, 4).done);
  const EnvStep last = env.step(0, 4);
  EXPECT_TRUE(last.done);
  EXPECT_EQ(last.end, EpisodeEnd::kStepLimit);
  EXPECT_STREQ(toString(last.end), "step limit");
}

TEST(ExplorationEnv, FinishRewardWhenRhoPassesTheRatio) {
  ExplorationEnvConfig config;
  config.reward.finish_ratio = 0.2;  // the first look already shows more
  ExplorationEnv env(config, card("compact"));
  env.reset(halls(), sim::Pose2{-10.0, 0.0, 0.0}, 3);
  const EnvStep s = env.step(0, 4);
  EXPECT_TRUE(s.done);
  EXPECT_EQ(s.end, EpisodeEnd::kFinished);
  EXPECT_DOUBLE_EQ(s.reward, 30.0);
}

TEST(ExplorationEnv, DeskewPutsAWallWhereItIsWhileTurning) {
  const nn::ModelCard compact = card("compact");
  ExplorationEnv env(ExplorationEnvConfig{}, compact);
  env.reset(halls(), sim::Pose2{7.0, 0.0, 0.0}, 4);
  // Turn at pi/3 rad/s for a second, then measure one more turning step: the scan spans 6 deg.
  for (int i = 0; i < 10; ++i) env.step(0, 8);
  env.step(0, 8);
  const double yaw_rate = env.info().angular_velocity;
  ASSERT_GT(yaw_rate, 0.9);
  // Returns from the east wall (its face at x = 14.9) land on it within the range noise; placed
  // with the end-of-scan pose alone they would be smeared by up to 6 deg at 8 m.
  int on_wall = 0;
  double worst = 0.0;
  for (const common::LidarPoint& p : env.deskewedScan()) {
    if (p.x < 14.5 || std::fabs(p.y) > 4.5 || p.z < 0.1 || p.z > 1.8) continue;
    worst = std::max(worst, std::fabs(p.x - 14.9));
    ++on_wall;
  }
  ASSERT_GT(on_wall, 50);
  EXPECT_LT(worst, 0.06);
  // The map is built from the de-skewed scans: no occupied cell in front of the wall's face.
  const mapping::OccupancyGrid2D& grid = env.mapper().grid();
  int smeared = 0;
  for (double y = -3.9; y < 3.9; y += 0.2) {
    for (double x = 12.0; x < 14.6; x += 0.2) {
      smeared += grid.state(grid.cellOf(x, y)) == mapping::CellState::kOccupied;
    }
  }
  EXPECT_EQ(smeared, 0);
  EXPECT_EQ(grid.state(grid.cellOf(14.9, 0.1)), mapping::CellState::kOccupied);
}

TEST(ExplorationEnv, OneObstacleBandForCollisionGroundTruthAndMap) {
  const ExplorationEnvConfig config;
  EXPECT_EQ(config.sim.drive.body_clearance, config.mapper.projection.ground_tolerance);
  EXPECT_EQ(config.sim.drive.body_clearance, config.ground_truth.band_low);
  EXPECT_EQ(config.sim.drive.body_height, config.mapper.projection.obstacle_max_height);
  EXPECT_EQ(config.sim.drive.body_height, config.ground_truth.band_high);
  // Along y = -2.5 in the west hall: a 6 cm bump, a table (legs 1.8 x 1.2 m apart, top at
  // 0.7 m), then a 0.3 m box. The robot drives over the bump and under the table and hits the box;
  // the ground truth and the map agree on all three.
  auto world = std::make_shared<sim::World>(*halls());
  world->addBox("bump", -8.0, -2.5, 0.0, 0.3, 1.5, 0.06);
  for (int leg = 0; leg < 4; ++leg) {
    world->addBox("table_leg_" + std::to_string(leg), -6.0 + (leg % 2 == 0 ? -0.9 : 0.9),
                  -2.5 + (leg < 2 ? -0.6 : 0.6), 0.0, 0.05, 0.05, 0.7);
  }
  world->addBox("table_top", -6.0, -2.5, 0.0, 1.9, 1.3, 0.04, 0.7);
  world->addBox("box", -2.5, -2.5, 0.0, 0.5, 1.0, 0.3);
  const nn::ModelCard compact = card("compact");
  ExplorationEnv env(config, compact);
  env.reset(world, sim::Pose2{-10.0, -2.5, 0.0}, 6);
  const sim::GroundTruthMap& truth = env.groundTruth();
  EXPECT_EQ(truth.occupancyAt(-8.0, -2.5), 0);
  EXPECT_EQ(truth.occupancyAt(-6.0, -2.2), 0);
  EXPECT_EQ(truth.occupancyAt(-2.5, -2.5), 100);
  EnvStep s;
  for (int i = 0; i < 150 && !s.done; ++i) s = env.step(4, zeroTurn(compact));  // 0.8 m/s
  ASSERT_EQ(s.end, EpisodeEnd::kCollision);
  EXPECT_EQ(s.info.collided_with.rfind("box", 0), 0U) << s.info.collided_with;
  EXPECT_GT(s.info.pose.x, -4.0);  // past the bump and the table
  const mapping::OccupancyGrid2D& grid = env.mapper().grid();
  EXPECT_NE(grid.state(grid.cellOf(-6.0, -2.2)), mapping::CellState::kOccupied) << "table top";
  EXPECT_NE(grid.state(grid.cellOf(-8.0, -2.5)), mapping::CellState::kOccupied) << "bump";
  EXPECT_EQ(grid.state(grid.cellOf(-2.76, -2.5)), mapping::CellState::kOccupied) << "box face";
}

TEST(ExplorationEnv, ReturnsAreRememberedOnlyForTheMask) {
  const nn::ModelCard compact = card("compact");
  nn::ModelCard masked = compact;
  masked.action_mask = true;
  ExplorationEnvConfig on;
  on.remember_returns = true;
  ExplorationEnvConfig off;
  off.remember_returns = false;
  EXPECT_FALSE(ExplorationEnv(ExplorationEnvConfig{}, compact).remembersReturns());
  EXPECT_TRUE(ExplorationEnv(ExplorationEnvConfig{}, masked).remembersReturns());
  EXPECT_TRUE(ExplorationEnv(on, compact).remembersReturns());
  EXPECT_FALSE(ExplorationEnv(off, masked).remembersReturns());

  // a: told to remember; b: the masked card; c: not told, asked right after the reset (it turns
  // the memory on then); d: never asked. The same masks, and the gate changes nothing else.
  ExplorationEnv a(on, compact);
  ExplorationEnv b(ExplorationEnvConfig{}, masked);
  ExplorationEnv c(ExplorationEnvConfig{}, compact);
  ExplorationEnv d(ExplorationEnvConfig{}, compact);
  const sim::Pose2 start{-8.5, 2.0, 0.0};  // 1.2 m before the crate, facing it
  for (ExplorationEnv* env : {&a, &b, &c, &d}) env->reset(halls(), start, 5);
  std::size_t blocked = 0;
  std::size_t from_memory = 0;  // steps where the remembered returns add obstacles to the grid's
  exploration::ActionMasker grid_only(on.action_mask, compact.linear_actions,
                                      compact.angular_actions);
  for (int i = 0; i < 16 && !a.done(); ++i) {
    const std::vector<std::uint8_t> mask = a.actionMask();
    const sim::Pose2& pose = a.info().pose;
    grid_only.setObstacles(a.mapper().grid(), pose.x, pose.y, pose.yaw, {});
    from_memory += a.actionMasker().obstacleCount() > grid_only.obstacleCount() ? 1 : 0;
    ASSERT_EQ(b.actionMask(), mask) << "step " << i;
    ASSERT_EQ(c.actionMask(), mask) << "step " << i;
    ASSERT_EQ(b.actionMasker().obstacleCount(), a.actionMasker().obstacleCount());
    ASSERT_EQ(c.actionMasker().obstacleCount(), a.actionMasker().obstacleCount());
    blocked += static_cast<std::size_t>(std::count(mask.begin(), mask.end(), 0));
    const int linear = 0;  // 0.1 m/s: the fast actions stay masked by the crate
    const int angular = i < 8 ? zeroTurn(compact) : (i % 9);
    const EnvStep x = a.step(linear, angular);
    c.step(linear, angular);
    b.step(linear, angular);
    const EnvStep y = d.step(linear, angular);
    ASSERT_EQ(x.reward, y.reward);
    ASSERT_EQ(x.info.pose.x, y.info.pose.x);
    const nn::Tensor& ma = a.mapObservation();
    const nn::Tensor& md = d.mapObservation();
    ASSERT_EQ(std::vector<float>(ma.data(), ma.data() + ma.size()),
              std::vector<float>(md.data(), md.data() + md.size()));
  }
  EXPECT_GT(blocked, 0U);  // the crate and the walls mask something: the masks say something
  EXPECT_EQ(from_memory, 16U);
  EXPECT_TRUE(c.remembersReturns());
  // d was never asked at a reset: after a step it cannot give the mask it lacks the memory for.
  EXPECT_FALSE(d.remembersReturns());
  EXPECT_THROW(d.actionMask(), std::logic_error);
  d.reset(halls(), start, 5);
  EXPECT_NO_THROW(d.actionMask());
  EXPECT_TRUE(d.remembersReturns());
}

TEST(ExplorationEnv, RandomStartsAreReachableFreeAndSeeded) {
  sim::ProceduralWorldConfig world_config;
  world_config.size_x = 30.0;
  world_config.size_y = 30.0;
  world_config.seed = 11;
  const auto world = std::make_shared<const sim::World>(sim::generateProceduralWorld(world_config));
  ExplorationEnv a(ExplorationEnvConfig{}, card("compact"));
  ExplorationEnv b(ExplorationEnvConfig{}, card("compact"));
  a.reset(world, 21);
  b.reset(world, 21);
  EXPECT_EQ(a.info().pose.x, b.info().pose.x);
  EXPECT_EQ(a.info().pose.yaw, b.info().pose.yaw);
  EXPECT_TRUE(a.groundTruth().reachableAt(a.info().pose.x, a.info().pose.y));
  double moved = 0.0;
  for (std::uint64_t seed = 22; seed < 26; ++seed) {
    b.reset(world, seed);
    EXPECT_TRUE(b.groundTruth().reachableAt(b.info().pose.x, b.info().pose.y));
    moved += std::hypot(b.info().pose.x - a.info().pose.x, b.info().pose.y - a.info().pose.y);
  }
  EXPECT_GT(moved, 1.0);
}

TEST(ExplorationEnv, SameSeedAndActionsGiveBitIdenticalEpisodes) {
  sim::ProceduralWorldConfig world_config;
  world_config.size_x = 25.0;
  world_config.size_y = 25.0;
  world_config.seed = 4;
  world_config.pedestrians = 2;
  const auto world = std::make_shared<const sim::World>(sim::generateProceduralWorld(world_config));
  ExplorationEnv a(ExplorationEnvConfig{}, card("compact"));
  ExplorationEnv b(ExplorationEnvConfig{}, card("compact"));
  a.reset(world, 9);
  b.reset(world, 9);
  for (int i = 0; i < 20 && !a.done(); ++i) {
    const int li = i % 5;
    const int ai = (i * 7) % 9;
    const EnvStep x = a.step(li, ai);
    const EnvStep y = b.step(li, ai);
    ASSERT_EQ(x.reward, y.reward);
    ASSERT_EQ(x.done, y.done);
    ASSERT_EQ(x.info.pose.x, y.info.pose.x);
    const nn::Tensor& da = a.depthObservation();
    const nn::Tensor& db = b.depthObservation();
    ASSERT_EQ(std::vector<float>(da.data(), da.data() + da.size()),
              std::vector<float>(db.data(), db.data() + db.size()));
    const nn::Tensor& ma = a.mapObservation();
    const nn::Tensor& mb = b.mapObservation();
    ASSERT_EQ(std::vector<float>(ma.data(), ma.data() + ma.size()),
              std::vector<float>(mb.data(), mb.data() + mb.size()));
  }
}

}  // namespace
}  // namespace lidar_active_slam::learning
