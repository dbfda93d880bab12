// The voxel-hash local map: the pruned nearest-neighbour search against its plain twin.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_active_slam/lio/voxel_map.hpp"

namespace lidar_active_slam::lio {
namespace {

TEST(VoxelMap, NearestMatchesTheNaiveSearch) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (double voxel : {0.5, 1.0}) {
    VoxelMap map(voxel, 20);
    std::vector<Eigen::Vector3d> points;
    // Clustered and sparse parts: some queries have fewer than k candidates.
    for (int i = 0; i < 3000; ++i) points.emplace_back(u(rng), u(rng), 0.1 * u(rng));
    for (int i = 0; i < 200; ++i) points.emplace_back(u(rng), u(rng), 2.0 + u(rng));
    map.add(points);
    for (int k : {1, 5, 10, 20}) {
      for (int trial = 0; trial < 500; ++trial) {
        const Eigen::Vector3d q(1.2 * u(rng), 1.2 * u(rng), 0.8 * u(rng));
        std::vector<Eigen::Vector3d> fast(20), naive(20);
        std::vector<double> fast_sq(20), naive_sq(20);
        const int n = map.nearest(q, k, fast.data(), fast_sq.data());
        ASSERT_EQ(n, map.nearestNaive(q, k, naive.data(), naive_sq.data()));
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(fast_sq[i], naive_sq[i], 1e-6) << "voxel " << voxel << " k " << k;
          if (i > 0) {
            EXPECT_LE(fast_sq[i - 1], fast_sq[i]);
          }
          EXPECT_NEAR((fast[i] - q).squaredNorm(), fast_sq[i], 1e-5);
        }
      }
    }
  }
}

TEST(VoxelMap, NearestOnAnEmptyMapFindsNothing) {
  VoxelMap map(1.0, 20);
  Eigen::Vector3d p[5];
  double sq[5];
  EXPECT_EQ(map.nearest(Eigen::Vector3d(1, 2, 3), 5, p, sq), 0);
  EXPECT_EQ(map.nearestNaive(Eigen::Vector3d(1, 2, 3), 5, p, sq), 0);
}

}  // namespace
}  // namespace lidar_active_slam::lio
