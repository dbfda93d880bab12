#pragma once

// A robot at rest, then driving a circle in the analytic box room of common/box_room_scan.hpp,
// with exact IMU readings and VLP-16 sweeps taken from the moving body (motion distortion).
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/lio/imu_preintegration.hpp"

namespace lidar_active_slam::lio::testing {

class SyntheticDrive {
 public:
  static constexpr double kRest = 0.8;   // s at rest before driving
  static constexpr double kRamp = 1.0;   // s to reach full speed
  static constexpr double kStep = 1e-4;  // s, integration step of the ground truth
  static constexpr double kGravity = 9.80665;

  SyntheticDrive(double duration, double speed, double radius)
      : speed_(speed), curvature_(1.0 / radius) {
    const int n = static_cast<int>(duration / kStep) + 2;
    x_.resize(n);
    y_.resize(n);
    yaw_.resize(n);
    double x = 0.0, y = -radius, yaw = 0.0;
    for (int i = 0; i < n; ++i) {
      x_[i] = x;
      y_[i] = y;
      yaw_[i] = yaw;
      const double t = (i + 0.5) * kStep;
      x += speedAt(t) * std::cos(yaw + 0.5 * kStep * speedAt(t) * curvature_) * kStep;
      y += speedAt(t) * std::sin(yaw + 0.5 * kStep * speedAt(t) * curvature_) * kStep;
      yaw += speedAt(t) * curvature_ * kStep;
    }
  }

  double speedAt(double t) const {
    if (t < kRest) return 0.0;
    if (t > kRest + kRamp) return speed_;
    return speed_ * 0.5 * (1.0 - std::cos(M_PI * (t - kRest) / kRamp));
  }
  double accelAt(double t) const {
    if (t < kRest || t > kRest + kRamp) return 0.0;
    return speed_ * 0.5 * M_PI / kRamp * std::sin(M_PI * (t - kRest) / kRamp);
  }

  /// The body in the room at t (z = 1 m, level).
  Eigen::Isometry3d pose(double t) const {
    const int i = std::min<int>(static_cast<int>(std::lround(t / kStep)), int(x_.size()) - 1);
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = Eigen::AngleAxisd(yaw_[i], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.translation() = Eigen::Vector3d(x_[i], y_[i], 1.0);
    return p;
  }

  ImuSample imu(double t) const {
    ImuSample s;
    s.stamp = t;
    const double v = speedAt(t);
    s.accel = Eigen::Vector3d(accelAt(t), v * v * curvature_, kGravity);
    s.gyro = Eigen::Vector3d(0.0, 0.0, v * curvature_);
    return s;
  }

  /// The sweep that starts at t0, in the sensor (= body) frame, with rings and times.
  common::LidarScan sweep(double t0) const {
    common::LidarScan scan;
    scan.stamp = t0;
    scan.has_ring = true;
    scan.has_time = true;
    const common::SpinningLidarPattern pattern;
    const int firings = pattern.firings_per_revolution;
    for (int f = 0; f < firings; ++f) {
      const double dt = pattern.period * f / firings;
      const Eigen::Isometry3d body = pose(t0 + dt);
      const double azimuth = -2.0 * M_PI * f / firings;
      for (int ring = 0; ring < pattern.rings; ++ring) {
        const double e =
            pattern.lowest_elevation +
            (pattern.highest_elevation - pattern.lowest_elevation) * ring / (pattern.rings - 1);
        const Eigen::Vector3d dir(std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth),
                                  std::sin(e));
        const Eigen::Vector3d world = body.linear() * dir;
        const double range = common::boxRoomRange(
            room_, body.translation().x(), body.translation().y(), body.translation().z(),
            std::atan2(world.y(), world.x()), std::asin(std::max(-1.0, std::min(1.0, world.z()))));
        if (!std::isfinite(range)) continue;
        common::LidarPoint p;
        p.x = float(dir.x() * range);
        p.y = float(dir.y() * range);
        p.z = float(dir.z() * range);
        p.ring = static_cast<std::uint16_t>(ring);
        p.time = float(dt);
        scan.points.push_back(p);
      }
    }
    return scan;
  }

 private:
  common::BoxRoom room_;
  double speed_;
  double curvature_;
  std::vector<double> x_, y_, yaw_;
};

}  // namespace lidar_active_slam::lio::testing
