#include "lidar_active_slam/sim/scout_mini_drive.hpp"

#include <algorithm>
#include <cmath>

namespace lidar_active_slam::sim {

void ScoutMiniDrive::reset(const Pose2& pose) {
  pose_ = pose;
  twist_ = Twist2{};
  command_ = Twist2{};
  command_time_ = -1e300;
  linear_acceleration_ = 0.0;
  angular_acceleration_ = 0.0;
  dt_ = 0.0;
  stopped_ = false;
}

void ScoutMiniDrive::setCommand(const Twist2& command, double now) {
  command_ = command;
  command_time_ = now;
}

Twist2 ScoutMiniDrive::feasible(const Twist2& command) const {
  const double v = std::clamp(std::isfinite(command.linear) ? command.linear : 0.0,
                              -config_.max_linear_speed, config_.max_linear_speed);
  const double w = std::clamp(std::isfinite(command.angular) ? command.angular : 0.0,
                              -config_.max_angular_speed, config_.max_angular_speed);
  // Skid steering turns about an instantaneous centre farther out than the track: the tracks must
  // differ by w * chi * B for the body to turn at w.
  const double half_spread = 0.5 * w * config_.skid_factor * config_.track_width;
  const double left = v - half_spread;
  const double right = v + half_spread;
  const double peak = std::max(std::fabs(left), std::fabs(right));
  const double scale = peak > config_.max_wheel_speed ? config_.max_wheel_speed / peak : 1.0;
  return Twist2{v * scale, w * scale};
}

void ScoutMiniDrive::plan(double now, double dt) {
  dt_ = dt;
  stopped_ = false;
  const bool fresh = now - command_time_ <= config_.command_timeout;
  const Twist2 target = feasible(fresh ? command_ : Twist2{});
  const double max_dv = config_.max_linear_acceleration * dt;
  const double max_dw = config_.max_angular_acceleration * dt;
  linear_acceleration_ = std::clamp(target.linear - twist_.linear, -max_dv, max_dv) / dt;
  angular_acceleration_ = std::clamp(target.angular - twist_.angular, -max_dw, max_dw) / dt;
}

Pose2 ScoutMiniDrive::poseAfter(double tau) const {
  if (tau <= 0.0 || stopped_) return pose_;
  return extrapolate(tau);
}

Pose2 ScoutMiniDrive::extrapolate(double tau) const {
  // RK4 on x' = v cos(yaw), y' = v sin(yaw), yaw' = w with v, w linear in time. The yaw is exact
  // (quadratic), so only the position carries RK4's O(tau^5) error: below 1e-12 m per step.
  const double v0 = twist_.linear;
  const double w0 = twist_.angular;
  const double a = linear_acceleration_;
  const double alpha = angular_acceleration_;
  const auto yaw_at = [&](double t) { return pose_.yaw + w0 * t + 0.5 * alpha * t * t; };
  const double half = 0.5 * tau;
  const double v_mid = v0 + a * half;
  const double v_end = v0 + a * tau;
  const double c0 = std::cos(yaw_at(0.0)), s0 = std::sin(yaw_at(0.0));
  const double cm = std::cos(yaw_at(half)), sm = std::sin(yaw_at(half));
  const double ce = std::cos(yaw_at(tau)), se = std::sin(yaw_at(tau));
  Pose2 result;
  // The derivative depends on time only (not on the position), so RK4 reduces to Simpson's rule.
  result.x = pose_.x + tau / 6.0 * (v0 * c0 + 4.0 * v_mid * cm + v_end * ce);
  result.y = pose_.y + tau / 6.0 * (v0 * s0 + 4.0 * v_mid * sm + v_end * se);
  result.yaw = std::remainder(yaw_at(tau), 2.0 * M_PI);
  return result;
}

void ScoutMiniDrive::advance() {
  pose_ = poseAfter(dt_);
  twist_.linear += linear_acceleration_ * dt_;
  twist_.angular += angular_acceleration_ * dt_;
}

void ScoutMiniDrive::stopHere() {
  // The speed drops to zero within the step; the IMU sees that as the step's acceleration.
  linear_acceleration_ = dt_ > 0.0 ? -twist_.linear / dt_ : 0.0;
  angular_acceleration_ = dt_ > 0.0 ? -twist_.angular / dt_ : 0.0;
  twist_ = Twist2{};
  stopped_ = true;
}

}  // namespace lidar_active_slam::sim
