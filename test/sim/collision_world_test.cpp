// Collisions: the body against walls, people and the ground; Bullet's ray test against Embree's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "lidar_active_slam/sim/collision_world.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/procedural_world.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"

namespace lidar_active_slam::sim {
namespace {

std::shared_ptr<World> wallAhead() {
  auto world = std::make_shared<World>();
  world->addGroundPlane();
  world->addBox("wall", 3.0, 0.0, 0.0, 0.2, 6.0, 2.0);  // front face at x = 2.9
  return world;
}

TEST(CollisionWorld, BodyTouchesOnlyWhatItOverlaps) {
  const DriveConfig body;
  CollisionWorld world(*wallAhead(), body);
  EXPECT_EQ(world.obstacleCount(), 1U) << "the ground is not an obstacle";
  EXPECT_EQ(world.robotContact(Pose2{0.0, 0.0, 0.0}), "");
  // The body's front is 0.306 m ahead of base_link.
  EXPECT_EQ(world.robotContact(Pose2{2.9 - 0.306 - 0.01, 0.0, 0.0}), "");
  EXPECT_EQ(world.robotContact(Pose2{2.9 - 0.306 + 0.01, 0.0, 0.0}), "wall");
  // Turned by 90 deg its half-width (0.29 m) faces the wall.
  EXPECT_EQ(world.robotContact(Pose2{2.9 - 0.30, 0.0, M_PI / 2}), "");
  EXPECT_EQ(world.robotContact(Pose2{2.9 - 0.28, 0.0, M_PI / 2}), "wall");
}

TEST(CollisionWorld, TheObstacleBandDecidesWhatBlocks) {
  // The body spans the obstacle band (common/height_band.hpp, 0.10-0.40 m): a 5 cm strip passes
  // under it (the wheels climb it), a 15 cm kerb blocks, a table top at 0.7 m is overhead.
  auto world = std::make_shared<World>();
  world->addBox("strip", 1.0, 0.0, 0.0, 0.2, 2.0, 0.05);
  world->addBox("kerb", 3.0, 0.0, 0.0, 0.2, 2.0, 0.15);
  world->addBox("table_top", 5.0, 0.0, 0.0, 1.5, 1.5, 0.04, 0.7);
  CollisionWorld collision(*world, DriveConfig{});
  EXPECT_EQ(collision.robotContact(Pose2{1.0, 0.0, 0.0}), "");
  EXPECT_EQ(collision.robotContact(Pose2{3.0, 0.0, 0.0}), "kerb");
  EXPECT_EQ(collision.robotContact(Pose2{5.0, 0.0, 0.0}), "");
}

TEST(CollisionWorld, DrivingIntoAWallGivesACollisionAndStops) {
  SimEnvironment env{SimConfig{}};
  env.reset(wallAhead(), Pose2{0.0, 0.0, 0.0}, 1);
  bool collided = false;
  std::string with;
  for (int step = 0; step < 60 && !collided; ++step) {
    const StepResult result = env.step(Twist2{1.0, 0.0});
    collided = result.collision;
    with = result.collided_with;
  }
  ASSERT_TRUE(collided);
  EXPECT_EQ(with, "wall");
  const double front = env.pose().x + 0.306;
  EXPECT_LT(front, 2.9);
  EXPECT_GT(front, 2.9 - 0.01) << "it stops within one physics step (5 ms at 1 m/s) of the wall";
  // Pushing on: it creeps up from standstill and is stopped again, never entering the wall.
  for (int step = 0; step < 5; ++step) {
    EXPECT_TRUE(env.step(Twist2{1.0, 0.0}).collision);
    EXPECT_LT(env.pose().x + 0.306, 2.9);
    EXPECT_LT(env.twist().linear, 0.2) << "each contact stops it again";
  }
  // Backing off is allowed.
  for (int step = 0; step < 5; ++step) EXPECT_FALSE(env.step(Twist2{-0.5, 0.0}).collision);
  EXPECT_LT(env.pose().x + 0.306, front - 0.05);
}

TEST(CollisionWorld, APedestrianWalkingIntoTheRobotIsACollision) {
  auto world = std::make_shared<World>();
  world->addGroundPlane();
  PedestrianRoute route;
  route.name = "walker";
  route.waypoints = {{5.0, 0.0}, {-5.0, 0.0}};
  world->pedestrians.push_back(route);
  SimEnvironment env{SimConfig{}};
  env.reset(world, Pose2{0.0, 0.0, 0.0}, 1);
  bool collided = false;
  std::string with;
  double when = 0.0;
  for (int step = 0; step < 100 && !collided; ++step) {
    const StepResult result = env.step(Twist2{});
    collided = result.collision;
    with = result.collided_with;
    when = result.time;
  }
  ASSERT_TRUE(collided);
  EXPECT_EQ(with, "walker");
  // It starts 5 m away at 0.7 m/s and touches when 0.3 + 0.306 m separate the centres.
  EXPECT_NEAR(when, (5.0 - 0.3 - 0.306) / 0.7, 0.1 + 1e-9);
}

/// Whether p lies inside any box or cylinder of the world (rays from there are not comparable).
bool insideAnything(const World& world, const Eigen::Vector3d& p) {
  for (const WorldShape& shape : world.shapes) {
    const Eigen::Vector3d local = shape.pose.inverse() * p;
    if (shape.type == ShapeType::kBox && (local.cwiseAbs() - 0.5 * shape.size).maxCoeff() < 0.01) {
      return true;
    }
    if (shape.type == ShapeType::kCylinder && local.head<2>().norm() < shape.radius + 0.01 &&
        std::fabs(local.z()) < 0.5 * shape.length + 0.01) {
      return true;
    }
  }
  return false;
}

/// The naive reference: the nearest exact hit over every box (slabs), upright cylinder and plane.
double analyticRange(const World& world, const Eigen::Vector3d& origin,
                     const Eigen::Vector3d& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const WorldShape& shape : world.shapes) {
    const Eigen::Vector3d o = shape.pose.inverse() * origin;
    const Eigen::Vector3d d = shape.pose.linear().transpose() * dir;
    if (shape.type == ShapeType::kBox) {
      double t0 = 0.0;
      double t1 = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const double h = 0.5 * shape.size[k];
        if (std::fabs(d[k]) < 1e-12) {
          if (std::fabs(o[k]) > h) t0 = t1 + 1;
          continue;
        }
        double a = (-h - o[k]) / d[k];
        double b = (h - o[k]) / d[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
      }
      if (t0 <= t1) best = std::min(best, t0);
    } else if (shape.type == ShapeType::kCylinder) {
      const double a = d.x() * d.x() + d.y() * d.y();
      const double b = 2 * (o.x() * d.x() + o.y() * d.y());
      const double c = o.x() * o.x() + o.y() * o.y() - shape.radius * shape.radius;
      const double disc = b * b - 4 * a * c;
      if (a > 0 && disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        if (t >= 0 && std::fabs(o.z() + t * d.z()) <= 0.5 * shape.length) best = std::min(best, t);
      }
      for (double cap : {-0.5 * shape.length, 0.5 * shape.length}) {
        if (std::fabs(d.z()) < 1e-12) continue;
        const double t = (cap - o.z()) / d.z();
        if (t >= 0 && (o + t * d).head<2>().norm() <= shape.radius) best = std::min(best, t);
      }
    } else if (shape.type == ShapeType::kPlane && d.z() < 0) {
      best = std::min(best, -o.z() / d.z());
    }
  }
  return best;
}

TEST(RayScene, MatchesTheAnalyticReferenceAndMostlyBulletsRayTest) {
  ProceduralWorldConfig generator;
  generator.size_x = 30.0;
  generator.size_y = 30.0;
  generator.seed = 5;
  const World world = generateProceduralWorld(generator);
  // Embree's cylinders have 256 facets here (within 3e-5 r of the true surface).
  const RayScene scene(world, 256);
  const CollisionWorld bullet(world, DriveConfig{});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> position(-14.0, 14.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  int compared = 0;
  int bullet_close = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d origin(position(rng), position(rng), 0.3);
    if (insideAnything(world, origin)) continue;
    const double azimuth = angle(rng);
    const double elevation = 0.25 * angle(rng) / M_PI;
    const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth),
                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const double embree = scene.cast(origin.cast<float>(), direction.cast<float>(), 0.0F, 50.0F);
    const double truth = analyticRange(world, origin, direction);
    if (truth > 50.0) {
      EXPECT_FALSE(std::isfinite(embree)) << "ray " << i;
      continue;
    }
    ASSERT_NEAR(embree, truth, 2e-3) << "ray " << i;
    const double reference = bullet.rayTest(origin, origin + 50.0 * direction);
    bullet_close += std::fabs(reference - truth) < 0.05;
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  // Bullet casts rays at convex shapes by an iterative GJK cast: mostly within centimetres, with
  // occasional misses of thin boxes; it is the speed reference, not the accuracy one.
  EXPECT_GT(bullet_close, compared * 9 / 10);
}

TEST(RayScene, PacketsAgreeWithSingleRays) {
  ProceduralWorldConfig generator;
  generator.seed = 8;
  const World world = generateProceduralWorld(generator);
  RayScene scene(world, 32);
  scene.setPedestrians({Capsule{{0.0F, 0.0F, 0.3F}, {0.0F, 0.0F, 1.4F}, 0.3F}});
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> unit(-1.0F, 1.0F);
  for (int bundle = 0; bundle < 200; ++bundle) {
    const Eigen::Vector3f origin(15.0F * unit(rng), 15.0F * unit(rng), 0.32F);
    Eigen::Vector3f directions[16];
    for (auto& d : directions)
      d = Eigen::Vector3f(unit(rng), unit(rng), 0.3F * unit(rng)).normalized();
    const int count = 1 + bundle % 16;
    float range[16];
    float cosine[16];
    scene.castBundle(origin, directions, count, 0.4F, 80.0F, range, cosine);
    for (int i = 0; i < count; ++i) {
      const float single = scene.cast(origin, directions[i], 0.4F, 80.0F);
      if (std::isfinite(single)) {
        ASSERT_FLOAT_EQ(range[i], single);
        EXPECT_GE(cosine[i], 0.0F);
        EXPECT_LE(cosine[i], 1.0F);
      } else {
        ASSERT_FALSE(std::isfinite(range[i]));
      }
    }
  }
}

TEST(RayScene, SeesPeopleAsCapsules) {
  World world;
  RayScene scene(world, 32);
  EXPECT_FALSE(std::isfinite(scene.cast({0, 0, 1}, {1, 0, 0}, 0.0F, 100.0F)));
  scene.setPedestrians({Capsule{{5.0F, 0.0F, 0.3F}, {5.0F, 0.0F, 1.4F}, 0.3F}});
  EXPECT_NEAR(scene.cast({0, 0, 1}, {1, 0, 0}, 0.0F, 100.0F), 4.7F, 1e-4F);
  // The round top: a ray along the axis from above hits 0.3 m above the top cap's centre.
  EXPECT_NEAR(scene.cast({5, 0, 5}, {0, 0, -1}, 0.0F, 100.0F), 5.0F - 1.7F, 1e-4F);
  scene.setPedestrians({});
  EXPECT_FALSE(std::isfinite(scene.cast({0, 0, 1}, {1, 0, 0}, 0.0F, 100.0F)));
}

}  // namespace
}  // namespace lidar_active_slam::sim
