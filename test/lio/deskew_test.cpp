// A sweep taken while turning at pi/3 rad/s and driving, de-skewed with the known motion, matches
// the room as the sweep taken at rest does; without de-skew it does not.
#include <cmath>
#include <deque>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/lio/deskew.hpp"
#include "lidar_active_slam/lio/so3.hpp"
#include "turning_room.hpp"

namespace lidar_active_slam::lio {
namespace {

using test_support::bodyAt;
using test_support::kRoom;
using test_support::surfaceDistance;

// A VLP-16 sweep of the room from the moving body (LiDAR at the body origin), sensor frame.
PreprocessedScan movingSweep(double v, double w) {
  PreprocessedScan scan;
  const common::SpinningLidarPattern pattern;
  const int firings = pattern.firings_per_revolution;
  for (int f = 0; f < firings; ++f) {
    const double t = pattern.period * f / firings;
    const Eigen::Isometry3d pose = bodyAt(t, v, w);
    const double azimuth = -2.0 * M_PI * f / firings;  // clockwise
    for (int ring = 0; ring < pattern.rings; ++ring) {
      const double e =
          pattern.lowest_elevation +
          (pattern.highest_elevation - pattern.lowest_elevation) * ring / (pattern.rings - 1);
      const Eigen::Vector3d dir_body(std::cos(e) * std::cos(azimuth),
                                     std::cos(e) * std::sin(azimuth), std::sin(e));
      const Eigen::Vector3d dir_world = pose.linear() * dir_body;
      const double yaw = std::atan2(dir_world.y(), dir_world.x());
      const double range =
          common::boxRoomRange(kRoom, pose.translation().x(), pose.translation().y(),
                               pose.translation().z(), yaw, std::asin(dir_world.z()));
      if (!std::isfinite(range)) continue;
      common::LidarPoint p;
      const Eigen::Vector3d q = dir_body * range;
      p.x = float(q.x());
      p.y = float(q.y());
      p.z = float(q.z());
      p.ring = static_cast<std::uint16_t>(ring);
      p.time = float(t);
      scan.points.push_back(p);
    }
  }
  scan.stamp = 0.0;
  scan.end_time = pattern.period * (firings - 1) / firings;
  return scan;
}

double worstSurfaceDistance(const std::vector<Eigen::Vector3d>& body_end,
                            const Eigen::Isometry3d& end) {
  double worst = 0.0;
  for (const auto& p : body_end) worst = std::max(worst, surfaceDistance(end * p));
  return worst;
}

TEST(Deskew, TurningSweepMatchesTheRoomLikeTheSweepAtRest) {
  const double v = 1.8, w = M_PI / 3.0;
  const PreprocessedScan rest = movingSweep(0.0, 0.0);
  const PreprocessedScan turning = movingSweep(v, w);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();

  const SweepMotion still = SweepMotion::constantVelocity(
      bodyAt(0, 0, 0), 0.0, 0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const double rest_error =
      worstSurfaceDistance(deskew(rest, still, identity), bodyAt(rest.end_time, 0, 0));

  // Without de-skew: every point taken as if measured at the sweep end.
  const double raw_error = worstSurfaceDistance(
      deskew(turning,
             SweepMotion::constantVelocity(bodyAt(turning.end_time, v, w), 0.0, 0.1,
                                           Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
             identity),
      bodyAt(turning.end_time, v, w));
  // With de-skew from the IMU: simulated readings of the motion, integrated.
  std::deque<ImuSample> imu;
  for (int k = -2; k <= 25; ++k) {
    ImuSample s;
    s.stamp = 0.005 * k;
    s.accel = Eigen::Vector3d(0, v * w, 9.80665);
    s.gyro = Eigen::Vector3d(0, 0, w);
    imu.push_back(s);
  }
  std::vector<ImuStep> steps;
  ASSERT_TRUE(imuSteps(imu, 0.0, turning.end_time, 0.02, &steps));
  const SweepMotion motion = SweepMotion::fromImu(bodyAt(0, v, w), Eigen::Vector3d(v, 0, 0), steps,
                                                  Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                  Eigen::Vector3d(0, 0, -9.80665), nullptr);
  const double deskewed_error =
      worstSurfaceDistance(deskew(turning, motion, identity), bodyAt(turning.end_time, v, w));

  EXPECT_LT(rest_error, 1e-3);
  EXPECT_GT(raw_error, 0.5);
  EXPECT_LT(deskewed_error, 0.01);
}

TEST(ImuSteps, ReportsAGap) {
  std::deque<ImuSample> imu;
  for (double t : {0.0, 0.005, 0.010, 0.100, 0.105}) {
    ImuSample s;
    s.stamp = t;
    imu.push_back(s);
  }
  std::vector<ImuStep> steps;
  EXPECT_TRUE(imuSteps(imu, 0.0, 0.01, 0.02, &steps));
  EXPECT_FALSE(imuSteps(imu, 0.0, 0.105, 0.02, &steps));
  EXPECT_FALSE(imuSteps(imu, 0.0, 0.2, 0.02, &steps));  // readings stop before the end
  EXPECT_TRUE(imuSteps(imu, 0.1, 0.105, 0.02, &steps));
  double total = 0.0;
  for (const auto& s : steps) total += s.dt;
  EXPECT_NEAR(total, 0.005, 1e-12);
}

}  // namespace
}  // namespace lidar_active_slam::lio
