#include "lidar_active_slam/sim/environment.hpp"

#include <cmath>
#include <stdexcept>

namespace lidar_active_slam::sim {

namespace {

const SimConfig& validated(const SimConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return config;
}

/// SplitMix64: independent, reproducible seeds for each noise stream from the episode's seed.
std::uint64_t splitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

}  // namespace

SimEnvironment::SimEnvironment(const SimConfig& config)
    : config_(validated(config)),
      dt_(1.0 / config.physics_rate),
      ticks_per_imu_(static_cast<int>(std::lround(config.physics_rate / config.imu.rate))),
      drive_(config.drive),
      chassis_(config.chassis, config.drive),
      imu_(config.imu),
      lidar_(config.lidar) {
  auto empty = std::make_shared<World>();
  empty->addGroundPlane();
  reset(empty, Pose2{}, 0);
}

void SimEnvironment::reset(std::shared_ptr<const World> world, const Pose2& start,
                           std::uint64_t seed) {
  if (!world) throw std::invalid_argument("reset: no world");
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw)) {
    throw std::invalid_argument("reset: start pose (" + std::to_string(start.x) + ", " +
                                std::to_string(start.y) + ", " + std::to_string(start.yaw) +
                                ") must be finite");
  }
  // Everything is built aside and checked first, so that a refused reset leaves the running
  // episode as it was.
  const bool new_world = world != world_;
  std::unique_ptr<CollisionWorld> collision_world;
  std::unique_ptr<RayScene> ray_scene;
  if (new_world) {
    std::shared_ptr<const World> used = world;
    if (config_.add_ground_plane && !world->hasPlane()) {
      auto grounded = std::make_shared<World>(*world);
      grounded->addGroundPlane();
      used = grounded;
    }
    collision_world = std::make_unique<CollisionWorld>(*used, config_.drive);
    ray_scene = std::make_unique<RayScene>(*used, config_.cylinder_segments);
  }
  auto pedestrians = std::make_unique<Pedestrians>(world->pedestrians);
  pedestrians->reset();
  CollisionWorld& bodies = new_world ? *collision_world : *collision_world_;
  bodies.setPedestrians(pedestrians->positions());
  // A robot starting inside something would collide at every step and never move.
  const std::string overlap = bodies.robotContact(start);
  if (!overlap.empty()) {
    if (!new_world) bodies.setPedestrians(pedestrians_->positions());
    throw std::invalid_argument("reset: the robot at the start pose (" + std::to_string(start.x) +
                                ", " + std::to_string(start.y) + ") overlaps " + overlap);
  }
  if (new_world) {
    collision_world_ = std::move(collision_world);
    ray_scene_ = std::move(ray_scene);
    world_ = world;
    chassis_.setWorld(world_.get());
  }
  pedestrians_ = std::move(pedestrians);
  ray_scene_->setPedestrians(pedestrians_->capsules());
  drive_.reset(start);
  imu_.reset(splitMix(seed));
  lidar_rng_.seed(splitMix(seed ^ 0x5DEECE66DULL));
  ticks_ = 0;
  scan_index_ = 0;
  next_firing_ = 0;
  collisions_ = 0;
  scan_ = lidar_.emptyScan(0.0);
}

Eigen::Isometry3d SimEnvironment::pose3() const {
  const Pose2& p = drive_.pose();
  if (!config_.chassis.enabled) {
    return Eigen::Translation3d(p.x, p.y, 0.0) * Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ());
  }
  return chassis_.pose(p, drive_.twist().linear, time());
}

ImuSample SimEnvironment::tiltedImuSample(double stamp) {
  // Central differences of the chassis pose (the drive extrapolated with the step's constant
  // accelerations, which is exact within the step): O(h^2) truncation, ~1e-6 m/s^2 of rounding.
  constexpr double h = 2e-4;
  const Eigen::Vector3d mount = imu_.mount().translation();
  Eigen::Isometry3d poses[3];
  for (int k = 0; k < 3; ++k) {
    const double tau = (k - 1) * h;
    poses[k] = chassis_.pose(drive_.extrapolate(tau), drive_.speedExtrapolated(tau), stamp + tau);
  }
  const Eigen::Vector3d acceleration =
      (poses[2] * mount - 2.0 * (poses[1] * mount) + poses[0] * mount) / (h * h);
  const Eigen::AngleAxisd turn(poses[0].rotation().transpose() * poses[2].rotation());
  const Eigen::Vector3d angular_velocity = turn.angle() * turn.axis() / (2.0 * h);
  return imu_.measureTilted(stamp, poses[1].rotation(), acceleration, angular_velocity,
                            dt_ * ticks_per_imu_);
}

void SimEnvironment::setCommand(const Twist2& command) { drive_.setCommand(command, time()); }

Eigen::Isometry3f SimEnvironment::sensorInWorld(const Pose2& pose) const {
  const Eigen::Isometry3d base = Eigen::Translation3d(pose.x, pose.y, 0.0) *
                                 Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ());
  return (base * Eigen::Translation3d(config_.lidar.mount_xyz)).cast<float>();
}

void SimEnvironment::castFiringsUntil(double step_start, double step_end) {
  const double scan_start = static_cast<double>(scan_index_) * lidar_.period();
  const int first = next_firing_;
  firing_sensors_.clear();
  while (next_firing_ < lidar_.firings()) {
    const double t = scan_start + lidar_.firingTime(next_firing_);
    if (t >= step_end - 1e-12) break;
    const double tau = t - step_start;
    firing_sensors_.push_back(
        config_.chassis.enabled ? (chassis_.pose(drive_.poseAfter(tau), drive_.speedAfter(tau), t) *
                                   Eigen::Translation3d(config_.lidar.mount_xyz))
                                      .cast<float>()
                                : sensorInWorld(drive_.poseAfter(tau)));
    ++next_firing_;
  }
  // The step's firings in one call: Embree traces them ring by ring across the firings.
  lidar_.castFirings(*ray_scene_, firing_sensors_.data(), first, next_firing_ - first, &lidar_rng_,
                     &scan_);
}

TickResult SimEnvironment::tick() {
  const double start = time();
  const double end = static_cast<double>(ticks_ + 1) * dt_;
  TickResult result;
  drive_.plan(start, dt_);
  // People move first, so that a person walking into the robot counts too.
  if (pedestrians_->size() > 0) {
    pedestrians_->advance(dt_);
    collision_world_->setPedestrians(pedestrians_->positions());
    ray_scene_->setPedestrians(pedestrians_->capsules());
  }
  const Pose2 proposed = drive_.poseAfter(dt_);
  result.collided_with = collision_world_->robotContact(proposed);
  if (result.collided_with.empty()) {
    castFiringsUntil(start, end);
    drive_.advance();
  } else {
    result.collision = true;
    ++collisions_;
    drive_.stopHere();
    castFiringsUntil(start, end);
  }
  ++ticks_;
  result.time = time();
  if (ticks_ % ticks_per_imu_ == 0 && config_.chassis.enabled) {
    result.imu = tiltedImuSample(result.time);
  } else if (ticks_ % ticks_per_imu_ == 0) {
    BodyMotion motion;
    const Twist2& twist = drive_.twist();
    // Planar motion: forward acceleration dv/dt, centripetal v w, yaw rate and its derivative.
    motion.linear_acceleration =
        Eigen::Vector3d(drive_.linearAcceleration(), twist.linear * twist.angular, 0.0);
    motion.angular_velocity = Eigen::Vector3d(0.0, 0.0, twist.angular);
    motion.angular_acceleration = Eigen::Vector3d(0.0, 0.0, drive_.angularAcceleration());
    result.imu = imu_.measure(result.time, motion, dt_ * ticks_per_imu_);
  }
  if (next_firing_ >= lidar_.firings()) {
    scan_.stamp = static_cast<double>(scan_index_) * lidar_.period();
    result.scan = std::move(scan_);
    ++scan_index_;
    next_firing_ = 0;
    scan_ = lidar_.emptyScan(static_cast<double>(scan_index_) * lidar_.period());
  }
  return result;
}

StepResult SimEnvironment::step(const Twist2& command) {
  setCommand(command);
  StepResult result;
  while (true) {
    TickResult tick_result = tick();
    if (tick_result.imu) result.imu.push_back(*tick_result.imu);
    if (tick_result.collision && !result.collision) {
      result.collision = true;
      result.collided_with = tick_result.collided_with;
    }
    if (tick_result.scan) {
      result.scan = std::move(*tick_result.scan);
      break;
    }
  }
  result.time = time();
  result.pose = drive_.pose();
  result.pose3 = pose3();
  result.twist = drive_.twist();
  return result;
}

}  // namespace lidar_active_slam::sim
