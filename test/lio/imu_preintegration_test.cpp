// Preintegration on analytic trajectories against closed form, and the bias Jacobians against
// re-integration.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "lidar_active_slam/lio/imu_preintegration.hpp"
#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {
namespace {

constexpr double kG = 9.80665;
constexpr double kDt = 0.005;  // 200 Hz

TEST(ImuPreintegration, ConstantRateTurnMatchesClosedForm) {
  // A circle at speed v and yaw rate w: body specific force (0, v w, g), rate (0, 0, w).
  const double v = 1.8, w = M_PI / 3.0, duration = 1.0;
  ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoise{});
  const int steps = static_cast<int>(std::lround(duration / kDt));
  for (int k = 0; k < steps; ++k)
    pre.integrate(kDt, Eigen::Vector3d(0, v * w, kG), Eigen::Vector3d(0, 0, w));
  const double t = duration, yaw = w * t, r = v / w;
  // Frame i at the origin heading +x: p(t) = r (sin wt, 1 - cos wt), v(t) = v (cos, sin).
  const Eigen::Vector3d gravity(0, 0, -kG);
  const Eigen::Vector3d p_j(r * std::sin(yaw), r * (1.0 - std::cos(yaw)), 0.0);
  const Eigen::Vector3d v_j(v * std::cos(yaw), v * std::sin(yaw), 0.0);
  const Eigen::Vector3d v_i(v, 0, 0);
  const Eigen::Vector3d expected_dv = v_j - v_i - gravity * t;
  const Eigen::Vector3d expected_dp = p_j - v_i * t - 0.5 * gravity * t * t;
  EXPECT_NEAR(pre.deltaTime(), duration, 1e-9);
  EXPECT_LT(logSo3(pre.deltaRotation().transpose() * expSo3(Eigen::Vector3d(0, 0, yaw))).norm(),
            1e-9);
  EXPECT_LT((pre.deltaVelocity() - expected_dv).norm(), 1e-4);
  EXPECT_LT((pre.deltaPosition() - expected_dp).norm(), 1e-4);
}

TEST(ImuPreintegration, AcceleratingLineMatchesClosedForm) {
  const double a = 0.7, duration = 2.0;
  ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoise{});
  const int steps = static_cast<int>(std::lround(duration / kDt));
  for (int k = 0; k < steps; ++k)
    pre.integrate(kDt, Eigen::Vector3d(a, 0, kG), Eigen::Vector3d::Zero());
  const double t = duration;
  EXPECT_LT((pre.deltaVelocity() - Eigen::Vector3d(a * t, 0, kG * t)).norm(), 1e-9);
  EXPECT_LT((pre.deltaPosition() - Eigen::Vector3d(0.5 * a * t * t, 0, 0.5 * kG * t * t)).norm(),
            1e-9);
  EXPECT_LT(logSo3(pre.deltaRotation()).norm(), 1e-12);
}

TEST(ImuPreintegration, CovarianceGrowsAndIsSymmetricPositive) {
  ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoise{});
  double previous = 0.0;
  for (int k = 0; k < 40; ++k) {
    pre.integrate(kDt, Eigen::Vector3d(0.3, 0.1, kG), Eigen::Vector3d(0.1, 0.0, 0.5));
    const double trace = pre.covariance().trace();
    EXPECT_GT(trace, previous);
    previous = trace;
  }
  const auto& c = pre.covariance();
  EXPECT_LT((c - c.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::SelfAdjointEigenSolver<ImuPreintegration::Matrix15> eig(c);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  // Velocity variance after T seconds is about sigma_a^2 T per axis.
  const double sigma = ImuNoise{}.accel_noise_density;
  const double velocity_trace = c.block<3, 3>(6, 6).trace();
  EXPECT_NEAR(velocity_trace, 3.0 * sigma * sigma * 0.2, 0.05 * 3.0 * sigma * sigma * 0.2);
}

TEST(ImuPreintegration, BiasJacobiansMatchReintegration) {
  // A wobbly motion so that every bias Jacobian block is exercised.
  auto accel = [](int k) {
    return Eigen::Vector3d(0.5 * std::sin(0.1 * k), 0.3 * std::cos(0.07 * k),
                           kG + 0.2 * std::sin(0.05 * k));
  };
  auto gyro = [](int k) {
    return Eigen::Vector3d(0.2 * std::sin(0.03 * k), 0.1 * std::cos(0.05 * k), 0.9);
  };
  const Eigen::Vector3d ba(0.02, -0.03, 0.01), bg(0.002, -0.001, 0.003);
  const Eigen::Vector3d dba(0.01, 0.02, -0.015), dbg(0.0015, -0.002, 0.001);
  ImuPreintegration pre(ba, bg, ImuNoise{});
  for (int k = 0; k < 100; ++k) pre.integrate(kDt, accel(k), gyro(k));
  ImuPreintegration moved = pre;
  moved.reintegrate(ba + dba, bg + dbg);

  const Eigen::Vector3d rot_err =
      logSo3(pre.correctedRotation(bg + dbg).transpose() * moved.deltaRotation());
  const Eigen::Vector3d vel_err = pre.correctedVelocity(ba + dba, bg + dbg) - moved.deltaVelocity();
  const Eigen::Vector3d pos_err = pre.correctedPosition(ba + dba, bg + dbg) - moved.deltaPosition();
  // First order: what is left is much smaller than the change the correction accounts for.
  const double rot_change = logSo3(pre.deltaRotation().transpose() * moved.deltaRotation()).norm();
  const double vel_change = (moved.deltaVelocity() - pre.deltaVelocity()).norm();
  const double pos_change = (moved.deltaPosition() - pre.deltaPosition()).norm();
  EXPECT_GT(rot_change, 1e-3);
  EXPECT_GT(vel_change, 5e-3);
  EXPECT_GT(pos_change, 2e-3);
  EXPECT_LT(rot_err.norm(), 0.01 * rot_change);
  EXPECT_LT(vel_err.norm(), 0.01 * vel_change);
  EXPECT_LT(pos_err.norm(), 0.02 * pos_change);
}

}  // namespace
}  // namespace lidar_active_slam::lio
