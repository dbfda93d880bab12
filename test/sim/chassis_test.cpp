// Chassis motion beyond the planar drive (vibration, bumps, ramps), the IMU derived from it, and
// the robot's body occluding the lowest rings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <utility>

#include "lidar_active_slam/sim/chassis_motion.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"

namespace lidar_active_slam::sim {
namespace {

std::shared_ptr<World> flatWorld() {
  auto world = std::make_shared<World>();
  world->addGroundPlane();
  world->addBox("far_wall", 30.0, 0.0, 0.0, 0.5, 40.0, 3.0);
  return world;
}

SimConfig noiseFree() {
  SimConfig config;
  config.imu.accel_noise_density = 0.0;
  config.imu.gyro_noise_density = 0.0;
  config.imu.accel_bias_random_walk = 0.0;
  config.imu.gyro_bias_random_walk = 0.0;
  config.imu.accel_bias_initial_stddev = 0.0;
  config.imu.gyro_bias_initial_stddev = 0.0;
  config.imu.mount_xyz = Eigen::Vector3d(0.1, -0.05, 0.15);  // a lever arm
  config.lidar.range_noise_stddev = 0.0;
  return config;
}

Twist2 wiggle(int i) { return Twist2{0.8 + 0.6 * std::sin(0.05 * i), 0.7 * std::cos(0.031 * i)}; }

// With the chassis on but nothing to move it, the IMU from differentiating the pose agrees with
// the planar model's closed form (lever arm, centripetal and tangential terms included).
TEST(Chassis, FlatChassisImuMatchesTheClosedForm) {
  SimConfig planar = noiseFree();
  SimConfig lifted = planar;
  lifted.chassis.enabled = true;
  const auto world = flatWorld();
  SimEnvironment a(planar), b(lifted);
  a.reset(world, Pose2{}, 3);
  b.reset(world, Pose2{}, 3);
  int samples = 0;
  for (int i = 0; i < 800; ++i) {
    a.setCommand(wiggle(i / 20));
    b.setCommand(wiggle(i / 20));
    const TickResult ta = a.tick();
    const TickResult tb = b.tick();
    ASSERT_EQ(ta.imu.has_value(), tb.imu.has_value());
    if (!ta.imu) continue;
    ++samples;
    EXPECT_LT((ta.imu->specific_force - tb.imu->specific_force).norm(), 2e-4) << i;
    EXPECT_LT((ta.imu->angular_velocity - tb.imu->angular_velocity).norm(), 1e-7) << i;
  }
  EXPECT_GT(samples, 300);
  EXPECT_NEAR(b.pose3().translation().z(), 0.0, 1e-12);
}

// Strapdown integration of the noise-free IMU over a drive across a ramp with vibration and bumps
// reproduces the ground truth's height, roll and pitch: the IMU and the pose tell one story.
TEST(Chassis, StrapdownOfTheImuFollowsTheTiltedGroundTruth) {
  SimConfig config = noiseFree();
  config.chassis.enabled = true;
  config.chassis.vibration_roll = 0.004;
  config.chassis.vibration_pitch = 0.006;
  config.chassis.vibration_heave = 0.003;
  config.chassis.bump_spacing = 2.0;
  config.chassis.bump_height = 0.02;
  auto world = flatWorld();
  world->ramps.push_back(Ramp{8.0, 0.3, 1.0, 3.0, 0.2});
  SimEnvironment env(config);
  env.reset(world, Pose2{}, 5);
  const double g = config.imu.gravity;
  const Eigen::Isometry3d mount = env.imu().mount();
  // State of the IMU point: world position, velocity, orientation of base_link.
  Eigen::Isometry3d start = env.pose3();
  Eigen::Matrix3d rotation = start.rotation();
  Eigen::Vector3d position = start * mount.translation();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double last_stamp = 0.0;
  double max_z = 0.0, max_tilt = 0.0;
  for (int i = 0; i < 200 * 12; ++i) {
    env.setCommand(Twist2{1.2, 0.0});
    const TickResult tick = env.tick();
    if (!tick.imu) continue;
    const double dt = tick.imu->stamp - last_stamp;
    last_stamp = tick.imu->stamp;
    // The sample at the end of the interval (the simulator's convention): semi-implicit Euler.
    const Eigen::Vector3d w = mount.rotation() * tick.imu->angular_velocity;
    rotation = rotation * Eigen::AngleAxisd(w.norm() * dt, w.normalized()).toRotationMatrix();
    const Eigen::Vector3d a =
        rotation * (mount.rotation() * tick.imu->specific_force) - Eigen::Vector3d(0, 0, g);
    velocity += a * dt;
    position += velocity * dt;
    const Eigen::Isometry3d truth = env.pose3();
    max_z = std::max(max_z, truth.translation().z());
    const Eigen::AngleAxisd error(rotation.transpose() * truth.rotation());
    max_tilt = std::max(max_tilt, std::acos(std::min(1.0, truth.rotation()(2, 2))));
    ASSERT_LT(error.angle(), 2e-3) << "at " << tick.imu->stamp;
    ASSERT_NEAR(position.z(), (truth * mount.translation()).z(), 0.03) << "at " << tick.imu->stamp;
  }
  EXPECT_GT(max_z, 0.19);     // it crossed the plateau
  EXPECT_GT(max_tilt, 0.05);  // and its slopes (~6 deg)
  EXPECT_NEAR(env.pose().x, 13.0, 2.0);
}

TEST(Chassis, StandingOnASlopeTheAccelerometerSeesGravityTilted) {
  SimConfig config = noiseFree();
  config.chassis.enabled = true;
  auto world = flatWorld();
  world->ramps.push_back(Ramp{0.0, 0.0, 1.0, 3.0, 0.2});
  SimEnvironment env(config);
  env.reset(world, Pose2{2.5, 0.0, 0.0}, 1);  // on the slope, facing down it
  TickResult tick;
  while (!tick.imu) tick = env.tick();
  const Eigen::Isometry3d pose = env.pose3();
  EXPECT_GT(pose.translation().z(), 0.02);
  EXPECT_LT(pose.translation().z(), 0.2);
  EXPECT_GT(pose.rotation()(0, 2), 0.02);  // nose down: body x points below the horizon
  const Eigen::Vector3d expected =
      env.imu().mount().rotation().transpose() *
      (pose.rotation().transpose() * Eigen::Vector3d(0, 0, config.imu.gravity));
  EXPECT_LT((tick.imu->specific_force - expected).norm(), 1e-6);
  EXPECT_LT(tick.imu->angular_velocity.norm(), 1e-9);
  // The wheels sample the ramp's own height function.
  EXPECT_NEAR(world->groundHeight(2.5, 0.0), world->ramps[0].heightAt(2.5, 0.0), 1e-15);
}

TEST(Chassis, VibrationGrowsWithSpeedAndStopsAtRest) {
  ChassisConfig config;
  config.enabled = true;
  config.vibration_roll = 0.01;
  ChassisMotion motion(config, DriveConfig{});
  double at_rest = 0.0, driving = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.001 * i;
    const auto roll = [&](double speed) {
      const Eigen::Matrix3d r = motion.pose(Pose2{}, speed, t).rotation();
      return std::fabs(std::atan2(r(2, 1), r(2, 2)));
    };
    at_rest = std::max(at_rest, roll(0.0));
    driving = std::max(driving, roll(1.8));
  }
  EXPECT_EQ(at_rest, 0.0);
  EXPECT_GT(driving, 0.004);
  EXPECT_LE(driving, 0.0100001);
}

TEST(Chassis, BumpsAreSmoothDiscsAtTheConfiguredSpacing) {
  ChassisConfig config;
  config.bump_spacing = 3.0;
  config.bump_height = 0.02;
  config.bump_radius = 0.15;
  ChassisMotion motion(config, DriveConfig{});
  // Sampled finely over a 30 x 30 m patch: one bump in each of the 100 cells of 3 m, peaking at
  // its height.
  std::set<std::pair<int, int>> cells_with_bump;
  double highest = 0.0;
  for (double x = 0.01; x < 30.0; x += 0.02) {
    for (double y = 0.01; y < 30.0; y += 0.02) {
      const double h = motion.bumpHeight(x, y);
      ASSERT_GE(h, 0.0);
      ASSERT_LE(h, 0.02);
      highest = std::max(highest, h);
      if (h > 0.01) cells_with_bump.insert({static_cast<int>(x / 3.0), static_cast<int>(y / 3.0)});
    }
  }
  EXPECT_GT(highest, 0.0199);
  EXPECT_EQ(cells_with_bump.size(), 100U);
  config.bump_spacing = 0.0;
  EXPECT_EQ(ChassisMotion(config, DriveConfig{}).bumpHeight(1.0, 2.0), 0.0);
}

TEST(Chassis, RampMeshMatchesItsHeightFunction) {
  auto world = std::make_shared<World>();
  world->addGroundPlane();
  const Ramp ramp{1.0, -2.0, 1.0, 3.0, 0.2};
  world->ramps.push_back(ramp);
  RayScene scene(*world, 32);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coordinate(-5.0, 5.0);
  double worst = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double x = ramp.x + coordinate(rng), y = ramp.y + coordinate(rng);
    const Eigen::Vector3f origin(static_cast<float>(x), static_cast<float>(y), 5.0F);
    const Eigen::Vector3f down(0.0F, 0.0F, -1.0F);
    float range = 0.0F, cos_incidence = 0.0F;
    scene.castBundle(origin, &down, 1, 0.0F, 10.0F, &range, &cos_incidence);
    ASSERT_TRUE(std::isfinite(range));
    worst = std::max(worst, std::fabs((5.0 - range) - world->groundHeight(x, y)));
  }
  EXPECT_LT(worst, 3e-3);
  EXPECT_NEAR(ramp.heightAt(ramp.x, ramp.y), 0.2, 1e-15);
  EXPECT_EQ(ramp.heightAt(ramp.x + 4.0, ramp.y), 0.0);
}

TEST(Chassis, ProceduralRampsAreClearOfShapesAndLeaveTheRestOfTheWorldAlone) {
  ProceduralWorldConfig config;
  config.size_x = 80.0;
  config.size_y = 80.0;
  config.seed = 4;
  const World plain = generateProceduralWorld(config);
  config.ramps = 12;
  const World ramped = generateProceduralWorld(config);
  EXPECT_TRUE(plain.ramps.empty());
  EXPECT_GE(ramped.ramps.size(), 6U);
  ASSERT_EQ(plain.shapes.size(), ramped.shapes.size());
  for (std::size_t i = 0; i < plain.shapes.size(); ++i) {
    EXPECT_TRUE(plain.shapes[i].pose.isApprox(ramped.shapes[i].pose));
  }
  for (const Ramp& ramp : ramped.ramps) {
    EXPECT_GT(std::hypot(ramp.x - ramped.start->x, ramp.y - ramped.start->y), ramp.outerRadius());
    // No point of the plateau (and half a metre round it) lies inside an obstacle's footprint.
    for (double dx = -1.5; dx <= 1.5; dx += 0.1) {
      for (double dy = -1.5; dy <= 1.5; dy += 0.1) {
        if (std::hypot(dx, dy) > ramp.plateau_radius + 0.5) continue;
        for (const WorldShape& shape : ramped.shapes) {
          if (shape.type != ShapeType::kBox && shape.type != ShapeType::kCylinder) continue;
          const Eigen::Vector3d local =
              shape.pose.inverse() *
              Eigen::Vector3d(ramp.x + dx, ramp.y + dy, shape.pose.translation().z());
          const bool inside = shape.type == ShapeType::kCylinder
                                  ? std::hypot(local.x(), local.y()) < shape.radius
                                  : std::fabs(local.x()) < 0.5 * shape.size.x() &&
                                        std::fabs(local.y()) < 0.5 * shape.size.y();
          ASSERT_FALSE(inside) << shape.name << " under the ramp at " << ramp.x << " " << ramp.y;
        }
      }
    }
  }
  config.ramp_run = 1.0;  // 0.2 over 1 m is no longer gentle
  EXPECT_FALSE(config.validate().empty());
}

TEST(Chassis, BodyOccludesTheLowestRings) {
  SimConfig open = noiseFree();
  SimConfig occluded = open;
  occluded.lidar.body_occlusion = true;
  const auto world = flatWorld();
  SimEnvironment a(open), b(occluded);
  a.reset(world, Pose2{}, 1);
  b.reset(world, Pose2{}, 1);
  const StepResult sa = a.step(Twist2{});
  const StepResult sb = b.step(Twist2{});
  const auto count = [](const StepResult& s, int ring) {
    int n = 0;
    for (const common::LidarPoint& p : s.scan.points) n += p.ring == ring ? 1 : 0;
    return n;
  };
  EXPECT_GT(count(sa, 0), 1700);  // without the body, ring 0 sees the ground all round
  EXPECT_EQ(count(sb, 0), 0);     // the chassis top (7.5 cm below the sensor) blocks it
  EXPECT_LT(count(sb, 1), count(sa, 1));
  EXPECT_EQ(count(sb, 8), count(sa, 8));  // the horizontal rings are untouched
  // No return of any ring comes from inside the body's footprint.
  const Eigen::Vector3d mount = occluded.lidar.mount_xyz;
  for (const common::LidarPoint& p : sb.scan.points) {
    const double bx = p.x + mount.x(), by = p.y + mount.y();
    const bool inside = std::fabs(bx) <= occluded.lidar.body_max.x() &&
                        std::fabs(by) <= occluded.lidar.body_max.y() && p.z + mount.z() < 0.1;
    ASSERT_FALSE(inside) << p.x << " " << p.y << " " << p.z << " ring " << p.ring;
  }
  SimConfig bad = occluded;
  bad.lidar.mount_xyz = Eigen::Vector3d(0.0, 0.0, 0.1);  // inside the body
  EXPECT_FALSE(bad.validate().empty());
}

TEST(Chassis, ConfigRefusesBadValues) {
  const auto refuses = [](auto change) {
    SimConfig config;
    change(&config.chassis);
    return !config.validate().empty();
  };
  EXPECT_TRUE(SimConfig{}.validate().empty());
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->vibration_roll = -0.1; }));
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->vibration_pitch = std::nan(""); }));
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->vibration_heave = 0.5; }));
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->vibration_speed = 0.0; }));
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->bump_spacing = 0.3; }));  // < 4 radii
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->bump_height = 1.0; }));
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->bump_radius = 0.0; }));
  EXPECT_TRUE(refuses([](ChassisConfig* c) { c->wheelbase = -1.0; }));
}

// Pins the simulator with every chassis feature on (the other regression pins it with them off,
// the default): measured once, see the printf; a change means the simulation changed.
constexpr double kChassisZ = -0.000099075;
constexpr double kChassisRoll = 0.000247318;
constexpr double kChassisPitch = 0.000056804;
constexpr double kChassisFz = 9.988062191;
constexpr std::size_t kChassisPoints = 410562;

TEST(Chassis, FixedStepRegressionWithChassisMotion) {
  ProceduralWorldConfig world_config;
  world_config.seed = 11;
  world_config.ramps = 6;
  const auto world = std::make_shared<World>(generateProceduralWorld(world_config));
  SimConfig config;
  config.chassis.enabled = true;
  config.chassis.vibration_roll = 0.005;
  config.chassis.vibration_pitch = 0.007;
  config.chassis.vibration_heave = 0.004;
  config.chassis.bump_spacing = 3.0;
  config.lidar.body_occlusion = true;
  SimEnvironment env(config);
  env.reset(world, *world->start, 2024);
  std::size_t points = 0;
  StepResult last;
  for (int i = 0; i < 20; ++i) {
    last = env.step(Twist2{0.6 + 0.3 * std::sin(0.2 * i), 0.5 * std::cos(0.13 * i)});
    points += last.scan.points.size();
  }
  const Eigen::Matrix3d r = last.pose3.rotation();
  const double roll = std::atan2(r(2, 1), r(2, 2)), pitch = -std::asin(r(2, 0));
  std::printf("chassis regression: z %.9f roll %.9f pitch %.9f fz %.9f points %zu\n",
              last.pose3.translation().z(), roll, pitch, last.imu.back().specific_force.z(),
              points);
  EXPECT_NEAR(last.pose3.translation().z(), kChassisZ, 1e-9);
  EXPECT_NEAR(roll, kChassisRoll, 1e-9);
  EXPECT_NEAR(pitch, kChassisPitch, 1e-9);
  EXPECT_NEAR(last.imu.back().specific_force.z(), kChassisFz, 1e-9);
  EXPECT_EQ(points, kChassisPoints);
}

}  // namespace
}  // namespace lidar_active_slam::sim
