#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lidar_active_slam/lio/so3.hpp"
#include "lidar_active_slam/lio/trajectory.hpp"

namespace lidar_active_slam::lio {
namespace {

// A 60 m loop-ish path at 50 Hz with gentle height change.
Trajectory referencePath() {
  Trajectory t;
  for (int i = 0; i <= 2000; ++i) {
    const double s = i * 0.02;
    TimedPose p;
    p.time = 100.0 + s;
    p.pose.linear() = expSo3(Eigen::Vector3d(0, 0, 0.1 * s));
    p.pose.translation() =
        Eigen::Vector3d(10 * std::sin(0.1 * s), 10 * (1 - std::cos(0.1 * s)) + 0.5 * s, 0.02 * s);
    t.push_back(p);
  }
  return t;
}

TEST(Trajectory, RigidlyMovedCopyHasNoError) {
  const Trajectory ref = referencePath();
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = expSo3(Eigen::Vector3d(0.0, 0.0, 1.0));  // heading and position only
  offset.translation() = Eigen::Vector3d(5, -3, 1);
  Trajectory est;
  for (std::size_t i = 0; i < ref.size(); i += 5)
    est.push_back({ref[i].time, offset * ref[i].pose});
  const TrajectoryErrors e = evaluateTrajectory(est, ref);
  EXPECT_EQ(e.matched_poses, est.size());
  EXPECT_LT(e.ate_rmse_m, 1e-9);
  EXPECT_LT(e.rpe_trans_percent, 1e-7);
  EXPECT_LT(e.rpe_rot_deg_per_m, 1e-7);
  EXPECT_LT(e.final_height_error_m, 1e-9);
  EXPECT_LT(e.final_height_error_6dof_start_m, 1e-9);
  EXPECT_NEAR(e.path_length_m, pathLength(ref), 0.05);
}

// A copy in a tilted frame: the shape is right (no ATE after SE(3) alignment), but its z axis is
// not up, so the height goes wrong with the distance; aligning the full start pose hides that.
TEST(Trajectory, TiltedFrameIsAHeightErrorUnlessTheStartPoseIsAligned) {
  const Trajectory ref = referencePath();
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = expSo3(Eigen::Vector3d(0.01, -0.02, 1.0));
  offset.translation() = Eigen::Vector3d(5, -3, 1);
  Trajectory est;
  for (std::size_t i = 0; i < ref.size(); i += 5)
    est.push_back({ref[i].time, offset * ref[i].pose});
  const TrajectoryErrors e = evaluateTrajectory(est, ref);
  EXPECT_LT(e.ate_rmse_m, 1e-9);
  EXPECT_LT(e.final_height_error_6dof_start_m, 1e-9);
  const Eigen::Vector3d moved = ref.back().pose.translation() - ref.front().pose.translation();
  const double expected = std::abs((offset.linear() * moved).z() - moved.z());
  EXPECT_NEAR(e.final_height_error_m, expected, 1e-9);
  EXPECT_GT(e.final_height_error_m, 0.1);
}

TEST(Trajectory, ScaleDriftShowsInEveryMetric) {
  const Trajectory ref = referencePath();
  Trajectory est;
  for (std::size_t i = 0; i < ref.size(); i += 5) {
    TimedPose p = ref[i];
    p.pose.translation() *= 1.01;  // 1 % scale error
    est.push_back(p);
  }
  const TrajectoryErrors e = evaluateTrajectory(est, ref);
  EXPECT_NEAR(e.rpe_trans_percent, 1.0, 0.05);
  EXPECT_GT(e.ate_rmse_m, 0.05);
  EXPECT_NEAR(e.final_height_error_m, 0.01 * ref.back().pose.translation().z(), 1e-3);
  EXPECT_NEAR(e.final_height_error_6dof_start_m, 0.01 * ref.back().pose.translation().z(), 1e-3);
}

TEST(Trajectory, TumRoundTripAndBadFiles) {
  const Trajectory ref = referencePath();
  const std::string path = ::testing::TempDir() + "lio_trajectory_test.tum";
  ASSERT_TRUE(writeTum(path, ref));
  const Trajectory back = readTum(path);
  ASSERT_EQ(back.size(), ref.size());
  EXPECT_LT((back.back().pose.translation() - ref.back().pose.translation()).norm(), 1e-6);
  EXPECT_THROW(readTum(path + ".missing"), std::runtime_error);
  {
    std::ofstream bad(path);
    bad << "1.0 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n";
  }
  EXPECT_THROW(readTum(path), std::runtime_error);  // stamps go back
  {
    std::ofstream bad(path);
    bad << "1.0 0 0 nan 0 0 0 1\n";
  }
  EXPECT_THROW(readTum(path), std::runtime_error);
  EXPECT_THROW(evaluateTrajectory(Trajectory{}, ref), std::invalid_argument);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace lidar_active_slam::lio
