// The IMU model: gravity and bias at rest, noise levels, and dead reckoning with a noise-free IMU.
#include <gtest/gtest.h>

#include <cmath>

#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/imu_model.hpp"

namespace lidar_active_slam::sim {
namespace {

std::shared_ptr<World> openGround() {
  auto world = std::make_shared<World>();
  world->addGroundPlane();
  return world;
}

ImuConfig noiseFree(ImuConfig config) {
  config.accel_noise_density = 0.0;
  config.gyro_noise_density = 0.0;
  config.accel_bias_random_walk = 0.0;
  config.gyro_bias_random_walk = 0.0;
  config.accel_bias_initial_stddev = 0.0;
  config.gyro_bias_initial_stddev = 0.0;
  return config;
}

TEST(ImuModel, RestingImuMeasuresGravityPlusItsBias) {
  SimConfig config;
  config.imu.mount_rpy = Eigen::Vector3d(0.1, -0.2, 0.7);  // a tilted mount
  SimEnvironment env(config);
  env.reset(openGround(), Pose2{2.0, 3.0, 1.0}, 42);
  Eigen::Vector3d force_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (int step = 0; step < 100; ++step) {  // 10 s
    for (const ImuSample& sample : env.step(Twist2{}).imu) {
      force_sum += sample.specific_force;
      rate_sum += sample.angular_velocity;
      accel_bias_sum += env.imu().accelBias();
      gyro_bias_sum += env.imu().gyroBias();
      ++count;
    }
  }
  ASSERT_EQ(count, 2000U) << "200 Hz for 10 s";
  const Eigen::Matrix3d to_imu = env.imu().mount().rotation().transpose();
  const Eigen::Vector3d gravity_in_imu = to_imu * Eigen::Vector3d(0, 0, config.imu.gravity);
  const Eigen::Vector3d force = force_sum / count;
  const Eigen::Vector3d rate = rate_sum / count;
  // The mean of 2000 samples of white noise with sigma 2e-3 * sqrt(200) is within ~2e-3.
  EXPECT_LT((force - gravity_in_imu - accel_bias_sum / count).norm(), 3e-3);
  EXPECT_LT((rate - gyro_bias_sum / count).norm(), 3e-4);
  // The bias is really there and is what the model says it is.
  EXPECT_GT((force - gravity_in_imu).norm(), 0.01);
}

TEST(ImuModel, WhiteNoiseHasTheDiscreteSpreadOfItsDensity) {
  ImuConfig config;
  config.accel_bias_random_walk = 0.0;
  config.gyro_bias_random_walk = 0.0;
  ImuModel imu(config);
  imu.reset(5);
  const double dt = 1.0 / config.rate;
  double sum = 0.0;
  double sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x =
        imu.measure(i * dt, BodyMotion{}, dt).angular_velocity.x() - imu.gyroBias().x();
    sum += x;
    sum2 += x * x;
  }
  const double stddev = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(stddev, config.gyro_noise_density * std::sqrt(config.rate), 0.03 * stddev);
}

TEST(ImuModel, BiasRandomWalkGrowsWithTheSquareRootOfTime) {
  ImuConfig config;
  config.accel_bias_initial_stddev = 0.0;
  const double dt = 1.0 / config.rate;
  double sum2 = 0.0;
  const int runs = 200;
  for (int run = 0; run < runs; ++run) {
    ImuModel imu(config);
    imu.reset(static_cast<std::uint64_t>(run));
    for (int i = 0; i < 2000; ++i) imu.measure(i * dt, BodyMotion{}, dt);  // 10 s
    sum2 += imu.accelBias().squaredNorm() / 3.0;
  }
  const double expected = config.accel_bias_random_walk * std::sqrt(10.0);
  EXPECT_NEAR(std::sqrt(sum2 / runs), expected, 0.1 * expected);
}

TEST(ImuModel, IntegratingANoiseFreeImuReproducesTheGroundTruth) {
  SimConfig config;
  config.imu = noiseFree(config.imu);
  config.imu.mount_xyz = Eigen::Vector3d(0.12, -0.05, 0.15);
  config.imu.mount_rpy = Eigen::Vector3d(0.0, 0.0, M_PI / 2);
  SimEnvironment env(config);
  const Pose2 start{1.0, -2.0, 0.4};
  env.reset(openGround(), start, 9);
  const Eigen::Isometry3d mount = env.imu().mount();
  const Eigen::Matrix3d imu_to_base = mount.rotation();
  const Eigen::Vector3d r = mount.translation();
  // Strapdown integration at base_link: the angular rate gives yaw; the specific force, with the
  // lever-arm terms removed, gives the acceleration of base_link.
  double yaw = start.yaw;
  Eigen::Vector2d position(start.x, start.y);
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double previous_rate = 0.0;
  const double dt = 1.0 / config.imu.rate;
  const Twist2 commands[] = {{1.0, 0.0}, {1.2, 0.6}, {0.5, -1.0}, {1.5, 0.2}, {0.0, 0.0}};
  for (const Twist2& command : commands) {
    for (int step = 0; step < 20; ++step) {
      for (const ImuSample& sample : env.step(command).imu) {
        const Eigen::Vector3d w = imu_to_base * sample.angular_velocity;
        const double rate = w.z();
        const double rate_dot = (rate - previous_rate) / dt;
        const Eigen::Vector3d f = imu_to_base * sample.specific_force;
        const Eigen::Vector3d lever =
            Eigen::Vector3d(0, 0, rate_dot).cross(r) + w.cross(w.cross(r));
        const Eigen::Vector2d a_body = (f - lever).head<2>();
        // Midpoint in yaw for the rotation of the body acceleration into the world.
        const double yaw_mid = yaw + 0.5 * dt * 0.5 * (rate + previous_rate);
        const Eigen::Vector2d a_world = Eigen::Rotation2Dd(yaw_mid) * a_body;
        position += velocity * dt + 0.5 * a_world * dt * dt;
        velocity += a_world * dt;
        yaw += 0.5 * (rate + previous_rate) * dt;
        previous_rate = rate;
      }
    }
  }
  EXPECT_NEAR(std::remainder(yaw - env.pose().yaw, 2 * M_PI), 0.0, 1e-9);
  EXPECT_NEAR(position.x(), env.pose().x, 0.02);
  EXPECT_NEAR(position.y(), env.pose().y, 0.02);
  const double travelled = std::hypot(env.pose().x - start.x, env.pose().y - start.y);
  EXPECT_GT(travelled, 5.0) << "the trajectory must actually go somewhere";
}

}  // namespace
}  // namespace lidar_active_slam::sim
