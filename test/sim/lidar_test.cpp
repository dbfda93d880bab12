// VLP-16 ray casting against the analytic box room: every beam, at rest and while turning.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "box_room_world.hpp"
#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"

namespace lidar_active_slam::sim {
namespace {

const common::BoxRoom kRoom{-7.0, 9.0, -4.0, 5.0, 3.0};

SimConfig noiseFreeConfig() {
  SimConfig config;
  config.add_ground_plane = false;
  config.lidar.range_noise_stddev = 0.0;
  return config;
}

struct Residuals {
  double max_error = 0.0;
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t count = 0;
};

/// Compares each point's range with the analytic room seen from the pose at the point's time.
Residuals compare(const common::LidarScan& scan, const SimConfig& config, const Pose2& start,
                  double yaw_rate, double speed = 0.0) {
  Residuals r;
  const LidarRayCaster lidar(config.lidar);
  for (const common::LidarPoint& p : scan.points) {
    const int firing = static_cast<int>(std::lround(p.time * config.lidar.rate * lidar.firings()));
    const double yaw = start.yaw + yaw_rate * p.time;
    const double azimuth = yaw - 2.0 * M_PI * firing / lidar.firings();
    // Constant speed and yaw rate from the scan start: a straight line or an exact arc.
    const double x = yaw_rate == 0.0
                         ? start.x + speed * p.time * std::cos(start.yaw)
                         : start.x + speed / yaw_rate * (std::sin(yaw) - std::sin(start.yaw));
    const double y = yaw_rate == 0.0
                         ? start.y + speed * p.time * std::sin(start.yaw)
                         : start.y - speed / yaw_rate * (std::cos(yaw) - std::cos(start.yaw));
    const double expected = common::boxRoomRange(kRoom, x, y, config.lidar.mount_xyz.z(), azimuth,
                                                 lidar.elevation(p.ring));
    const double range = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    const double error = range - expected;
    r.max_error = std::max(r.max_error, std::fabs(error));
    r.sum += error;
    r.sum2 += error * error;
    ++r.count;
  }
  return r;
}

TEST(LidarRayCaster, EveryBeamMatchesTheAnalyticBoxRoomAtRest) {
  const SimConfig config = noiseFreeConfig();
  SimEnvironment env(config);
  const Pose2 start{1.5, -0.5, 0.3};
  env.reset(testing::boxRoomWorld(kRoom), start, 7);
  const StepResult result = env.step(Twist2{});
  const common::LidarScan& scan = result.scan;
  ASSERT_EQ(scan.points.size(), 16U * 1800U) << "a closed room returns every beam";
  EXPECT_DOUBLE_EQ(scan.stamp, 0.0);
  EXPECT_TRUE(scan.has_ring);
  EXPECT_TRUE(scan.has_time);
  std::set<std::pair<int, int>> seen;
  for (const common::LidarPoint& p : scan.points) {
    const int firing = static_cast<int>(std::lround(p.time * 10.0 * 1800));
    seen.insert({firing, p.ring});
    ASSERT_LT(p.ring, 16);
    ASSERT_GE(p.time, 0.0F);
    ASSERT_LT(p.time, 0.1F);
    // Ring 0 is the lowest beam: -15 deg.
    const double elevation = std::atan2(p.z, std::hypot(p.x, p.y));
    ASSERT_NEAR(elevation, -M_PI / 12 + p.ring * M_PI / 6 / 15, 1e-4);
  }
  EXPECT_EQ(seen.size(), 16U * 1800U);
  const Residuals r = compare(scan, config, start, 0.0);
  EXPECT_LT(r.max_error, 1e-3) << "over " << r.count << " beams";
}

TEST(LidarRayCaster, RestingScansRepeatExactly) {
  SimEnvironment env(noiseFreeConfig());
  env.reset(testing::boxRoomWorld(kRoom), Pose2{0.0, 0.0, 0.0}, 1);
  const common::LidarScan a = env.step(Twist2{}).scan;
  const common::LidarScan b = env.step(Twist2{}).scan;
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_DOUBLE_EQ(b.stamp, 0.1);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].x, b.points[i].x);
    ASSERT_EQ(a.points[i].y, b.points[i].y);
    ASSERT_EQ(a.points[i].z, b.points[i].z);
  }
}

TEST(LidarRayCaster, TurningScanIsCastFromThePoseOfEachFiring) {
  const SimConfig config = noiseFreeConfig();
  SimEnvironment env(config);
  env.reset(testing::boxRoomWorld(kRoom), Pose2{0.5, 0.5, 0.0}, 3);
  const Twist2 turn{0.0, 1.0};
  for (int i = 0; i < 5; ++i) env.step(turn);  // past the acceleration ramp
  ASSERT_DOUBLE_EQ(env.twist().angular, 1.0);
  const Pose2 start = env.pose();
  const StepResult result = env.step(turn);
  EXPECT_NEAR(result.scan.stamp, 0.5, 1e-12);
  // With the pose of each firing the ranges are exact ...
  const Residuals moving = compare(result.scan, config, start, 1.0);
  EXPECT_LT(moving.max_error, 1e-3);
  // ... while the pose at the scan start (no motion) misses by a lot: the distortion is real.
  const Residuals frozen = compare(result.scan, config, start, 0.0);
  EXPECT_GT(frozen.max_error, 0.3);
}

TEST(LidarRayCaster, DrivingScanIsCastFromThePoseOfEachFiring) {
  const SimConfig config = noiseFreeConfig();
  SimEnvironment env(config);
  env.reset(testing::boxRoomWorld(kRoom), Pose2{-5.0, -1.0, 0.2}, 3);
  const Twist2 drive{1.5, 0.0};
  for (int i = 0; i < 10; ++i) env.step(drive);  // 1 s: past the 0.75 s ramp
  ASSERT_DOUBLE_EQ(env.twist().linear, 1.5);
  const Pose2 start = env.pose();
  const StepResult result = env.step(drive);
  EXPECT_LT(compare(result.scan, config, start, 0.0, 1.5).max_error, 1e-3);
  EXPECT_GT(compare(result.scan, config, start, 0.0, 0.0).max_error, 0.1);
}

TEST(LidarRayCaster, RangeNoiseIsGaussianWithTheConfiguredSpread) {
  SimConfig config = noiseFreeConfig();
  config.lidar.range_noise_stddev = 0.02;
  SimEnvironment env(config);
  const Pose2 start{-1.0, 1.0, 1.0};
  env.reset(testing::boxRoomWorld(kRoom), start, 11);
  const Residuals r = compare(env.step(Twist2{}).scan, config, start, 0.0);
  const double n = static_cast<double>(r.count);
  const double mean = r.sum / n;
  const double stddev = std::sqrt(r.sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.001);
  EXPECT_NEAR(stddev, 0.02, 0.001);
}

TEST(LidarRayCaster, RangeLimitsDropReturns) {
  SimConfig config = noiseFreeConfig();
  config.lidar.max_range = 5.0;
  SimEnvironment env(config);
  env.reset(testing::boxRoomWorld(kRoom), Pose2{}, 1);
  const common::LidarScan scan = env.step(Twist2{}).scan;
  EXPECT_LT(scan.points.size(), 16U * 1800U);
  EXPECT_GT(scan.points.size(), 1000U);
  for (const common::LidarPoint& p : scan.points) {
    EXPECT_LE(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 5.0F + 1e-4F);
  }
}

TEST(LidarRayCaster, SomethingCloserThanMinRangeBlocksTheBeam) {
  const SimConfig config = noiseFreeConfig();
  auto world = testing::boxRoomWorld(kRoom);
  // A post 0.34 m in front of the sensor, just clear of the body (its front is at 0.306 m): inside
  // min_range, so no return, and no wall behind it.
  world->addBox("post", 0.36, 0.0, 0.0, 0.04, 0.12, 3.0);
  SimEnvironment env(config);
  env.reset(world, Pose2{}, 1);
  const common::LidarScan scan = env.step(Twist2{}).scan;
  EXPECT_LT(scan.points.size(), 16U * 1800U);
  for (const common::LidarPoint& p : scan.points) {
    ASSERT_FALSE(std::fabs(std::atan2(p.y, p.x)) < 0.1) << "a return from behind the post";
  }
}

TEST(LidarRayCaster, OtherSensorsByConfiguration) {
  // An RS-Helios-16P-like sensor and a 32-beam sensor, through the same code.
  SimConfig config = noiseFreeConfig();
  config.lidar.rings = 32;
  config.lidar.lowest_elevation = -25.0 * M_PI / 180.0;
  config.lidar.highest_elevation = 15.0 * M_PI / 180.0;
  config.lidar.firings_per_revolution = 1000;
  SimEnvironment env(config);
  const Pose2 start{0.0, 0.0, 0.0};
  env.reset(testing::boxRoomWorld(kRoom), start, 1);
  const common::LidarScan scan = env.step(Twist2{}).scan;
  EXPECT_EQ(scan.points.size(), 32U * 1000U);
  EXPECT_LT(compare(scan, config, start, 0.0).max_error, 1e-3);
}

/// Sensor poses of a robot driving a curve through a procedural world, one per firing.
std::vector<Eigen::Isometry3f, Eigen::aligned_allocator<Eigen::Isometry3f>> curveOfSensors(
    const Pose2& start, int count) {
  std::vector<Eigen::Isometry3f, Eigen::aligned_allocator<Eigen::Isometry3f>> sensors;
  for (int k = 0; k < count; ++k) {
    const double t = 1e-4 * k;
    const double yaw = start.yaw + 2.0 * t;
    sensors.push_back(Eigen::Isometry3f(
        Eigen::Translation3f(static_cast<float>(start.x + 1.5 * t * std::cos(yaw)),
                             static_cast<float>(start.y + 1.5 * t * std::sin(yaw)), 0.32F) *
        Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ())));
  }
  return sensors;
}

// castFirings traces a step's firings ring by ring across them; one firing per call is the fan
// of one firing's elevations per packet (the simulator before 2026-12-18). Both must give the
// same returns in the same order (the noise stream is drawn in firing order), the ranges equal up
// to Embree's float rounding, and each range must be the single-ray reference's.
TEST(LidarRayCaster, FiringsCastRingByRingMatchOneFiringAtATimeAndSingleRays) {
  ProceduralWorldConfig generator;
  generator.seed = 8;
  World world = generateProceduralWorld(generator);
  world.addGroundPlane();
  RayScene scene(world, 32);
  scene.setPedestrians({Capsule{{1.0F, 1.0F, 0.3F}, {1.0F, 1.0F, 1.4F}, 0.3F}});
  LidarConfig config;
  config.body_occlusion = true;
  LidarRayCaster together(config);
  LidarRayCaster alone(config);
  const Pose2 start = world.start ? *world.start : Pose2{};
  for (const int block : {90, 13, 1800}) {
    const auto sensors = curveOfSensors(start, config.firings_per_revolution);
    std::mt19937_64 rng_together(5);
    std::mt19937_64 rng_alone(5);
    common::LidarScan a = together.emptyScan(0.0);
    common::LidarScan b = alone.emptyScan(0.0);
    for (int first = 0; first < config.firings_per_revolution; first += block) {
      const int count = std::min(block, config.firings_per_revolution - first);
      together.castFirings(scene, sensors.data() + first, first, count, &rng_together, &a);
    }
    for (int firing = 0; firing < config.firings_per_revolution; ++firing) {
      alone.castFirings(scene, sensors.data() + firing, firing, 1, &rng_alone, &b);
    }
    ASSERT_EQ(a.points.size(), b.points.size()) << "block " << block;
    ASSERT_GT(a.points.size(), 10000U);
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      const common::LidarPoint& p = a.points[i];
      const common::LidarPoint& q = b.points[i];
      ASSERT_EQ(p.ring, q.ring);
      ASSERT_EQ(p.time, q.time);
      ASSERT_NEAR(p.x, q.x, 1e-4F);
      ASSERT_NEAR(p.y, q.y, 1e-4F);
      ASSERT_NEAR(p.z, q.z, 1e-4F);
      ASSERT_NEAR(p.intensity, q.intensity, 1e-2F);
    }
    // Noise-free, every return against one rtcIntersect1 ray from that firing's pose.
    LidarConfig exact = config;
    exact.range_noise_stddev = 0.0;
    exact.body_occlusion = false;
    LidarRayCaster lidar(exact);
    std::mt19937_64 rng(1);
    common::LidarScan scan = lidar.emptyScan(0.0);
    for (int first = 0; first < exact.firings_per_revolution; first += block) {
      const int count = std::min(block, exact.firings_per_revolution - first);
      lidar.castFirings(scene, sensors.data() + first, first, count, &rng, &scan);
    }
    std::size_t returns = 0;
    const double step = 1.0 / (exact.rate * exact.firings_per_revolution);
    for (const common::LidarPoint& p : scan.points) {
      const auto firing = static_cast<std::size_t>(std::lround(p.time / step));
      const Eigen::Isometry3f& sensor = sensors[firing];
      const float range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      const Eigen::Vector3f direction =
          sensor.rotation() * (Eigen::Vector3f(p.x, p.y, p.z) / range);
      const float single =
          scene.cast(sensor.translation(), direction, 0.0F, static_cast<float>(exact.max_range));
      ASSERT_NEAR(range, single, 1e-4F) << "firing " << firing << " ring " << p.ring;
      ++returns;
    }
    EXPECT_GT(returns, 10000U);
  }
}

}  // namespace
}  // namespace lidar_active_slam::sim
