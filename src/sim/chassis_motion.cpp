#include "lidar_active_slam/sim/chassis_motion.hpp"

#include <cmath>
#include <random>

namespace lidar_active_slam::sim {

namespace {

constexpr std::array<double, 3> kFrequencies{4.1, 7.3, 11.9};  ///< Hz
constexpr std::array<double, 3> kWeights{0.6, 0.3, 0.1};       ///< sum 1: the peak is the amplitude

std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

double unit(std::uint64_t x) { return static_cast<double>(x >> 11U) * 0x1.0p-53; }

}  // namespace

ChassisMotion::ChassisMotion(const ChassisConfig& config, const DriveConfig& drive)
    : config_(config), track_width_(drive.track_width) {
  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (double& phase : phases_) phase = angle(rng);
}

double ChassisMotion::vibrationGain(double speed) const {
  const double s = speed / config_.vibration_speed;
  return 1.0 - std::exp(-s * s);
}

double ChassisMotion::bumpHeight(double x, double y) const {
  if (config_.bump_spacing <= 0.0 || config_.bump_height <= 0.0) return 0.0;
  // One bump per square cell, kept a quarter cell (>= its radius) away from the cell's edges, so
  // only the cell a point lies in can hold a bump that reaches it.
  const double c = config_.bump_spacing;
  const double fi = std::floor(x / c);
  const double fj = std::floor(y / c);
  const auto i = static_cast<std::int64_t>(fi);
  const auto j = static_cast<std::int64_t>(fj);
  const std::uint64_t h = mix(config_.seed ^ mix(static_cast<std::uint64_t>(i) * 0x1F1F1F1FULL ^
                                                 mix(static_cast<std::uint64_t>(j))));
  const double bx = (fi + 0.25 + 0.5 * unit(h)) * c;
  const double by = (fj + 0.25 + 0.5 * unit(mix(h))) * c;
  const double q =
      ((x - bx) * (x - bx) + (y - by) * (y - by)) / (config_.bump_radius * config_.bump_radius);
  if (q >= 1.0) return 0.0;
  const double f = 1.0 - q;
  return config_.bump_height * f * f * f;  // C2 at the rim
}

double ChassisMotion::groundHeight(double x, double y) const {
  const double ramps = world_ != nullptr ? world_->groundHeight(x, y) : 0.0;
  return ramps + bumpHeight(x, y);
}

Eigen::Isometry3d ChassisMotion::pose(const Pose2& planar, double speed, double time) const {
  const double c = std::cos(planar.yaw), s = std::sin(planar.yaw);
  const double half_base = 0.5 * config_.wheelbase, half_track = 0.5 * track_width_;
  const auto wheel = [&](double forward, double left) {
    return groundHeight(planar.x + c * forward - s * left, planar.y + s * forward + c * left);
  };
  const double front_left = wheel(half_base, half_track);
  const double front_right = wheel(half_base, -half_track);
  const double rear_left = wheel(-half_base, half_track);
  const double rear_right = wheel(-half_base, -half_track);
  double z = 0.25 * (front_left + front_right + rear_left + rear_right);
  // Nose up is a negative pitch about y; left side up a positive roll about x.
  double pitch =
      -std::atan2(0.5 * (front_left + front_right - rear_left - rear_right), config_.wheelbase);
  double roll = std::atan2(0.5 * (front_left + rear_left - front_right - rear_right), track_width_);
  const double gain = vibrationGain(speed);
  if (gain > 0.0) {
    const double amplitude[3] = {config_.vibration_roll, config_.vibration_pitch,
                                 config_.vibration_heave};
    double value[3] = {0.0, 0.0, 0.0};
    for (int axis = 0; axis < 3; ++axis) {
      for (int k = 0; k < 3; ++k) {
        value[axis] += kWeights[k] * std::sin(2.0 * M_PI * kFrequencies[k] * time +
                                              phases_[static_cast<std::size_t>(3 * axis + k)]);
      }
      value[axis] *= gain * amplitude[axis];
    }
    roll += value[0];
    pitch += value[1];
    z += value[2];
  }
  return Eigen::Translation3d(planar.x, planar.y, z) *
         Eigen::AngleAxisd(planar.yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

}  // namespace lidar_active_slam::sim
