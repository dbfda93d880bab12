#include "lidar_active_slam/lio/imu_deskew.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/lio/deskew.hpp"
#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

namespace {
ImuDeskewResult refuse(ImuDeskewResult result, ImuDeskewStatus status, std::string message) {
  result.status = status;
  result.message = std::move(message);
  return result;
}

std::string seconds(const char* format, double value) {
  char text[160];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}
}  // namespace

std::string ImuDeskewConfig::validate() const {
  if (!std::isfinite(max_imu_gap) || max_imu_gap <= 0.0 || max_imu_gap > 1.0) {
    return common::badValue("max_imu_gap", max_imu_gap, "must be in (0, 1] s");
  }
  if (!lidar_in_imu.matrix().allFinite()) return "lidar_in_imu is not finite";
  if (!gyro_bias.allFinite()) return "gyro_bias is not finite";
  return {};
}

ImuHistory::Input ImuHistory::add(const ImuSample& sample) {
  if (!std::isfinite(sample.stamp) || !sample.gyro.allFinite() || !sample.accel.allFinite()) {
    return Input::kNotFinite;
  }
  if (!readings_.empty() && !(sample.stamp > readings_.back().stamp)) {
    return Input::kStampNotIncreasing;
  }
  readings_.push_back(sample);
  while (readings_.front().stamp < sample.stamp - span_) readings_.pop_front();
  return Input::kAccepted;
}

ImuDeskewResult deskewWithImu(const common::LidarScan& scan, const std::deque<ImuSample>& imu,
                              const Eigen::Vector3d& velocity_in_imu, const ImuDeskewConfig& config,
                              common::LidarScan* out) {
  *out = scan;
  ImuDeskewResult result;
  if (scan.points.empty()) {
    return refuse(result, ImuDeskewStatus::kEmptyScan, "the cloud has no points");
  }
  float first = scan.points.front().time;
  float last = first;
  for (const common::LidarPoint& p : scan.points) {
    if (!std::isfinite(p.time)) {
      return refuse(result, ImuDeskewStatus::kNotFinite, "a point time is not finite");
    }
    first = std::min(first, p.time);
    last = std::max(last, p.time);
  }
  result.start_time = scan.stamp + double(first);
  result.end_time = scan.stamp + double(last);
  if (!(last > first)) {
    return refuse(result, ImuDeskewStatus::kNoSweep,
                  "every point has the same time: nothing to de-skew");
  }
  if (!velocity_in_imu.allFinite()) {
    return refuse(result, ImuDeskewStatus::kNotFinite, "the velocity is not finite");
  }
  if (imu.empty()) return refuse(result, ImuDeskewStatus::kNoImu, "no IMU readings");
  for (std::size_t i = 0; i < imu.size(); ++i) {
    if (!std::isfinite(imu[i].stamp) || !imu[i].gyro.allFinite()) {
      return refuse(result, ImuDeskewStatus::kNotFinite, "an IMU reading is not finite");
    }
    if (i > 0 && !(imu[i].stamp > imu[i - 1].stamp)) {
      return refuse(result, ImuDeskewStatus::kImuUnsorted,
                    "IMU reading stamps are not strictly increasing");
    }
  }
  if (imu.back().stamp < result.end_time - config.max_imu_gap) {
    return refuse(result, ImuDeskewStatus::kImuGap,
                  seconds("the newest IMU reading is %.3f s before the sweep's end",
                          result.end_time - imu.back().stamp));
  }
  if (imu.front().stamp > result.start_time + config.max_imu_gap) {
    return refuse(result, ImuDeskewStatus::kImuGap,
                  seconds("the oldest IMU reading is %.3f s after the sweep's start",
                          imu.front().stamp - result.start_time));
  }
  std::vector<ImuStep> steps;
  if (!imuSteps(imu, result.start_time, result.end_time, config.max_imu_gap, &steps)) {
    return refuse(result, ImuDeskewStatus::kImuGap,
                  seconds("the IMU readings over the sweep leave a gap over max_imu_gap (%.3f s)",
                          config.max_imu_gap));
  }

  // The IMU frame's motion over the sweep from its pose at the start: the gyro integrated, the
  // velocity held constant in the moving frame (midpoint rotation per step).
  std::vector<TimedPose> poses;
  poses.reserve(steps.size() + 1);
  poses.push_back({result.start_time, Eigen::Isometry3d::Identity()});
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const ImuStep& s : steps) {
    const Eigen::Vector3d omega = s.gyro - config.gyro_bias;
    p += r * expSo3(0.5 * s.dt * omega) * velocity_in_imu * s.dt;
    r = Eigen::Quaterniond(r * expSo3(s.dt * omega)).normalized().toRotationMatrix();
    TimedPose pose;
    pose.time = s.t + s.dt;
    pose.pose.linear() = r;
    pose.pose.translation() = p;
    poses.push_back(pose);
  }
  const SweepMotion motion(std::move(poses));
  const Eigen::Isometry3d end = motion.at(result.end_time);
  result.rotation = Eigen::AngleAxisd(end.linear()).angle();

  // p_end = T_li^-1 T_end^-1 T(t) T_li p.
  transformSweep(scan.points, scan.stamp, motion, config.lidar_in_imu.inverse() * end.inverse(),
                 config.lidar_in_imu, [&](std::size_t i, const Eigen::Vector3d& moved) {
                   common::LidarPoint& q = out->points[i];
                   q.x = static_cast<float>(moved.x());
                   q.y = static_cast<float>(moved.y());
                   q.z = static_cast<float>(moved.z());
                   q.time = last;
                 });
  result.status = ImuDeskewStatus::kDeskewed;
  return result;
}

}  // namespace lidar_active_slam::lio
