#include "lidar_active_slam/lio/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {

Trajectory readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  Trajectory out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (double& x : v) fields >> x;
    if (!fields || !std::all_of(v, v + 8, [](double x) { return std::isfinite(x); })) {
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": needs 8 finite numbers (stamp x y z qx qy qz qw)");
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": quaternion not unit");
    }
    TimedPose p;
    p.time = v[0];
    p.pose.linear() = q.normalized().toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    if (!out.empty() && !(p.time > out.back().time)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": stamps must increase");
    }
    out.push_back(p);
  }
  return out;
}

bool writeTum(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path);
  if (!out) return false;
  out << std::setprecision(9) << std::fixed;
  for (const TimedPose& p : trajectory) {
    const Eigen::Quaterniond q(p.pose.linear());
    const Eigen::Vector3d t = p.pose.translation();
    out << p.time << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y()
        << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  return bool(out);
}

bool writeKitti(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path);
  if (!out) return false;
  out << std::setprecision(9) << std::scientific;
  for (const TimedPose& p : trajectory) {
    const Eigen::Matrix4d m = p.pose.matrix();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) out << m(r, c) << (r == 2 && c == 3 ? '\n' : ' ');
    }
  }
  return bool(out);
}

double pathLength(const Trajectory& trajectory) {
  double length = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    length += (trajectory[i].pose.translation() - trajectory[i - 1].pose.translation()).norm();
  }
  return length;
}

bool interpolate(const Trajectory& reference, double t, double max_gap, Eigen::Isometry3d* pose) {
  if (reference.empty() || t < reference.front().time || t > reference.back().time) return false;
  const auto hi = std::lower_bound(reference.begin(), reference.end(), t,
                                   [](const TimedPose& p, double v) { return p.time < v; });
  if (hi->time == t) {
    *pose = hi->pose;
    return true;
  }
  const auto lo = std::prev(hi);
  if (hi->time - lo->time > max_gap) return false;
  const double f = (t - lo->time) / (hi->time - lo->time);
  pose->setIdentity();
  pose->linear() = Eigen::Quaterniond(lo->pose.linear())
                       .slerp(f, Eigen::Quaterniond(hi->pose.linear()))
                       .toRotationMatrix();
  pose->translation() = (1.0 - f) * lo->pose.translation() + f * hi->pose.translation();
  return true;
}

TrajectoryErrors evaluateTrajectory(const Trajectory& estimate, const Trajectory& reference,
                                    double segment_length, double max_gap) {
  Trajectory est, ref;
  for (const TimedPose& e : estimate) {
    Eigen::Isometry3d r;
    if (!interpolate(reference, e.time, max_gap, &r)) continue;
    est.push_back(e);
    ref.push_back({e.time, r});
  }
  if (est.size() < 3) {
    throw std::invalid_argument("only " + std::to_string(est.size()) +
                                " estimated poses fall within the reference's time span");
  }
  TrajectoryErrors out;
  out.matched_poses = est.size();
  out.path_length_m = pathLength(ref);

  // Umeyama (1991): the rigid transform that best maps the estimated positions onto the reference.
  Eigen::Matrix3Xd src(3, est.size()), dst(3, est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    src.col(i) = est[i].pose.translation();
    dst.col(i) = ref[i].pose.translation();
  }
  const Eigen::Matrix4d align = Eigen::umeyama(src, dst, false);
  double sq = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    sq += ((align.topLeftCorner<3, 3>() * src.col(i) + align.topRightCorner<3, 1>()) - dst.col(i))
              .squaredNorm();
  }
  out.ate_rmse_m = std::sqrt(sq / double(est.size()));
  out.ate_rmse_percent_of_path =
      out.path_length_m > 0.0 ? 100.0 * out.ate_rmse_m / out.path_length_m : 0.0;

  // RPE over segments of segment_length metres of the reference path (KITTI's metric).
  std::vector<double> along(ref.size(), 0.0);
  for (std::size_t i = 1; i < ref.size(); ++i) {
    along[i] = along[i - 1] + (ref[i].pose.translation() - ref[i - 1].pose.translation()).norm();
  }
  double trans_sum = 0.0, rot_sum = 0.0;
  int segments = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    j = std::max(j, i);
    while (j < ref.size() && along[j] - along[i] < segment_length) ++j;
    if (j >= ref.size()) break;
    const double length = along[j] - along[i];
    const Eigen::Isometry3d dr = ref[i].pose.inverse() * ref[j].pose;
    const Eigen::Isometry3d de = est[i].pose.inverse() * est[j].pose;
    const Eigen::Isometry3d e = dr.inverse() * de;
    trans_sum += 100.0 * e.translation().norm() / length;
    rot_sum += logSo3(e.linear()).norm() * 180.0 / M_PI / length;
    ++segments;
  }
  if (segments > 0) {
    out.rpe_trans_percent = trans_sum / segments;
    out.rpe_rot_deg_per_m = rot_sum / segments;
  }
  // Height drift from the same start position and heading: z is the odometry's up.
  out.final_height_error_m =
      std::abs((est.back().pose.translation().z() - est.front().pose.translation().z()) -
               (ref.back().pose.translation().z() - ref.front().pose.translation().z()));
  // ... and from the same full start pose.
  const Eigen::Isometry3d start = ref.front().pose * est.front().pose.inverse();
  out.final_height_error_6dof_start_m =
      std::abs((start * est.back().pose).translation().z() - ref.back().pose.translation().z());
  return out;
}

}  // namespace lidar_active_slam::lio
