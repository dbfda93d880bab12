#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lidar_active_slam/common/height_band.hpp"

namespace lidar_active_slam::sim {

/// The Scout-mini's body and drive. Defaults from AgileX's data sheet (0.612 x 0.580 x 0.245 m).
struct DriveConfig {
  double body_length = 0.612;  ///< m, along x, centred on base_link
  double body_width = 0.580;   ///< m, along y
  /// m, top of the collision box: the robot with its LiDAR (the obstacle band's top)
  double body_height = common::kObstacleBandHigh;
  /// m, bottom of the collision box (wheels touch z = 0): the ground clearance, the band's bottom
  double body_clearance = common::kObstacleBandLow;
  double track_width = 0.49;              ///< m, between the left and right wheel pairs
  double skid_factor = 1.5;               ///< ICR expansion of skid steering (>= 1)
  double max_wheel_speed = 3.0;           ///< m/s, track speed limit
  double max_linear_speed = 2.0;          ///< m/s
  double max_angular_speed = 2.5;         ///< rad/s
  double max_linear_acceleration = 2.0;   ///< m/s^2
  double max_angular_acceleration = 4.0;  ///< rad/s^2
  double command_timeout = 0.5;           ///< s without cmd_vel before the robot stops
  std::string validate() const;
};

/// A spinning LiDAR; the defaults are a VLP-16 at 10 Hz on top of the Scout-mini.
struct LidarConfig {
  int rings = 16;
  double lowest_elevation = -0.261799387799;  ///< rad, ring 0
  double highest_elevation = 0.261799387799;  ///< rad, ring rings - 1
  int firings_per_revolution = 1800;          ///< 0.2 deg at 10 Hz
  double rate = 10.0;                         ///< revolutions per second
  double min_range = 0.4;                     ///< m
  double max_range = 80.0;                    ///< m, the paper's setting (VLP-16: 100 m)
  double range_noise_stddev = 0.01;           ///< m, Gaussian
  Eigen::Vector3d mount_xyz{0.0, 0.0, 0.32};  ///< velodyne in base_link (m, axes aligned)
  /// The robot's own chassis blocks the beams that hit it (the lowest rings, as on the real
  /// robot): such a beam returns the chassis (dropped when nearer than min_range), never what lies
  /// behind it. Off by default so that the pinned regression and the training inputs stay as
  /// they were.
  bool body_occlusion = false;
  Eigen::Vector3d body_min{-0.306, -0.290, 0.0};  ///< m, chassis box in base_link (Scout-mini)
  Eigen::Vector3d body_max{0.306, 0.290, 0.245};  ///< m
  std::string validate() const;
};

/// Chassis motion beyond the planar drive (all off by default: the sim is then planar, z = 0):
/// roll / pitch / heave vibration that grows with speed, bumps under the wheels, and the terrain
/// height of the world's ramps (World::ramps) sampled under the four wheels.
struct ChassisConfig {
  bool enabled = false;
  double vibration_roll = 0.0;   ///< rad, amplitude at vibration_speed and above
  double vibration_pitch = 0.0;  ///< rad
  double vibration_heave = 0.0;  ///< m
  double vibration_speed = 1.0;  ///< m/s at which the vibration reaches its amplitude
  double bump_spacing = 0.0;     ///< m, mean distance between bumps on the floor (0 = none)
  double bump_height = 0.02;     ///< m
  double bump_radius = 0.15;     ///< m, a bump is a smooth disc of this radius
  double wheelbase = 0.464;      ///< m, between the front and rear axles
  std::uint64_t seed = 7;        ///< phases of the vibration and the bumps' places
  std::string validate() const;
};

/// A MEMS IMU: white noise and bias random walk as continuous-time densities (Kalibr convention).
struct ImuConfig {
  double rate = 200.0;                        ///< Hz; the physics rate must be a multiple
  double accel_noise_density = 2.0e-3;        ///< m/s^2/sqrt(Hz)
  double gyro_noise_density = 1.7e-4;         ///< rad/s/sqrt(Hz)
  double accel_bias_random_walk = 3.0e-3;     ///< m/s^3/sqrt(Hz)
  double gyro_bias_random_walk = 2.0e-5;      ///< rad/s^2/sqrt(Hz)
  double accel_bias_initial_stddev = 0.05;    ///< m/s^2, per axis at reset
  double gyro_bias_initial_stddev = 2.0e-3;   ///< rad/s, per axis at reset
  double gravity = 9.80665;                   ///< m/s^2
  Eigen::Vector3d mount_xyz{0.0, 0.0, 0.15};  ///< imu_link in base_link (m)
  Eigen::Vector3d mount_rpy{0.0, 0.0, 0.0};   ///< imu_link orientation in base_link (rad)
  std::string validate() const;
};

/// Everything the simulator needs besides the world. One struct per part, defaults inside.
struct SimConfig {
  double physics_rate = 200.0;   ///< Hz; collisions are checked at every step
  int cylinder_segments = 32;    ///< facets of a cylinder in the ray-cast scene
  bool add_ground_plane = true;  ///< add z = 0 when the world has no plane (SDF without one)
  DriveConfig drive;
  LidarConfig lidar;
  ImuConfig imu;
  ChassisConfig chassis;
  /// Empty when valid, else a sentence naming the first bad field and its value.
  std::string validate() const;
};

}  // namespace lidar_active_slam::sim
