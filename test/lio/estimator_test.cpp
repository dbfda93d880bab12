// The estimator end to end on a synthetic drive in the box room, with and without the IMU, and on
// every kind of bad input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_active_slam/lio/lio_estimator.hpp"
#include "lidar_active_slam/lio/so3.hpp"
#include "synthetic_drive.hpp"

namespace lidar_active_slam::lio {
namespace {

LioConfig roomConfig() {
  LioConfig c;
  c.lidar_in_imu_xyz.setZero();
  c.imu_in_base_xyz.setZero();
  c.min_range = 0.5;
  c.plane_voxel_size = 0.4;
  return c;
}

struct DriveOutcome {
  double position_error = 0.0;
  double yaw_error_deg = 0.0;
  int tracked = 0;
  std::size_t matches = 0;  ///< over every tracked sweep
};

/// The drive from its start; with `start`, the estimator is told to begin there (startAt), as a
/// restarted lio_node does.
DriveOutcome drive(const LioConfig& config, double duration,
                   const Eigen::Isometry3d& start = Eigen::Isometry3d::Identity()) {
  const testing::SyntheticDrive truth(duration + 0.2, 1.5, 2.5);
  LioEstimator estimator(config);
  if (!start.isApprox(Eigen::Isometry3d::Identity())) estimator.startAt(start);
  DriveOutcome out;
  double imu_t = 0.0;
  ScanResult last;
  for (double t0 = 0.0; t0 + 0.1 <= duration; t0 += 0.1) {
    const common::LidarScan scan = truth.sweep(t0);
    for (; imu_t <= t0 + 0.1 + 1e-9; imu_t += 0.005) estimator.addImu(truth.imu(imu_t));
    const ScanResult r = estimator.processScan(scan);
    EXPECT_TRUE(r.base_pose.matrix().allFinite());
    if (r.status == ScanStatus::kTracked) {
      ++out.tracked;
      out.matches += r.matches;
      last = r;
    }
  }
  const Eigen::Isometry3d expected = start * truth.pose(0.0).inverse() * truth.pose(last.stamp);
  const Eigen::Isometry3d error = expected.inverse() * last.base_pose;
  out.position_error = error.translation().norm();
  out.yaw_error_deg = std::abs(logSo3(error.linear()).z()) * 180.0 / M_PI;
  return out;
}

TEST(LioEstimator, TracksASyntheticDriveWithTheImu) {
  const DriveOutcome out = drive(roomConfig(), 4.0);
  EXPECT_GT(out.tracked, 25);
  EXPECT_LT(out.position_error, 0.05);
  EXPECT_LT(out.yaw_error_deg, 0.5);
}

TEST(LioEstimator, StartAtBeginsTheOdomFrameAtThatPositionAndHeading) {
  // Roll and pitch of the given pose are ignored: gravity gives them.
  const Eigen::Isometry3d start =
      isometryFromXyzRpy(Eigen::Vector3d(3.0, -2.0, 0.1), Eigen::Vector3d(0.05, 0.0, 0.7));
  const DriveOutcome out =
      drive(roomConfig(), 3.0,
            isometryFromXyzRpy(Eigen::Vector3d(3.0, -2.0, 0.1), Eigen::Vector3d(0.0, 0.0, 0.7)));
  EXPECT_GT(out.tracked, 15);
  EXPECT_LT(out.position_error, 0.05);
  EXPECT_LT(out.yaw_error_deg, 1.0);
  const DriveOutcome tilted = drive(roomConfig(), 3.0, start);
  EXPECT_LT(tilted.position_error, 0.05) << "roll of the start pose was not ignored";
  // Without startAt the same drive starts at the origin, as before.
  const DriveOutcome origin = drive(roomConfig(), 3.0);
  EXPECT_LT(origin.position_error, 0.05);
}

TEST(LioEstimator, PlanesFromTheLoamFeaturesOnlyWhenNotAllPointsArePlanar) {
  const DriveOutcome all = drive(roomConfig(), 4.0);
  LioConfig config = roomConfig();
  config.all_points_planar = false;
  const DriveOutcome loam = drive(config, 4.0);
  EXPECT_GT(loam.tracked, 25);
  EXPECT_LT(loam.position_error, 0.05);
  EXPECT_LT(loam.yaw_error_deg, 0.5);
  // Fewer candidates, fewer matches: the setting is not ignored.
  EXPECT_LT(loam.matches, all.matches);
}

// How far a world point is from the nearest face of the box room.
double roomResidual(const Eigen::Vector3d& w) {
  const common::BoxRoom room;
  return std::min({std::abs(w.x() - room.min_x), std::abs(w.x() - room.max_x),
                   std::abs(w.y() - room.min_y), std::abs(w.y() - room.max_y), std::abs(w.z()),
                   std::abs(w.z() - room.height)});
}

double medianOf(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(LioEstimator, DeskewedSweepIsTheRegisteredOneInTheLidarFrameWithoutTheSmear) {
  const testing::SyntheticDrive truth(4.2, 1.5, 2.5);
  LioEstimator estimator(roomConfig());
  double imu_t = 0.0;
  int checked = 0;
  int sweep = 0;
  for (double t0 = 0.0; t0 + 0.1 <= 4.0; t0 += 0.1, ++sweep) {
    const common::LidarScan scan = truth.sweep(t0);
    for (; imu_t <= t0 + 0.1 + 1e-9; imu_t += 0.005) estimator.addImu(truth.imu(imu_t));
    // The sensor-frame copy is made only while asked for: not for sweep 25.
    estimator.setKeepSensorFrameSweep(sweep != 25);
    const ScanResult r = estimator.processScan(scan);
    if (r.status != ScanStatus::kTracked) continue;
    if (sweep == 25) {
      EXPECT_TRUE(r.deskewed.empty());
      EXPECT_FALSE(r.registered.empty());
      continue;
    }
    if (t0 < 2.0) continue;  // driving at speed by 2 s
    ASSERT_EQ(r.deskewed.size(), r.registered.size());
    ASSERT_GT(r.deskewed.size(), 10000U);
    // The extrinsics are identity here: registered = base pose * deskewed, point for point.
    for (std::size_t i = 0; i < r.deskewed.size(); i += 97) {
      const common::LidarPoint& d = r.deskewed[i];
      const common::LidarPoint& g = r.registered[i];
      const Eigen::Vector3d expected = r.base_pose * Eigen::Vector3d(d.x, d.y, d.z);
      EXPECT_NEAR(expected.x(), g.x, 1e-3);
      EXPECT_NEAR(expected.y(), g.y, 1e-3);
      EXPECT_NEAR(expected.z(), g.z, 1e-3);
      EXPECT_EQ(d.time, 0.0F);
      EXPECT_EQ(d.ring, g.ring);
    }
    // Placed with the true pose at the sweep's end, the de-skewed points lie on the room's faces;
    // the raw sweep, placed the same way, is smeared by the motion.
    const Eigen::Isometry3d end = truth.pose(r.stamp);
    std::vector<double> deskewed_residuals;
    for (const common::LidarPoint& d : r.deskewed) {
      deskewed_residuals.push_back(roomResidual(end * Eigen::Vector3d(d.x, d.y, d.z)));
    }
    std::vector<double> raw_residuals;
    for (const common::LidarPoint& p : scan.points) {
      raw_residuals.push_back(roomResidual(end * Eigen::Vector3d(p.x, p.y, p.z)));
    }
    EXPECT_LT(medianOf(deskewed_residuals), 0.01);
    EXPECT_LT(medianOf(deskewed_residuals), 0.2 * medianOf(raw_residuals));
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(LioEstimator, TracksASyntheticDriveLidarOnly) {
  LioConfig config = roomConfig();
  config.use_imu = false;
  const DriveOutcome out = drive(config, 4.0);
  EXPECT_GT(out.tracked, 35);
  EXPECT_LT(out.position_error, 0.08);
  EXPECT_LT(out.yaw_error_deg, 1.0);
}

TEST(LioEstimator, ImuStampsThatRepeatOrGoBackAreDroppedAndCounted) {
  LioEstimator estimator(roomConfig());
  ImuSample s;
  s.stamp = 1.0;
  s.accel = Eigen::Vector3d(0, 0, 9.8);
  EXPECT_EQ(estimator.addImu(s), ImuInput::kAccepted);
  EXPECT_EQ(estimator.addImu(s), ImuInput::kStampNotIncreasing);
  s.stamp = 0.5;
  EXPECT_EQ(estimator.addImu(s), ImuInput::kStampNotIncreasing);
  s.stamp = 2.0;
  s.gyro.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(estimator.addImu(s), ImuInput::kNotFinite);
  EXPECT_EQ(estimator.counters().imu_not_increasing, 2U);
  EXPECT_EQ(estimator.counters().imu_not_finite, 1U);
}

TEST(LioEstimator, EmptyNanOldAndTimelessCloudsAreHandled) {
  const testing::SyntheticDrive truth(3.0, 1.0, 2.5);
  LioEstimator estimator(roomConfig());
  double imu_t = 0.0;
  auto feed = [&](double until) {
    for (; imu_t <= until + 1e-9; imu_t += 0.005) estimator.addImu(truth.imu(imu_t));
  };
  common::LidarScan empty;
  empty.stamp = 0.0;
  EXPECT_EQ(estimator.processScan(empty).status, ScanStatus::kRejected);
  common::LidarScan nan_cloud = truth.sweep(0.0);
  for (auto& p : nan_cloud.points) p.x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(estimator.processScan(nan_cloud).status, ScanStatus::kRejected);
  EXPECT_EQ(estimator.counters().scans_too_few_points, 2U);

  ScanResult r;
  for (double t0 = 0.0; t0 < 1.55; t0 += 0.1) {
    feed(t0 + 0.1);
    r = estimator.processScan(truth.sweep(t0));
  }
  ASSERT_EQ(r.status, ScanStatus::kTracked);
  // A sweep older than the last one.
  r = estimator.processScan(truth.sweep(1.0));
  EXPECT_EQ(r.status, ScanStatus::kRejected);
  EXPECT_EQ(estimator.counters().scans_out_of_order, 1U);
  // A cloud without a time field: times from the azimuth.
  feed(1.7);
  common::LidarScan timeless = truth.sweep(1.6);
  timeless.has_time = false;
  for (auto& p : timeless.points) p.time = 0.0F;
  r = estimator.processScan(timeless);
  EXPECT_EQ(r.status, ScanStatus::kTracked);
  EXPECT_TRUE(r.base_pose.matrix().allFinite());
  // An IMU gap: no readings for 0.3 s; the sweep is still tracked (constant velocity).
  imu_t = 2.0;
  feed(2.1);
  r = estimator.processScan(truth.sweep(2.0));
  EXPECT_EQ(estimator.counters().imu_dropouts, 1U);
  EXPECT_FALSE(r.imu_used);
  EXPECT_EQ(r.status, ScanStatus::kTracked);
  const Eigen::Isometry3d expected = truth.pose(0.0).inverse() * truth.pose(r.stamp);
  EXPECT_LT((expected.translation() - r.base_pose.translation()).norm(), 0.1);
}

TEST(LioEstimator, ResetStartsOver) {
  const testing::SyntheticDrive truth(2.0, 1.0, 2.5);
  LioEstimator estimator(roomConfig());
  double imu_t = 0.0;
  for (double t0 = 0.0; t0 < 1.0; t0 += 0.1) {
    for (; imu_t <= t0 + 0.1 + 1e-9; imu_t += 0.005) estimator.addImu(truth.imu(imu_t));
    estimator.processScan(truth.sweep(t0));
  }
  ASSERT_TRUE(estimator.initialised());
  EXPECT_GT(estimator.localMaps().planes.pointCount(), 0U);
  estimator.reset();
  EXPECT_FALSE(estimator.initialised());
  EXPECT_EQ(estimator.localMaps().planes.pointCount(), 0U);
  EXPECT_TRUE(estimator.window().frames.empty());
}

TEST(LioEstimator, ResetForgetsWhereStartAtPutTheOdomFrame) {
  const testing::SyntheticDrive truth(1.0, 1.0, 2.5);
  const Eigen::Isometry3d there =
      isometryFromXyzRpy(Eigen::Vector3d(5.0, 5.0, 0.0), Eigen::Vector3d::Zero());
  LioConfig config = roomConfig();
  config.use_imu = false;  // starts on the first sweep
  for (const bool reset : {false, true}) {
    LioEstimator estimator(config);
    estimator.startAt(there);
    if (reset) estimator.reset();
    const ScanResult r = estimator.processScan(truth.sweep(0.0));
    ASSERT_EQ(r.status, ScanStatus::kTracked) << r.message;
    EXPECT_NEAR((r.base_pose.translation() - there.translation()).norm(), reset ? 7.07 : 0.0, 0.05);
  }
}

TEST(LioConfig, DefaultsAreValidAndBadValuesNamed) {
  EXPECT_EQ(LioConfig{}.validate(), "");
  LioConfig c;
  c.window_size = 1;
  EXPECT_NE(c.validate().find("window_size"), std::string::npos);
  c = LioConfig{};
  c.max_range = 0.5;
  EXPECT_NE(c.validate().find("max_range"), std::string::npos);
  c = LioConfig{};
  c.imu_noise.gyro_noise_density = -1.0;
  EXPECT_NE(c.validate().find("gyro_noise_density"), std::string::npos);
}

}  // namespace
}  // namespace lidar_active_slam::lio
