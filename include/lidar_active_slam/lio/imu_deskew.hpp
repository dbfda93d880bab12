#pragma once

#include <deque>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/lio/imu_preintegration.hpp"

namespace lidar_active_slam::lio {

/// De-skew of a raw sweep from the IMU alone, for the decision's depth image: it runs as soon as
/// the sweep arrives, without waiting for the odometry's solve (depth_image_node).
struct ImuDeskewConfig {
  /// Readings further apart than this (s), or the newest one older than this at the sweep's end,
  /// mean the IMU dropped out or lags: the sweep is not de-skewed.
  double max_imu_gap = 0.05;
  Eigen::Isometry3d lidar_in_imu = Eigen::Isometry3d::Identity();  ///< the LiDAR in the IMU frame
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();             ///< rad/s, subtracted
  /// Empty when usable, else which value is wrong.
  std::string validate() const;
};

enum class ImuDeskewStatus {
  kDeskewed,     ///< every point moved to the LiDAR frame at the sweep's end
  kNoSweep,      ///< all points share one time (nothing to undo): copied unchanged
  kEmptyScan,    ///< no points
  kNoImu,        ///< no IMU readings at all
  kImuUnsorted,  ///< reading stamps not strictly increasing
  kImuGap,       ///< the readings do not cover the sweep (a gap, or they end or start too far off)
  kNotFinite,    ///< a reading, the velocity or a point time is NaN/inf
};

struct ImuDeskewResult {
  ImuDeskewStatus status = ImuDeskewStatus::kEmptyScan;
  std::string message;      ///< why, for a person, when not kDeskewed
  double start_time = 0.0;  ///< s, the sweep's first and last point times (absolute)
  double end_time = 0.0;
  double rotation = 0.0;  ///< rad the LiDAR turned over the sweep (the gyro's integral)
  bool ok() const {
    return status == ImuDeskewStatus::kDeskewed || status == ImuDeskewStatus::kNoSweep;
  }
};

/// The latest IMU readings for deskewWithImu, sorted by stamp: a reading that does not come after
/// the newest one, or is not finite, is refused. After the clock itself went back (a restarted
/// simulator, a looped bag) the owner clears it.
class ImuHistory {
 public:
  enum class Input { kAccepted, kStampNotIncreasing, kNotFinite };
  /// span: seconds of readings kept behind the newest one (> 0).
  explicit ImuHistory(double span = 1.0) : span_(span) {}
  Input add(const ImuSample& sample);
  const std::deque<ImuSample>& readings() const { return readings_; }
  void clear() { readings_.clear(); }

 private:
  double span_;
  std::deque<ImuSample> readings_;
};

/// Moves every point of `scan` into the LiDAR frame at the sweep's end (its latest point time):
/// the rotation is the gyro readings integrated over the sweep (each held until the next, the
/// newest one held to the sweep's end), the translation a constant `velocity_in_imu` (m/s, the IMU
/// frame's own velocity in that frame; zero when unknown). `imu`: readings sorted by stamp, ROS
/// time. `out` (may not alias `scan`) gets the scan's stamp, frame and fields, the moved points,
/// each point's time set to the end (time = end - stamp). When the result is not ok(), `out` is a
/// copy of `scan` unchanged: the caller decides whether a smeared sweep is better than none.
ImuDeskewResult deskewWithImu(const common::LidarScan& scan, const std::deque<ImuSample>& imu,
                              const Eigen::Vector3d& velocity_in_imu, const ImuDeskewConfig& config,
                              common::LidarScan* out);

}  // namespace lidar_active_slam::lio
