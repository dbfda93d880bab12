#include "lidar_active_slam/exploration/headless_exploration.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lidar_active_slam/exploration/policy_agent.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"

namespace lidar_active_slam::exploration {
namespace {

TEST(HeadlessExploration, TheFrontierAgentExploresASmallWorldWithoutTouchingAnything) {
  sim::ProceduralWorldConfig procedural;
  procedural.size_x = 20.0;
  procedural.size_y = 20.0;
  procedural.seed = 5;
  auto world = std::make_shared<sim::World>(sim::generateProceduralWorld(procedural));
  mapping::OccupancyMapperConfig mapper;
  mapper.octomap.enabled = false;
  HeadlessExploration env(sim::SimConfig{}, mapper);
  env.reset(world, *world->start, 1, 0.0);
  EXPECT_GT(env.explorableArea(), 100.0);
  FrontierAgent agent{FrontierExplorerConfig{}};
  RunRecord record;
  EpisodeOptions options;
  options.time_limit = 60.0;
  const EpisodeResult r = runEpisode(&env, &agent, options, &record);
  EXPECT_EQ(r.collisions, 0) << r.hit;
  EXPECT_NE(r.ended, "collision");
  EXPECT_GT(r.trajectory_length, 5.0);
  ASSERT_GE(record.samples().size(), 3U);
  EXPECT_GT(record.samples().back().explored_area, record.samples().front().explored_area);
  EXPECT_GT(r.rho, 0.3);
  EXPECT_LE(r.rho, 1.0);
  EXPECT_LE(r.explored_area, r.explorable_area + 1e-6);
  if (r.success) {
    EXPECT_GE(r.rho, 0.9);
  }
}

TEST(HeadlessExploration, ThePeopleGuardSlowsAndStepsThePolicyOutOfPeoplesWay) {
  // evaluate --people-guard on: the shipped guided policy among people walking corridor loops;
  // the guide's people layer changes some of its commands, and with the guard off none is.
  sim::ProceduralWorldConfig procedural;
  procedural.size_x = 20.0;
  procedural.size_y = 20.0;
  procedural.seed = 5;
  procedural.pedestrians = 3;
  auto world = std::make_shared<sim::World>(sim::generateProceduralWorld(procedural));
  ASSERT_FALSE(world->pedestrians.empty());
  mapping::OccupancyMapperConfig mapper;
  mapper.octomap.enabled = false;
  const std::string card = std::string(LAS_SOURCE_DIR) + "/models/trained_guided.yaml";
  long changed[2] = {0, 0};
  for (const bool guard : {false, true}) {
    HeadlessExploration env(sim::SimConfig{}, mapper);
    env.reset(world, *world->start, 1, 0.0);
    PolicyAgent agent(card, std::nullopt, ActionMaskConfig{}, guard);
    EXPECT_EQ(agent.peopleGuard(), guard);
    RunRecord record;
    EpisodeOptions options;
    options.time_limit = 40.0;
    const EpisodeResult r = runEpisode(&env, &agent, options, &record);
    EXPECT_GT(r.trajectory_length, 2.0);
    changed[guard ? 1 : 0] = agent.dodgedDecisions() + agent.slowedDecisions();
  }
  EXPECT_EQ(changed[0], 0);
  EXPECT_GT(changed[1], 0) << "nobody came near in 40 s: the test world needs its people nearer";
}

TEST(StallWatch, TheExplorerTakesOverAfterTheWindowWithoutProgressForTheTakeover) {
  StallFallbackConfig config;
  config.enabled = true;
  config.window = 15.0;
  config.distance = 0.5;
  config.takeover = 10.0;
  StallWatch watch(config);
  // Turning on the spot (no progress) from t = 0: the policy until 15 s, the explorer until 25 s.
  double first = -1.0;
  double last = -1.0;
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.1 * i;
    if (watch.update(t, 1.0, 2.0)) {
      if (first < 0.0) first = t;
      last = t;
    }
  }
  EXPECT_NEAR(first, 15.0, 0.051);
  EXPECT_NEAR(last, 24.9, 0.051);
  EXPECT_EQ(watch.takeovers(), 1);
  // Progress keeps the explorer out: 0.6 m every 10 s never stalls.
  StallWatch moving(config);
  for (int i = 0; i <= 1000; ++i) {
    EXPECT_FALSE(moving.update(0.1 * i, 0.006 * i, 0.0)) << 0.1 * i;
  }
  // Off: never; a bad config is refused by name.
  StallFallbackConfig off = config;
  off.enabled = false;
  StallWatch never(off);
  for (int i = 0; i <= 400; ++i) EXPECT_FALSE(never.update(0.1 * i, 0.0, 0.0));
  StallFallbackConfig bad = config;
  bad.window = 0.0;
  EXPECT_THROW(StallWatch{bad}, std::invalid_argument);
  bad = config;
  bad.takeover = std::nan("");
  EXPECT_THROW(StallWatch{bad}, std::invalid_argument);
  // Time going back in the middle of a takeover (a simulator reset) ends it and starts afresh.
  StallWatch reset_by_time(config);
  for (int i = 0; i <= 160; ++i) reset_by_time.update(0.1 * i, 0.0, 0.0);
  ASSERT_TRUE(reset_by_time.update(16.1, 0.0, 0.0));  // taking over since 15 s
  EXPECT_FALSE(reset_by_time.update(1.0, 0.0, 0.0));
  EXPECT_FALSE(reset_by_time.update(15.9, 0.0, 0.0));
  EXPECT_TRUE(reset_by_time.update(16.0, 0.0, 0.0));
  // A new episode starts the clock afresh.
  watch.reset();
  EXPECT_FALSE(watch.update(100.0, 5.0, 5.0));
  EXPECT_FALSE(watch.update(114.0, 5.0, 5.0));
  EXPECT_TRUE(watch.update(115.0, 5.0, 5.0));
}

TEST(HeadlessExploration, TheLioEstimateDrivesAShortRunAndItsDriftIsReported) {
  // evaluate --pose lio: the mapper and the explorer get the LIO's pose from the simulated VLP-16
  // and IMU; the ground truth scores the run and measures the estimate's drift.
  sim::ProceduralWorldConfig procedural;
  procedural.size_x = 20.0;
  procedural.size_y = 20.0;
  procedural.seed = 5;
  auto world = std::make_shared<sim::World>(sim::generateProceduralWorld(procedural));
  mapping::OccupancyMapperConfig mapper;
  mapper.octomap.enabled = false;
  HeadlessExploration env(sim::SimConfig{}, mapper, lio::LioConfig{});
  ASSERT_TRUE(env.usesLio());
  env.reset(world, *world->start, 1, 0.0);
  FrontierAgent agent{FrontierExplorerConfig{}};
  RunRecord record;
  EpisodeOptions options;
  options.time_limit = 12.0;
  const EpisodeResult r = runEpisode(&env, &agent, options, &record);
  EXPECT_TRUE(r.lio);
  EXPECT_NE(r.ended, "collision") << r.hit;
  EXPECT_GT(env.lioTracked(), 80U);     // of 120 sweeps, the rest spent initialising at rest
  EXPECT_GT(r.trajectory_length, 3.0);  // it drove on the estimate
  EXPECT_GT(r.rho, 0.1);
  // The drift is the estimate against the ground truth: measured, and small on a short run.
  EXPECT_GT(r.pose_error_max, 0.0);
  EXPECT_LE(r.pose_error_final, r.pose_error_max);
  EXPECT_LT(r.pose_error_max, 0.5);
  // Without the LIO the estimate is the ground truth.
  HeadlessExploration truth(sim::SimConfig{}, mapper);
  truth.reset(world, *world->start, 1, 0.0);
  const ExplorationStep& step = truth.step(sim::Twist2{0.5, 0.0});
  EXPECT_EQ(step.estimate.x, step.pose.x);
  EXPECT_EQ(step.estimate.yaw, step.pose.yaw);
  EXPECT_FALSE(truth.usesLio());
}

TEST(HeadlessExploration, RandomStartsAreFreeAndSeeded) {
  sim::GroundTruthMap truth;
  truth.width = 100;
  truth.height = 100;
  truth.resolution = 0.1;
  truth.occupancy.assign(100 * 100, 0);
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 50; ++x) truth.occupancy[static_cast<std::size_t>(y) * 100 + x] = 100;
  }
  const sim::Pose2 a = randomStart(truth, 0.5, 3);
  const sim::Pose2 b = randomStart(truth, 0.5, 3);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.yaw, b.yaw);
  EXPECT_GE(a.x, 5.5);  // half a metre clear of the occupied half
  truth.occupancy.assign(100 * 100, 100);
  EXPECT_THROW(randomStart(truth, 0.5, 3), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::exploration
