#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/sim/chassis_motion.hpp"
#include "lidar_active_slam/sim/collision_world.hpp"
#include "lidar_active_slam/sim/imu_model.hpp"
#include "lidar_active_slam/sim/lidar_ray_caster.hpp"
#include "lidar_active_slam/sim/pedestrians.hpp"
#include "lidar_active_slam/sim/ray_scene.hpp"
#include "lidar_active_slam/sim/scout_mini_drive.hpp"
#include "lidar_active_slam/sim/sim_config.hpp"
#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// What one physics step produced.
struct TickResult {
  double time = 0.0;                      ///< sim time at the end of the step
  std::optional<ImuSample> imu;           ///< when an IMU sample fell due
  std::optional<common::LidarScan> scan;  ///< when a revolution completed (stamped at its start)
  bool collision = false;                 ///< the body touched something this step and stopped
  std::string collided_with;              ///< its name
};

/// What one step of the environment (one LiDAR revolution) produced.
struct StepResult {
  double time = 0.0;
  common::LidarScan scan;
  std::vector<ImuSample> imu;
  Pose2 pose;                                               ///< ground truth at the end of the step
  Eigen::Isometry3d pose3 = Eigen::Isometry3d::Identity();  ///< the same with height, roll, pitch
  Twist2 twist;                                             ///< ground truth body velocity
  bool collision = false;
  std::string collided_with;
};

/// The headless simulator (no ROS): a world, the Scout-mini with its VLP-16 and IMU, the people.
/// Same world, start, seed and commands give bit-identical results: one thread, seeded streams,
/// time counted in integer physics steps.
class SimEnvironment {
 public:
  /// Throws std::invalid_argument when config.validate() complains.
  explicit SimEnvironment(const SimConfig& config);

  /// Starts an episode. Bullet and Embree scenes are rebuilt only when the world changes. Throws
  /// std::invalid_argument (and keeps the running episode) for no world, a non-finite start or a
  /// start where the body overlaps an obstacle or a person.
  void reset(std::shared_ptr<const World> world, const Pose2& start, std::uint64_t seed);
  /// The command to follow from now on (cmd_vel).
  void setCommand(const Twist2& command);
  /// One physics step.
  TickResult tick();
  /// Follows command until the next revolution completes.
  StepResult step(const Twist2& command);

  double time() const { return static_cast<double>(ticks_) * dt_; }
  const Pose2& pose() const { return drive_.pose(); }
  /// base_link in the world with the chassis' height, roll and pitch (planar when
  /// config.chassis.enabled is false).
  Eigen::Isometry3d pose3() const;
  const Twist2& twist() const { return drive_.twist(); }
  const ImuModel& imu() const { return imu_; }
  const World& world() const { return *world_; }
  const Pedestrians& pedestrians() const { return *pedestrians_; }
  const SimConfig& config() const { return config_; }
  std::size_t collisions() const { return collisions_; }

 private:
  Eigen::Isometry3f sensorInWorld(const Pose2& pose) const;
  /// The IMU's true motion from differentiating the chassis pose around the end of the step.
  ImuSample tiltedImuSample(double stamp);
  void castFiringsUntil(double step_start, double step_end);

  SimConfig config_;
  double dt_;
  int ticks_per_imu_;
  std::shared_ptr<const World> world_;
  std::unique_ptr<CollisionWorld> collision_world_;
  std::unique_ptr<RayScene> ray_scene_;
  std::unique_ptr<Pedestrians> pedestrians_;
  ScoutMiniDrive drive_;
  ChassisMotion chassis_;
  ImuModel imu_;
  LidarRayCaster lidar_;
  std::mt19937_64 lidar_rng_;
  std::int64_t ticks_ = 0;
  std::int64_t scan_index_ = 0;
  int next_firing_ = 0;
  common::LidarScan scan_;
  /// The sensor at each firing of the current physics step (castFiringsUntil's workspace).
  std::vector<Eigen::Isometry3f, Eigen::aligned_allocator<Eigen::Isometry3f>> firing_sensors_;
  std::size_t collisions_ = 0;
};

}  // namespace lidar_active_slam::sim
