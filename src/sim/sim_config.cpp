#include "lidar_active_slam/sim/sim_config.hpp"

#include <cmath>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::sim {

namespace {

/// common::badValue's sentence when a check fails, "" when it holds: the lists below read as a
/// table of rules.
std::string check(bool ok, const char* name, double value, const char* rule) {
  return ok ? "" : common::badValue(name, value, rule);
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool nonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

bool isMultiple(double big, double small) {
  const double ratio = big / small;
  return std::fabs(ratio - std::round(ratio)) < 1e-9 && std::round(ratio) >= 1.0;
}

}  // namespace

std::string DriveConfig::validate() const {
  for (const std::string& why :
       {check(positive(body_length), "drive.body_length", body_length, "must be > 0 m"),
        check(positive(body_width), "drive.body_width", body_width, "must be > 0 m"),
        check(positive(body_height), "drive.body_height", body_height, "must be > 0 m"),
        check(nonNegative(body_clearance) && body_clearance < body_height, "drive.body_clearance",
              body_clearance, "must be in [0, body_height) m"),
        check(positive(track_width), "drive.track_width", track_width, "must be > 0 m"),
        check(std::isfinite(skid_factor) && skid_factor >= 1.0, "drive.skid_factor", skid_factor,
              "must be >= 1"),
        check(positive(max_wheel_speed), "drive.max_wheel_speed", max_wheel_speed,
              "must be > 0 m/s"),
        check(positive(max_linear_speed), "drive.max_linear_speed", max_linear_speed,
              "must be > 0 m/s"),
        check(positive(max_angular_speed), "drive.max_angular_speed", max_angular_speed,
              "must be > 0 rad/s"),
        check(positive(max_linear_acceleration), "drive.max_linear_acceleration",
              max_linear_acceleration, "must be > 0 m/s^2"),
        check(positive(max_angular_acceleration), "drive.max_angular_acceleration",
              max_angular_acceleration, "must be > 0 rad/s^2"),
        check(positive(command_timeout), "drive.command_timeout", command_timeout,
              "must be > 0 s")}) {
    if (!why.empty()) return why;
  }
  return "";
}

std::string LidarConfig::validate() const {
  for (const std::string& why :
       {check(rings >= 1 && rings <= 256, "lidar.rings", rings, "must be in [1, 256]"),
        check(std::isfinite(lowest_elevation) && lowest_elevation > -M_PI_2,
              "lidar.lowest_elevation", lowest_elevation, "must be > -pi/2 rad"),
        check(std::isfinite(highest_elevation) && highest_elevation < M_PI_2 &&
                  highest_elevation >= lowest_elevation,
              "lidar.highest_elevation", highest_elevation,
              "must be in [lowest_elevation, pi/2) rad"),
        check(firings_per_revolution >= 1 && firings_per_revolution <= 100000,
              "lidar.firings_per_revolution", firings_per_revolution, "must be in [1, 100000]"),
        check(positive(rate), "lidar.rate", rate, "must be > 0 Hz"),
        check(nonNegative(min_range), "lidar.min_range", min_range, "must be >= 0 m"),
        check(std::isfinite(max_range) && max_range > min_range, "lidar.max_range", max_range,
              "must be > min_range"),
        check(nonNegative(range_noise_stddev), "lidar.range_noise_stddev", range_noise_stddev,
              "must be >= 0 m"),
        check(mount_xyz.allFinite(), "lidar.mount_z", mount_xyz.z(), "must be finite"),
        check(
            body_min.allFinite() && body_max.allFinite() && (body_max - body_min).minCoeff() > 0.0,
            "lidar.body_max - body_min", (body_max - body_min).minCoeff(),
            "must be > 0 m on each axis"),
        check(!body_occlusion || (mount_xyz.array() < body_min.array()).any() ||
                  (mount_xyz.array() > body_max.array()).any(),
              "lidar.mount_z", mount_xyz.z(),
              "must be outside the body box when body_occlusion is on")}) {
    if (!why.empty()) return why;
  }
  return "";
}

std::string ImuConfig::validate() const {
  for (const std::string& why :
       {check(positive(rate), "imu.rate", rate, "must be > 0 Hz"),
        check(nonNegative(accel_noise_density), "imu.accel_noise_density", accel_noise_density,
              "must be >= 0"),
        check(nonNegative(gyro_noise_density), "imu.gyro_noise_density", gyro_noise_density,
              "must be >= 0"),
        check(nonNegative(accel_bias_random_walk), "imu.accel_bias_random_walk",
              accel_bias_random_walk, "must be >= 0"),
        check(nonNegative(gyro_bias_random_walk), "imu.gyro_bias_random_walk",
              gyro_bias_random_walk, "must be >= 0"),
        check(nonNegative(accel_bias_initial_stddev), "imu.accel_bias_initial_stddev",
              accel_bias_initial_stddev, "must be >= 0"),
        check(nonNegative(gyro_bias_initial_stddev), "imu.gyro_bias_initial_stddev",
              gyro_bias_initial_stddev, "must be >= 0"),
        check(nonNegative(gravity), "imu.gravity", gravity, "must be >= 0 m/s^2"),
        check(mount_xyz.allFinite() && mount_rpy.allFinite(), "imu.mount", mount_xyz.norm(),
              "must be finite")}) {
    if (!why.empty()) return why;
  }
  return "";
}

std::string ChassisConfig::validate() const {
  for (const std::string& why :
       {check(nonNegative(vibration_roll) && vibration_roll < 0.2, "chassis.vibration_roll",
              vibration_roll, "must be in [0, 0.2) rad"),
        check(nonNegative(vibration_pitch) && vibration_pitch < 0.2, "chassis.vibration_pitch",
              vibration_pitch, "must be in [0, 0.2) rad"),
        check(nonNegative(vibration_heave) && vibration_heave < 0.1, "chassis.vibration_heave",
              vibration_heave, "must be in [0, 0.1) m"),
        check(positive(vibration_speed), "chassis.vibration_speed", vibration_speed,
              "must be > 0 m/s"),
        check(nonNegative(bump_spacing), "chassis.bump_spacing", bump_spacing, "must be >= 0 m"),
        check(nonNegative(bump_height) && bump_height < 0.2, "chassis.bump_height", bump_height,
              "must be in [0, 0.2) m"),
        check(positive(bump_radius) && bump_radius < 2.0, "chassis.bump_radius", bump_radius,
              "must be in (0, 2) m"),
        check(bump_spacing == 0.0 || bump_spacing >= 4.0 * bump_radius, "chassis.bump_spacing",
              bump_spacing, "must be 0 or >= 4 bump_radius"),
        check(positive(wheelbase), "chassis.wheelbase", wheelbase, "must be > 0 m")}) {
    if (!why.empty()) return why;
  }
  return "";
}

std::string SimConfig::validate() const {
  if (!positive(physics_rate) || physics_rate > 10000.0) {
    return check(false, "physics_rate", physics_rate, "must be in (0, 10000] Hz");
  }
  if (cylinder_segments < 3 || cylinder_segments > 1024) {
    return check(false, "cylinder_segments", cylinder_segments, "must be in [3, 1024]");
  }
  for (const std::string& why :
       {drive.validate(), lidar.validate(), imu.validate(), chassis.validate()}) {
    if (!why.empty()) return why;
  }
  if (!isMultiple(physics_rate, imu.rate)) {
    return check(false, "imu.rate", imu.rate, "must be a divisor of physics_rate");
  }
  if (!isMultiple(physics_rate, lidar.rate)) {
    return check(false, "lidar.rate", lidar.rate, "must be a divisor of physics_rate");
  }
  return "";
}

}  // namespace lidar_active_slam::sim
