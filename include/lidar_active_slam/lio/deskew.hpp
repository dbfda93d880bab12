#pragma once

#include <cmath>
#include <cstddef>
#include <deque>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/lio/imu_preintegration.hpp"
#include "lidar_active_slam/lio/preprocessor.hpp"

namespace lidar_active_slam::lio {

/// One zero-order-hold IMU step: the reading held from t for dt seconds.
struct ImuStep {
  double t = 0.0;
  double dt = 0.0;
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
};

/// The steps that cover [t0, t1] from buffered readings (sorted by stamp), each reading held until
/// the next; false when the readings leave a gap longer than max_gap (the IMU dropped out).
bool imuSteps(const std::deque<ImuSample>& buffer, double t0, double t1, double max_gap,
              std::vector<ImuStep>* steps);

/// A body pose in the world at a time.
struct TimedPose {
  double time = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// The motion of the body over one sweep, interpolated between timed poses.
class SweepMotion {
 public:
  explicit SweepMotion(std::vector<TimedPose> poses);
  /// Strapdown integration of the steps from the world state (pose, velocity) at steps[0].t.
  static SweepMotion fromImu(const Eigen::Isometry3d& start, const Eigen::Vector3d& velocity,
                             const std::vector<ImuStep>& steps, const Eigen::Vector3d& accel_bias,
                             const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& gravity,
                             Eigen::Vector3d* end_velocity);
  /// Constant body-frame twist from start at t0 to t1.
  static SweepMotion constantVelocity(const Eigen::Isometry3d& start, double t0, double t1,
                                      const Eigen::Vector3d& linear_body,
                                      const Eigen::Vector3d& angular_body);

  /// The pose at t (held at the ends).
  Eigen::Isometry3d at(double t) const;
  const Eigen::Isometry3d& endPose() const { return poses_.back().pose; }

 private:
  std::vector<TimedPose> poses_;
};

/// The loop under deskew() and deskewWithImu(): for each point i (LiDAR frame, time stamp +
/// points[i].time), `out(i, target * T(t) * lidar_in_body * p)`. T(t) is interpolated once per
/// half millisecond: points that close in time share one pose.
template <typename Out>
void transformSweep(const std::vector<common::LidarPoint>& points, double stamp,
                    const SweepMotion& motion, const Eigen::Isometry3d& target,
                    const Eigen::Isometry3d& lidar_in_body, Out&& out) {
  double bucket_time = -1e300;
  Eigen::Isometry3d to_target = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const common::LidarPoint& p = points[i];
    const double t = stamp + double(p.time);
    if (std::abs(t - bucket_time) > 5e-4) {
      bucket_time = t;
      to_target = target * motion.at(t) * lidar_in_body;
    }
    out(i, to_target * Eigen::Vector3d(p.x, p.y, p.z));
  }
}

/// Every point of the sweep moved to the body frame at scan.end_time: p' = T_end^-1 T(t) T_bl p,
/// with T_bl the LiDAR in the body (IMU) frame.
std::vector<Eigen::Vector3d> deskew(const PreprocessedScan& scan, const SweepMotion& motion,
                                    const Eigen::Isometry3d& lidar_in_body);

}  // namespace lidar_active_slam::lio
