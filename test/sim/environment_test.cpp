// The headless environment: determinism, resets, and a fixed-step regression that pins numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"

namespace lidar_active_slam::sim {
namespace {

std::shared_ptr<const World> proceduralWorld(std::uint64_t seed, int people) {
  ProceduralWorldConfig config;
  config.seed = seed;
  config.pedestrians = people;
  return std::make_shared<World>(generateProceduralWorld(config));
}

struct Episode {
  std::vector<StepResult> steps;
};

Episode run(std::shared_ptr<const World> world, std::uint64_t seed, int steps) {
  SimEnvironment env{SimConfig{}};
  env.reset(world, *world->start, seed);
  Episode episode;
  for (int i = 0; i < steps; ++i) {
    const Twist2 command{0.6 + 0.3 * std::sin(0.2 * i), 0.5 * std::cos(0.13 * i)};
    episode.steps.push_back(env.step(command));
  }
  return episode;
}

bool identical(const StepResult& a, const StepResult& b) {
  if (a.scan.points.size() != b.scan.points.size() || a.imu.size() != b.imu.size()) return false;
  for (std::size_t i = 0; i < a.scan.points.size(); ++i) {
    const common::LidarPoint& p = a.scan.points[i];
    const common::LidarPoint& q = b.scan.points[i];
    if (p.x != q.x || p.y != q.y || p.z != q.z || p.time != q.time || p.ring != q.ring ||
        p.intensity != q.intensity) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    if (a.imu[i].specific_force != b.imu[i].specific_force ||
        a.imu[i].angular_velocity != b.imu[i].angular_velocity) {
      return false;
    }
  }
  return a.pose.x == b.pose.x && a.pose.y == b.pose.y && a.pose.yaw == b.pose.yaw &&
         a.collision == b.collision;
}

TEST(SimEnvironment, SameSeedWorldAndCommandsGiveBitIdenticalOutput) {
  const auto world = proceduralWorld(3, 2);
  const Episode a = run(world, 17, 30);
  const Episode b = run(proceduralWorld(3, 2), 17, 30);  // a fresh copy of the same world
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    ASSERT_TRUE(identical(a.steps[i], b.steps[i])) << "step " << i;
  }
  const Episode c = run(world, 18, 30);
  EXPECT_FALSE(identical(a.steps.back(), c.steps.back())) << "another seed, other noise";
}

TEST(SimEnvironment, ResetRestartsTheEpisodeExactly) {
  const auto world = proceduralWorld(4, 1);
  SimEnvironment env{SimConfig{}};
  env.reset(world, *world->start, 5);
  const StepResult first = env.step(Twist2{0.5, 0.2});
  for (int i = 0; i < 10; ++i) env.step(Twist2{1.0, -0.3});
  env.reset(world, *world->start, 5);
  EXPECT_DOUBLE_EQ(env.time(), 0.0);
  EXPECT_TRUE(identical(env.step(Twist2{0.5, 0.2}), first));
}

TEST(SimEnvironment, StepReturnsOneRevolutionAndItsImuSamples) {
  const auto world = proceduralWorld(6, 0);
  SimEnvironment env{SimConfig{}};
  env.reset(world, *world->start, 1);
  for (int i = 0; i < 3; ++i) {
    const StepResult result = env.step(Twist2{0.3, 0.0});
    EXPECT_NEAR(result.time, 0.1 * (i + 1), 1e-12);
    EXPECT_NEAR(result.scan.stamp, 0.1 * i, 1e-12);
    ASSERT_EQ(result.imu.size(), 20U);
    EXPECT_NEAR(result.imu.back().stamp, result.time, 1e-12);
    EXPECT_GT(result.scan.points.size(), 20000U) << "a world with a floor returns most beams";
  }
}

TEST(SimEnvironment, RefusesBadConfigs) {
  SimConfig config;
  config.imu.rate = 150.0;  // 200 Hz physics cannot sample at 150 Hz
  EXPECT_THROW(SimEnvironment{config}, std::invalid_argument);
  config = SimConfig{};
  config.lidar.max_range = 0.1;
  EXPECT_THROW(SimEnvironment{config}, std::invalid_argument);
  config = SimConfig{};
  config.drive.skid_factor = 0.5;
  EXPECT_THROW(SimEnvironment{config}, std::invalid_argument);
  SimEnvironment env{SimConfig{}};
  EXPECT_THROW(env.reset(nullptr, Pose2{}, 0), std::invalid_argument);
}

TEST(SimEnvironment, RefusesBadStartsAndKeepsTheRunningEpisode) {
  auto world = std::make_shared<World>();
  world->addGroundPlane();
  world->addBox("pillar", 3.0, 0.0, 0.0, 1.0, 1.0, 2.0, 0.0);  // x 2.5 .. 3.5
  SimEnvironment env{SimConfig{}};
  env.reset(world, Pose2{0.0, 0.0, 0.0}, 1);
  for (int i = 0; i < 5; ++i) env.step(Twist2{0.5, 0.0});
  const Pose2 before = env.pose();
  const double time_before = env.time();
  ASSERT_GT(before.x, 0.1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Pose2& bad : {Pose2{nan, 0.0, 0.0}, Pose2{0.0, inf, 0.0}, Pose2{0.0, 0.0, nan}}) {
    EXPECT_THROW(env.reset(world, bad, 2), std::invalid_argument);
  }
  try {
    env.reset(world, Pose2{3.2, 0.1, 0.4}, 2);  // inside the pillar
    ADD_FAILURE() << "a start inside an obstacle was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("pillar"), std::string::npos) << error.what();
  }
  // A start whose body (0.612 m long) only touches the pillar's face is refused as well.
  EXPECT_THROW(env.reset(world, Pose2{2.3, 0.0, 0.0}, 2), std::invalid_argument);
  EXPECT_EQ(env.pose().x, before.x);
  EXPECT_EQ(env.time(), time_before);
  const StepResult next = env.step(Twist2{0.5, 0.0});
  EXPECT_FALSE(next.collision);
  EXPECT_GT(next.pose.x, before.x) << "the episode goes on after refused resets";
  env.reset(world, Pose2{1.5, 0.0, 0.0}, 2);  // free: the front is 0.69 m from the pillar
  EXPECT_EQ(env.time(), 0.0);
}

// Measured once with the code as committed (see the printf below); any change must be explained.
constexpr double kRegressionX = -5.563109913;
constexpr double kRegressionY = -1.011974519;
constexpr double kRegressionYaw = -2.360272287;
constexpr std::size_t kRegressionPoints = 468503;
// The range noise from ZigguratNormal (was std::normal_distribution: 3098832.814, a difference
// of 7.5 m over 468503 returns of 0.01 m noise, whose sum has a spread of 6.8 m).
constexpr double kRegressionRangeSum = 3098825.344;
constexpr double kRegressionFz = 9.813278986;
constexpr double kRegressionWz = -0.390017637;

// Pins the simulator's numbers for a fixed world, seed and command sequence. A change here means
// the simulation changed: check why before updating the constants.
TEST(SimEnvironment, FixedStepRegression) {
  const auto world = proceduralWorld(11, 1);
  const Episode episode = run(world, 2024, 20);
  const StepResult& last = episode.steps.back();
  std::size_t points = 0;
  double range_sum = 0.0;
  for (const StepResult& step : episode.steps) {
    points += step.scan.points.size();
    for (const common::LidarPoint& p : step.scan.points) {
      range_sum += std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    }
  }
  const ImuSample& imu = last.imu.back();
  std::printf("regression: x %.9f y %.9f yaw %.9f points %zu range_sum %.3f fz %.9f wz %.9f\n",
              last.pose.x, last.pose.y, last.pose.yaw, points, range_sum, imu.specific_force.z(),
              imu.angular_velocity.z());
  EXPECT_NEAR(last.pose.x, kRegressionX, 1e-9);
  EXPECT_NEAR(last.pose.y, kRegressionY, 1e-9);
  EXPECT_NEAR(last.pose.yaw, kRegressionYaw, 1e-9);
  EXPECT_EQ(points, kRegressionPoints);
  EXPECT_NEAR(range_sum, kRegressionRangeSum, 1e-6 * static_cast<double>(points));
  EXPECT_NEAR(imu.specific_force.z(), kRegressionFz, 1e-9);
  EXPECT_NEAR(imu.angular_velocity.z(), kRegressionWz, 1e-9);
}

}  // namespace
}  // namespace lidar_active_slam::sim
