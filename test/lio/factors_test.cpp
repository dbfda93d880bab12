// Every factor's analytic Jacobian against central differences on its manifold's tangent.
#include <memory>
#include <random>
#include <vector>

#include <ceres/loss_function.h>
#include <gtest/gtest.h>

#include "lidar_active_slam/lio/factors/ground_factor.hpp"
#include "lidar_active_slam/lio/factors/imu_factor.hpp"
#include "lidar_active_slam/lio/factors/point_to_line_factor.hpp"
#include "lidar_active_slam/lio/factors/point_to_plane_factor.hpp"
#include "lidar_active_slam/lio/factors/scan_factor.hpp"
#include "lidar_active_slam/lio/factors/speed_bias_prior_factor.hpp"
#include "lidar_active_slam/lio/so3.hpp"

namespace lidar_active_slam::lio {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<double> randomPose(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(expSo3(Eigen::Vector3d(n(*rng), n(*rng), n(*rng))));
  return {3 * n(*rng), 3 * n(*rng), n(*rng), q.x(), q.y(), q.z(), q.w()};
}

std::vector<double> randomSpeedBias(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {n(*rng),        n(*rng),        0.2 * n(*rng),  0.05 * n(*rng), 0.05 * n(*rng),
          0.05 * n(*rng), 0.01 * n(*rng), 0.01 * n(*rng), 0.01 * n(*rng)};
}

// Compares d(residual)/d(tangent) of every block: analytic (ambient Jacobian times the manifold's
// PlusJacobian) against central differences through Plus. is_pose says which blocks are poses.
void expectJacobiansMatch(const ceres::CostFunction& f, std::vector<std::vector<double>> blocks,
                          const std::vector<bool>& is_pose, double tolerance) {
  const int m = f.num_residuals();
  std::vector<double*> params;
  for (auto& b : blocks) params.push_back(b.data());
  std::vector<Matrix> analytic;
  std::vector<double*> jac;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    analytic.emplace_back(m, static_cast<int>(blocks[i].size()));
    jac.push_back(analytic.back().data());
  }
  Eigen::VectorXd r0(m);
  ASSERT_TRUE(f.Evaluate(params.data(), r0.data(), jac.data()));
  ASSERT_TRUE(r0.allFinite());
  PoseManifold manifold;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const int ambient = static_cast<int>(blocks[i].size());
    const int tangent = is_pose[i] ? 6 : ambient;
    Matrix plus = Matrix::Identity(ambient, tangent);
    if (is_pose[i]) manifold.PlusJacobian(blocks[i].data(), plus.data());
    const Matrix analytic_tangent = analytic[i] * plus;
    Matrix numeric(m, tangent);
    const std::vector<double> base = blocks[i];
    const double h = 1e-6;
    for (int k = 0; k < tangent; ++k) {
      Eigen::VectorXd rp(m), rm(m);
      for (int sign : {1, -1}) {
        std::vector<double> delta(tangent, 0.0);
        delta[k] = sign * h;
        if (is_pose[i]) {
          manifold.Plus(base.data(), delta.data(), blocks[i].data());
        } else {
          blocks[i] = base;
          blocks[i][k] += sign * h;
        }
        params[i] = blocks[i].data();
        ASSERT_TRUE(f.Evaluate(params.data(), sign > 0 ? rp.data() : rm.data(), nullptr));
      }
      blocks[i] = base;
      numeric.col(k) = (rp - rm) / (2 * h);
    }
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    EXPECT_LT((analytic_tangent - numeric).cwiseAbs().maxCoeff(), tolerance * scale)
        << "block " << i << "\nanalytic\n"
        << analytic_tangent << "\nnumeric\n"
        << numeric;
  }
}

TEST(Factors, PointToPlaneJacobian) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 10; ++trial) {
    std::unique_ptr<ceres::CostFunction> f(PointToPlaneFactor::Create(
        Eigen::Vector3d(3.0, -2.0, 1.0 + trial), Eigen::Vector3d(1, 2, 3).normalized(), 0.7, 20.0));
    expectJacobiansMatch(*f, {randomPose(&rng)}, {true}, 1e-6);
  }
}

TEST(Factors, PointToLineJacobian) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    std::unique_ptr<ceres::CostFunction> f(
        PointToLineFactor::Create(Eigen::Vector3d(5.0, 1.0 - trial, 0.5), Eigen::Vector3d(1, 1, 0),
                                  Eigen::Vector3d(0.2, -0.3, 1.0), 20.0));
    expectJacobiansMatch(*f, {randomPose(&rng)}, {true}, 1e-6);
  }
}

// Planes and lines near the points of a pose block, half of them offset far enough to fall in
// Huber's linear region (whitened residual above the scale), half within its quadratic region.
ScanMatches randomMatches(const std::vector<double>& pose, std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d r = poseRotation(pose.data()).toRotationMatrix();
  const Eigen::Vector3d t = posePosition(pose.data());
  ScanMatches matches;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d point(5 * n(*rng), 5 * n(*rng), n(*rng));
    const Eigen::Vector3d normal = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized();
    const double offset = (k % 2 == 0 ? 0.03 : 0.5) * n(*rng);
    matches.planes.push_back({point, normal, -normal.dot(r * point + t) + offset});
  }
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d point(5 * n(*rng), 5 * n(*rng), n(*rng));
    const Eigen::Vector3d direction = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized();
    const Eigen::Vector3d offset =
        (k % 2 == 0 ? 0.03 : 0.5) * Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
    matches.lines.push_back({point, r * point + t + 2.0 * n(*rng) * direction + offset, direction});
  }
  return matches;
}

TEST(Factors, ScanFactorJacobian) {
  std::mt19937 rng(6);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<double> pose = randomPose(&rng);
    const ScanMatches matches = randomMatches(pose, &rng);
    // Scale 2 (whitened) with weight 20: quadratic within 0.1 m, as lio.yaml's huber_loss.
    std::unique_ptr<ceres::CostFunction> f(ScanFactor::Create(matches, 20.0, 2.0));
    ASSERT_EQ(f->num_residuals(), 12 + 3 * 6);
    expectJacobiansMatch(*f, {pose}, {true}, 1e-5);
  }
}

TEST(Factors, ScanFactorCostIsTheSumOfHuberLossesOfTheSingleFactors) {
  std::mt19937 rng(7);
  const double weight = 20.0;
  const double scale = 2.0;
  int inliers = 0;
  int outliers = 0;
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> pose = randomPose(&rng);
    const ScanMatches matches = randomMatches(pose, &rng);
    std::unique_ptr<ceres::CostFunction> f(ScanFactor::Create(matches, weight, scale));
    const double* params[] = {pose.data()};
    Eigen::VectorXd r(f->num_residuals());
    ASSERT_TRUE(f->Evaluate(params, r.data(), nullptr));
    ceres::HuberLoss huber(scale);
    double expected = 0.0;
    for (std::size_t k = 0; k < matches.planes.size(); ++k) {
      const PlaneMatch& m = matches.planes[k];
      std::unique_ptr<ceres::CostFunction> single(
          PointToPlaneFactor::Create(m.point, m.normal, m.d, weight));
      double e = 0.0;
      ASSERT_TRUE(single->Evaluate(params, &e, nullptr));
      double rho[3];
      huber.Evaluate(e * e, rho);
      expected += rho[0];
      (e * e > scale * scale ? outliers : inliers) += 1;
      // Inside the quadratic region the row is the single factor's residual itself.
      if (e * e <= scale * scale) {
        EXPECT_NEAR(r(static_cast<int>(k)), e, 1e-12);
      }
    }
    for (const LineMatch& m : matches.lines) {
      std::unique_ptr<ceres::CostFunction> single(
          PointToLineFactor::Create(m.point, m.anchor, m.direction, weight));
      Eigen::Vector3d e;
      ASSERT_TRUE(single->Evaluate(params, e.data(), nullptr));
      double rho[3];
      huber.Evaluate(e.squaredNorm(), rho);
      expected += rho[0];
    }
    EXPECT_NEAR(r.squaredNorm(), expected, 1e-9 * std::max(1.0, expected));
  }
  EXPECT_GT(inliers, 0);
  EXPECT_GT(outliers, 0);
}

TEST(Factors, HuberRowScaleIsContinuousAtTheScale) {
  double f_in = 0.0, d_in = 0.0, f_out = 0.0, d_out = 0.0;
  huberRowScale(4.0, 4.0, &f_in, &d_in);
  huberRowScale(4.0 + 1e-9, 4.0, &f_out, &d_out);
  EXPECT_DOUBLE_EQ(f_in, 1.0);
  EXPECT_NEAR(f_out, 1.0, 1e-9);
  EXPECT_NEAR(d_out, 0.0, 1e-9);
  // Far out, rho(s) = 2 c sqrt(s) - c^2: the scaled residual grows like sqrt(|r|).
  huberRowScale(400.0, 4.0, &f_out, &d_out);
  EXPECT_NEAR(f_out * f_out * 400.0, 2.0 * 2.0 * 20.0 - 4.0, 1e-9);
}

TEST(Factors, GroundJacobian) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    std::unique_ptr<ceres::CostFunction> f(GroundFactor::Create(0.02, 0.01));
    std::vector<double> a = randomPose(&rng);
    std::vector<double> b = randomPose(&rng);
    expectJacobiansMatch(*f, {a, b}, {true, true}, 1e-5);
  }
}

TEST(Factors, GroundResidualIsZeroOnAConstantSlope) {
  // Two poses on a 10 % ramp, yawed differently: no height change in frame i, no tilt change.
  const Eigen::Matrix3d slope = expSo3(Eigen::Vector3d(0.0, -0.0997, 0.0));
  std::vector<double> a(7), b(7);
  const Eigen::Quaterniond qa(slope * expSo3(Eigen::Vector3d(0, 0, 0.3)));
  const Eigen::Quaterniond qb(slope * expSo3(Eigen::Vector3d(0, 0, 0.5)));
  const Eigen::Vector3d pb = slope * Eigen::Vector3d(1.0, 0.4, 0.0);
  a = {0, 0, 0, qa.x(), qa.y(), qa.z(), qa.w()};
  b = {pb.x(), pb.y(), pb.z(), qb.x(), qb.y(), qb.z(), qb.w()};
  std::unique_ptr<ceres::CostFunction> f(GroundFactor::Create(0.02, 0.01));
  const double* params[] = {a.data(), b.data()};
  Eigen::Vector3d r;
  ASSERT_TRUE(f->Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  // A bump: the second pose pitched by 2 degrees more is penalised.
  const Eigen::Quaterniond qc(slope * expSo3(Eigen::Vector3d(0, -0.035, 0)) *
                              expSo3(Eigen::Vector3d(0, 0, 0.5)));
  b[3] = qc.x();
  b[4] = qc.y();
  b[5] = qc.z();
  b[6] = qc.w();
  ASSERT_TRUE(f->Evaluate(params, r.data(), nullptr));
  EXPECT_GT(r.norm(), 3.0);
}

TEST(Factors, ImuJacobian) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    auto pre = std::make_shared<ImuPreintegration>(
        Eigen::Vector3d(0.02, -0.01, 0.03), Eigen::Vector3d(0.001, 0.002, -0.001), ImuNoise{});
    for (int k = 0; k < 20; ++k) {
      pre->integrate(0.005, Eigen::Vector3d(0.5 * n(rng), 0.3 * n(rng), 9.8 + 0.2 * n(rng)),
                     Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), 0.8 + 0.1 * n(rng)));
    }
    std::unique_ptr<ceres::CostFunction> f(ImuFactor::Create(pre, Eigen::Vector3d(0, 0, -9.81)));
    // Residuals are whitened by a small covariance, so compare relative to their size.
    expectJacobiansMatch(
        *f, {randomPose(&rng), randomSpeedBias(&rng), randomPose(&rng), randomSpeedBias(&rng)},
        {true, false, true, false}, 1e-5);
  }
}

TEST(Factors, SpeedBiasPriorJacobian) {
  std::mt19937 rng(5);
  Eigen::Matrix<double, kSpeedBiasSize, 1> mean;
  mean << 1, 2, 3, 0.1, 0.2, 0.3, 0.01, 0.02, 0.03;
  std::unique_ptr<ceres::CostFunction> f(SpeedBiasPriorFactor::Create(mean, 0.05, 0.02, 0.002));
  expectJacobiansMatch(*f, {randomSpeedBias(&rng)}, {false}, 1e-6);
}

TEST(Factors, ImuResidualIsZeroForTheIntegratedMotion) {
  auto pre = std::make_shared<ImuPreintegration>(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                 ImuNoise{});
  const Eigen::Vector3d gravity(0, 0, -9.81);
  for (int k = 0; k < 20; ++k)
    pre->integrate(0.005, Eigen::Vector3d(1.0, 0.2, 9.81), Eigen::Vector3d(0, 0, 0.5));
  // State j predicted from state i and the deltas (Forster et al., eq. 33).
  const Eigen::Matrix3d ri = expSo3(Eigen::Vector3d(0.1, -0.2, 0.3));
  const Eigen::Vector3d pi(1, 2, 3), vi(0.5, 0.1, 0.0);
  const double dt = pre->deltaTime();
  const Eigen::Matrix3d rj = ri * pre->deltaRotation();
  const Eigen::Vector3d vj = vi + gravity * dt + ri * pre->deltaVelocity();
  const Eigen::Vector3d pj = pi + vi * dt + 0.5 * gravity * dt * dt + ri * pre->deltaPosition();
  const Eigen::Quaterniond qi(ri), qj(rj);
  std::vector<double> a = {pi.x(), pi.y(), pi.z(), qi.x(), qi.y(), qi.z(), qi.w()};
  std::vector<double> b = {pj.x(), pj.y(), pj.z(), qj.x(), qj.y(), qj.z(), qj.w()};
  std::vector<double> sa = {vi.x(), vi.y(), vi.z(), 0, 0, 0, 0, 0, 0};
  std::vector<double> sb = {vj.x(), vj.y(), vj.z(), 0, 0, 0, 0, 0, 0};
  std::unique_ptr<ceres::CostFunction> f(ImuFactor::Create(pre, gravity));
  const double* params[] = {a.data(), sa.data(), b.data(), sb.data()};
  Eigen::Matrix<double, 15, 1> r;
  ASSERT_TRUE(f->Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-4);
}

}  // namespace
}  // namespace lidar_active_slam::lio
