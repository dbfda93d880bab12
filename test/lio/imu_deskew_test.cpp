// deskewWithImu: a sweep taken while turning (and driving) with the LiDAR off the IMU's origin is
// moved into the LiDAR frame at its end from the gyro readings alone, and then matches the room;
// bad inputs give a named status and the scan unchanged.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include <gtest/gtest.h>

#include "lidar_active_slam/common/box_room_scan.hpp"
#include "lidar_active_slam/lio/imu_deskew.hpp"
#include "lidar_active_slam/lio/so3.hpp"
#include "turning_room.hpp"

namespace lidar_active_slam::lio {
namespace {

using test_support::bodyAt;
using test_support::kRoom;
using test_support::surfaceDistance;

// The LiDAR 0.2 m ahead of and 0.17 m above the IMU, turned 5 deg about z, as a test of the
// lever arm: a pure turn moves it too.
Eigen::Isometry3d lidarInImu() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = expSo3(Eigen::Vector3d(0, 0, 5.0 * M_PI / 180.0));
  t.translation() = Eigen::Vector3d(0.2, 0.0, 0.17);
  return t;
}

constexpr double kStamp = 100.0;

// A VLP-16 sweep of the room from the moving LiDAR, in its own frame, stamped kStamp.
common::LidarScan movingSweep(double v, double w) {
  common::LidarScan scan;
  scan.stamp = kStamp;
  scan.frame_id = "velodyne";
  scan.has_ring = scan.has_time = true;
  const common::SpinningLidarPattern pattern;
  const int firings = pattern.firings_per_revolution;
  for (int f = 0; f < firings; ++f) {
    const double t = pattern.period * f / firings;
    const Eigen::Isometry3d lidar = bodyAt(t, v, w) * lidarInImu();
    const double azimuth = -2.0 * M_PI * f / firings;  // clockwise
    for (int ring = 0; ring < pattern.rings; ++ring) {
      const double e =
          pattern.lowest_elevation +
          (pattern.highest_elevation - pattern.lowest_elevation) * ring / (pattern.rings - 1);
      const Eigen::Vector3d dir(std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth),
                                std::sin(e));
      const Eigen::Vector3d dir_world = lidar.linear() * dir;
      const Eigen::Vector3d origin = lidar.translation();
      const double range =
          common::boxRoomRange(kRoom, origin.x(), origin.y(), origin.z(),
                               std::atan2(dir_world.y(), dir_world.x()), std::asin(dir_world.z()));
      if (!std::isfinite(range)) continue;
      common::LidarPoint p;
      p.x = float(dir.x() * range);
      p.y = float(dir.y() * range);
      p.z = float(dir.z() * range);
      p.ring = static_cast<std::uint16_t>(ring);
      p.time = float(t);
      scan.points.push_back(p);
    }
  }
  return scan;
}

// 200 Hz gyro readings of a yaw rate w (plus a bias) from 10 ms before the sweep to its last
// reading before the end (the newest one is held over the last few ms).
std::deque<ImuSample> gyroReadings(double w, double bias = 0.0) {
  std::deque<ImuSample> imu;
  for (int k = -2; k <= 19; ++k) {
    ImuSample s;
    s.stamp = kStamp + 0.005 * k;
    s.accel = Eigen::Vector3d(0, 0, 9.80665);
    s.gyro = Eigen::Vector3d(0, 0, w + bias);
    imu.push_back(s);
  }
  return imu;
}

// The worst distance of the points (the LiDAR frame at end_time) from the room's surfaces.
double worstError(const common::LidarScan& scan, double end_time, double v, double w) {
  const Eigen::Isometry3d lidar = bodyAt(end_time - kStamp, v, w) * lidarInImu();
  double worst = 0.0;
  for (const auto& p : scan.points) {
    worst = std::max(worst, surfaceDistance(lidar * Eigen::Vector3d(p.x, p.y, p.z)));
  }
  return worst;
}

ImuDeskewConfig config() {
  ImuDeskewConfig c;
  c.lidar_in_imu = lidarInImu();
  return c;
}

TEST(ImuDeskew, RemovesTheTurnOfTheSweep) {
  const double w = M_PI / 3.0;  // the fastest turn of the action set
  const common::LidarScan scan = movingSweep(0.0, w);
  common::LidarScan out;
  const ImuDeskewResult result =
      deskewWithImu(scan, gyroReadings(w), Eigen::Vector3d::Zero(), config(), &out);
  ASSERT_EQ(result.status, ImuDeskewStatus::kDeskewed) << result.message;
  EXPECT_DOUBLE_EQ(result.start_time, kStamp);
  EXPECT_NEAR(result.end_time, kStamp + 0.1 * 1799 / 1800, 1e-6);
  EXPECT_NEAR(result.rotation, w * (result.end_time - result.start_time), 1e-6);
  ASSERT_EQ(out.points.size(), scan.points.size());
  EXPECT_EQ(out.stamp, scan.stamp);
  EXPECT_EQ(out.frame_id, "velodyne");
  for (const auto& p : out.points) ASSERT_FLOAT_EQ(p.time, scan.points.back().time);
  EXPECT_GT(worstError(scan, result.end_time, 0.0, w), 0.5) << "the raw sweep is not smeared";
  EXPECT_LT(worstError(out, result.end_time, 0.0, w), 0.01);
}

TEST(ImuDeskew, TakesTheVelocityForTheTranslation) {
  const double v = 1.8, w = M_PI / 6.0;
  const common::LidarScan scan = movingSweep(v, w);
  common::LidarScan rotated, moved;
  const ImuDeskewResult a =
      deskewWithImu(scan, gyroReadings(w), Eigen::Vector3d::Zero(), config(), &rotated);
  const ImuDeskewResult b =
      deskewWithImu(scan, gyroReadings(w), Eigen::Vector3d(v, 0, 0), config(), &moved);
  ASSERT_TRUE(a.ok() && b.ok());
  // Without the velocity the 0.18 m the robot drove during the sweep stay in; with it they go.
  const double rotation_only = worstError(rotated, a.end_time, v, w);
  EXPECT_GT(rotation_only, 0.1);
  EXPECT_LT(rotation_only, 0.25);
  EXPECT_LT(worstError(moved, b.end_time, v, w), 0.01);
}

TEST(ImuDeskew, SubtractsTheGyroBias) {
  const double w = -M_PI / 4.0, bias = 0.1;
  const common::LidarScan scan = movingSweep(0.0, w);
  ImuDeskewConfig c = config();
  common::LidarScan out;
  ASSERT_TRUE(deskewWithImu(scan, gyroReadings(w, bias), Eigen::Vector3d::Zero(), c, &out).ok());
  const double biased = worstError(out, kStamp + 0.1 * 1799 / 1800, 0.0, w);
  c.gyro_bias = Eigen::Vector3d(0, 0, bias);
  ASSERT_TRUE(deskewWithImu(scan, gyroReadings(w, bias), Eigen::Vector3d::Zero(), c, &out).ok());
  EXPECT_LT(worstError(out, kStamp + 0.1 * 1799 / 1800, 0.0, w), 0.01);
  EXPECT_GT(biased, 0.06);  // 10 mrad over the sweep, seen obliquely on the walls 10 m away
}

void expectUnchanged(const common::LidarScan& in, const common::LidarScan& out) {
  ASSERT_EQ(in.points.size(), out.points.size());
  EXPECT_EQ(in.stamp, out.stamp);
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    ASSERT_EQ(in.points[i].x, out.points[i].x);
    ASSERT_EQ(in.points[i].y, out.points[i].y);
    ASSERT_EQ(in.points[i].z, out.points[i].z);
    const float a = in.points[i].time, b = out.points[i].time;
    ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << i;
  }
}

ImuDeskewStatus statusOf(const common::LidarScan& scan, const std::deque<ImuSample>& imu,
                         const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) {
  common::LidarScan out;
  const ImuDeskewResult result = deskewWithImu(scan, imu, velocity, config(), &out);
  if (result.status != ImuDeskewStatus::kDeskewed) {
    EXPECT_FALSE(result.message.empty());
    expectUnchanged(scan, out);
  }
  return result.status;
}

TEST(ImuDeskew, BadInputsAreNamedAndLeaveTheScanAlone) {
  const double w = 0.5;
  const common::LidarScan scan = movingSweep(0.0, w);
  const std::deque<ImuSample> good = gyroReadings(w);
  ASSERT_EQ(statusOf(scan, good), ImuDeskewStatus::kDeskewed);

  EXPECT_EQ(statusOf(common::LidarScan{}, good), ImuDeskewStatus::kEmptyScan);
  EXPECT_EQ(statusOf(scan, {}), ImuDeskewStatus::kNoImu);

  std::deque<ImuSample> unsorted = good;
  std::swap(unsorted[5].stamp, unsorted[6].stamp);
  EXPECT_EQ(statusOf(scan, unsorted), ImuDeskewStatus::kImuUnsorted);
  std::deque<ImuSample> repeated = good;
  repeated[6].stamp = repeated[5].stamp;
  EXPECT_EQ(statusOf(scan, repeated), ImuDeskewStatus::kImuUnsorted);

  // The newest reading 60 ms before the sweep's end (max_imu_gap 50 ms): the IMU lags.
  std::deque<ImuSample> lagging = good;
  while (lagging.back().stamp > kStamp + 0.04) lagging.pop_back();
  EXPECT_EQ(statusOf(scan, lagging), ImuDeskewStatus::kImuGap);
  // Readings only from 60 ms into the sweep.
  std::deque<ImuSample> late = good;
  while (late.front().stamp < kStamp + 0.06) late.pop_front();
  EXPECT_EQ(statusOf(scan, late), ImuDeskewStatus::kImuGap);
  // 60 ms without a reading in the middle of the sweep.
  std::deque<ImuSample> holed;
  for (const ImuSample& s : good) {
    if (s.stamp < kStamp + 0.02 || s.stamp > kStamp + 0.08) holed.push_back(s);
  }
  EXPECT_EQ(statusOf(scan, holed), ImuDeskewStatus::kImuGap);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::deque<ImuSample> nan_gyro = good;
  nan_gyro[8].gyro.z() = nan;
  EXPECT_EQ(statusOf(scan, nan_gyro), ImuDeskewStatus::kNotFinite);
  std::deque<ImuSample> nan_stamp = good;
  nan_stamp[8].stamp = nan;
  EXPECT_EQ(statusOf(scan, nan_stamp), ImuDeskewStatus::kNotFinite);
  EXPECT_EQ(statusOf(scan, good, Eigen::Vector3d(nan, 0, 0)), ImuDeskewStatus::kNotFinite);
  common::LidarScan nan_time = scan;
  nan_time.points[10].time = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(statusOf(nan_time, good), ImuDeskewStatus::kNotFinite);
}

// A cloud whose points all carry one time (lio_node's de-skewed sweep) has nothing to undo: it is
// passed on as it is, which counts as ok.
TEST(ImuDeskew, ASweepWithoutTimeSpreadIsPassedOn) {
  common::LidarScan scan = movingSweep(0.0, 0.0);
  for (auto& p : scan.points) p.time = 0.0F;
  common::LidarScan out;
  const ImuDeskewResult result = deskewWithImu(scan, {}, Eigen::Vector3d::Zero(), config(), &out);
  EXPECT_EQ(result.status, ImuDeskewStatus::kNoSweep);
  EXPECT_TRUE(result.ok());
  expectUnchanged(scan, out);
}

TEST(ImuDeskew, ConfigNamesTheBadValue) {
  ImuDeskewConfig c;
  EXPECT_EQ(c.validate(), "");
  for (double gap : {0.0, -0.01, 2.0, std::numeric_limits<double>::quiet_NaN()}) {
    c.max_imu_gap = gap;
    EXPECT_NE(c.validate().find("max_imu_gap"), std::string::npos) << gap;
  }
  c = ImuDeskewConfig{};
  c.gyro_bias.x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(c.validate().find("gyro_bias"), std::string::npos);
}

TEST(ImuHistory, KeepsSortedRecentReadings) {
  ImuHistory history(0.1);
  ImuSample s;
  for (int k = 0; k < 50; ++k) {
    s.stamp = 10.0 + 0.005 * k;
    ASSERT_EQ(history.add(s), ImuHistory::Input::kAccepted);
  }
  // 0.1 s behind the newest (10.245): 21 readings from 10.145 on.
  EXPECT_EQ(history.readings().size(), 21U);
  EXPECT_DOUBLE_EQ(history.readings().back().stamp, 10.245);
  s.stamp = 10.245;
  EXPECT_EQ(history.add(s), ImuHistory::Input::kStampNotIncreasing);
  s.stamp = 1.0;  // far in the past: one stray reading does not wipe the history
  EXPECT_EQ(history.add(s), ImuHistory::Input::kStampNotIncreasing);
  s.stamp = 10.3;
  s.gyro.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(history.add(s), ImuHistory::Input::kNotFinite);
  s.gyro.x() = 0.0;
  s.accel.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(history.add(s), ImuHistory::Input::kNotFinite);
  EXPECT_EQ(history.readings().size(), 21U);
  EXPECT_DOUBLE_EQ(history.readings().back().stamp, 10.245);
  history.clear();
  s.accel.y() = 0.0;
  s.stamp = 2.0;
  EXPECT_EQ(history.add(s), ImuHistory::Input::kAccepted);
  EXPECT_EQ(history.readings().size(), 1U);
}

}  // namespace
}  // namespace lidar_active_slam::lio
