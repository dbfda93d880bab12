#include "lidar_active_slam/lio/deskew.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

bool imuSteps(const std::deque<ImuSample>& buffer, double t0, double t1, double max_gap,
              std::vector<ImuStep>* steps) {
  steps->clear();
  if (buffer.empty() || !(t1 > t0)) return false;
  // The last reading at or before t0 (or the first one, when none is that old).
  auto first = std::upper_bound(buffer.begin(), buffer.end(), t0,
                                [](double t, const ImuSample& s) { return t < s.stamp; });
  if (first != buffer.begin()) --first;
  if (first->stamp > t0 + max_gap) return false;
  double t = t0;
  for (auto it = first; it != buffer.end() && t < t1; ++it) {
    const auto next = std::next(it);
    const double until = next == buffer.end() ? t1 : std::min(t1, next->stamp);
    // A reading held longer than max_gap means readings are missing.
    if (until - it->stamp > max_gap + 1e-9) return false;
    if (until > t) {
      steps->push_back({t, until - t, it->accel, it->gyro});
      t = until;
    }
  }
  return t >= t1 - 1e-9;
}

SweepMotion::SweepMotion(std::vector<TimedPose> poses) : poses_(std::move(poses)) {}

SweepMotion SweepMotion::fromImu(const Eigen::Isometry3d& start, const Eigen::Vector3d& velocity,
                                 const std::vector<ImuStep>& steps,
                                 const Eigen::Vector3d& accel_bias,
                                 const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& gravity,
                                 Eigen::Vector3d* end_velocity) {
  std::vector<TimedPose> poses;
  poses.reserve(steps.size() + 1);
  Eigen::Matrix3d r = start.linear();
  Eigen::Vector3d p = start.translation();
  Eigen::Vector3d v = velocity;
  poses.push_back({steps.empty() ? 0.0 : steps.front().t, start});
  for (const ImuStep& s : steps) {
    const Eigen::Vector3d omega = s.gyro - gyro_bias;
    const Eigen::Matrix3d mid = r * expSo3(0.5 * s.dt * omega);
    const Eigen::Vector3d a = mid * (s.accel - accel_bias) + gravity;
    p += v * s.dt + 0.5 * a * s.dt * s.dt;
    v += a * s.dt;
    r = Eigen::Quaterniond(r * expSo3(s.dt * omega)).normalized().toRotationMatrix();
    TimedPose tp;
    tp.time = s.t + s.dt;
    tp.pose.linear() = r;
    tp.pose.translation() = p;
    poses.push_back(tp);
  }
  if (end_velocity != nullptr) *end_velocity = v;
  return SweepMotion(std::move(poses));
}

SweepMotion SweepMotion::constantVelocity(const Eigen::Isometry3d& start, double t0, double t1,
                                          const Eigen::Vector3d& linear_body,
                                          const Eigen::Vector3d& angular_body) {
  constexpr int kSteps = 10;
  std::vector<TimedPose> poses;
  for (int i = 0; i <= kSteps; ++i) {
    const double dt = (t1 - t0) * i / kSteps;
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.linear() = expSo3(angular_body * dt);
    delta.translation() = linear_body * dt;
    poses.push_back({t0 + dt, start * delta});
  }
  return SweepMotion(std::move(poses));
}

Eigen::Isometry3d SweepMotion::at(double t) const {
  if (poses_.empty()) return Eigen::Isometry3d::Identity();
  if (t <= poses_.front().time) return poses_.front().pose;
  if (t >= poses_.back().time) return poses_.back().pose;
  const auto hi = std::upper_bound(poses_.begin(), poses_.end(), t,
                                   [](double v, const TimedPose& p) { return v < p.time; });
  const auto lo = std::prev(hi);
  const double span = hi->time - lo->time;
  const double f = span > 0.0 ? (t - lo->time) / span : 0.0;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(lo->pose.linear())
                     .slerp(f, Eigen::Quaterniond(hi->pose.linear()))
                     .toRotationMatrix();
  out.translation() = (1.0 - f) * lo->pose.translation() + f * hi->pose.translation();
  return out;
}

std::vector<Eigen::Vector3d> deskew(const PreprocessedScan& scan, const SweepMotion& motion,
                                    const Eigen::Isometry3d& lidar_in_body) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(scan.points.size());
  transformSweep(scan.points, scan.stamp, motion, motion.at(scan.end_time).inverse(), lidar_in_body,
                 [&out](std::size_t, const Eigen::Vector3d& p) { out.push_back(p); });
  return out;
}

}  // namespace lidar_active_slam::lio
