#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/sim/sim_config.hpp"
#include "lidar_active_slam/sim/types.hpp"
#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// The chassis' full 3D pose on top of the planar drive: the terrain (the world's ramps and the
/// floor's bumps) sampled under the four wheels gives height, roll and pitch; a speed-dependent
/// vibration (three sinusoids per axis with seeded phases) adds roll, pitch and heave. A pure
/// function of the planar pose, the speed and the time, smooth in all three, so the IMU can be
/// derived from it by differentiation.
class ChassisMotion {
 public:
  ChassisMotion(const ChassisConfig& config, const DriveConfig& drive);

  /// The world whose ramps are driven over (nullptr: flat); the caller keeps it alive.
  void setWorld(const World* world) { world_ = world; }

  /// base_link in the world for the planar pose, the forward speed and the sim time.
  Eigen::Isometry3d pose(const Pose2& planar, double speed, double time) const;
  /// Ramps plus bumps at (x, y).
  double groundHeight(double x, double y) const;
  /// The bumps alone.
  double bumpHeight(double x, double y) const;
  /// 0 at rest, towards 1 above vibration_speed (smooth in the speed).
  double vibrationGain(double speed) const;

 private:
  ChassisConfig config_;
  double track_width_;
  const World* world_ = nullptr;
  std::array<double, 9> phases_{};  ///< roll, pitch, heave x 3 components
};

}  // namespace lidar_active_slam::sim
