#pragma once

#include <algorithm>

#include "lidar_active_slam/sim/sim_config.hpp"
#include "lidar_active_slam/sim/types.hpp"

namespace lidar_active_slam::sim {

/// Skid-steer kinematics of the Scout-mini. cmd_vel becomes left and right track speeds (with the
/// ICR expansion factor of skid steering), saturated at the wheel speed limit; the body follows
/// with bounded accelerations, and stops when no command arrives within the timeout. Within one
/// physics step the accelerations are constant, so v(t) and w(t) are linear and the pose is
/// integrated with RK4; poseAfter() gives the pose at any instant inside the step.
class ScoutMiniDrive {
 public:
  explicit ScoutMiniDrive(const DriveConfig& config) : config_(config) {}

  void reset(const Pose2& pose);
  /// The command to follow from sim time `now` on.
  void setCommand(const Twist2& command, double now);

  /// Chooses the accelerations of the step [now, now + dt) (call before poseAfter/advance).
  void plan(double now, double dt);
  /// The pose tau seconds into the planned step (0 <= tau <= dt).
  Pose2 poseAfter(double tau) const;
  /// The pose tau seconds from the current pose with the planned accelerations, for any tau
  /// (negative: back in time), ignoring a stop: what differentiating the motion needs.
  Pose2 extrapolate(double tau) const;
  /// The forward speed tau seconds into the planned step (0 after a stop).
  double speedAfter(double tau) const {
    return stopped_ ? 0.0 : twist_.linear + linear_acceleration_ * std::max(0.0, tau);
  }
  /// The forward speed tau seconds from now with the planned acceleration, for any tau.
  double speedExtrapolated(double tau) const { return twist_.linear + linear_acceleration_ * tau; }
  /// Moves to the end of the planned step.
  void advance();
  /// A collision: the step is discarded and the robot stands still where it was; the step's
  /// accelerations become the stop (what the IMU feels).
  void stopHere();

  const Pose2& pose() const { return pose_; }
  const Twist2& twist() const { return twist_; }
  /// Body-frame accelerations of the planned step: dv/dt, dw/dt.
  double linearAcceleration() const { return linear_acceleration_; }
  double angularAcceleration() const { return angular_acceleration_; }
  /// What the wheels can do of a command: speed limits, then track saturation.
  Twist2 feasible(const Twist2& command) const;

 private:
  DriveConfig config_;
  Pose2 pose_;
  Twist2 twist_;
  Twist2 command_;
  double command_time_ = -1e300;
  double dt_ = 0.0;
  double linear_acceleration_ = 0.0;
  double angular_acceleration_ = 0.0;
  bool stopped_ = false;  ///< the planned step ended in a collision: the pose stays put
};

}  // namespace lidar_active_slam::sim
