#include "lidar_active_slam/learning/running_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace lidar_active_slam::learning {
namespace {

TEST(RunningMeanStd, MatchesTwoPassStatisticsOverBatches) {
  std::mt19937_64 rng(4);
  std::normal_distribution<float> n(3.0F, 2.0F);
  RunningMeanStd stats(2);
  std::vector<float> all;
  for (int batch = 0; batch < 20; ++batch) {
    std::vector<float> x(2 * (1 + batch % 7));
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = n(rng) * (i % 2 == 0 ? 1.0F : 0.1F);
    stats.update(x.data(), x.size() / 2);
    all.insert(all.end(), x.begin(), x.end());
  }
  for (std::size_t j = 0; j < 2; ++j) {
    double mean = 0.0;
    const std::size_t count = all.size() / 2;
    for (std::size_t i = 0; i < count; ++i) mean += all[2 * i + j];
    mean /= static_cast<double>(count);
    double var = 0.0;
    for (std::size_t i = 0; i < count; ++i) var += std::pow(all[2 * i + j] - mean, 2);
    var /= static_cast<double>(count);
    // The 1e-4 prior sample pulls the result a hair towards (0, 1).
    EXPECT_NEAR(stats.mean()[j], mean, 1e-3 * (1 + std::fabs(mean)));
    EXPECT_NEAR(stats.variance()[j], var, 1e-3 * (1 + var));
  }
}

TEST(RunningMeanStd, NormalisesAndClips) {
  RunningMeanStd stats(1);
  const std::vector<float> x = {1.0F, 3.0F, 1.0F, 3.0F};
  stats.update(x.data(), x.size());
  std::vector<float> y = {2.0F, 3.0F, 100.0F};
  stats.normalise(y.data(), y.size(), 5.0F);
  EXPECT_NEAR(y[0], 0.0F, 1e-3);
  EXPECT_NEAR(y[1], 1.0F, 1e-3);
  EXPECT_EQ(y[2], 5.0F);
  EXPECT_THROW(RunningMeanStd(0), std::invalid_argument);
  EXPECT_THROW(stats.restore(1.0, {0.0, 0.0}, {1.0}), std::invalid_argument);
}

TEST(IntrinsicRewardNormaliser, DividesByTheStdOfDiscountedReturns) {
  IntrinsicRewardNormaliser norm(2, 0.5);
  // Environment 0 sees 1, 1, 1: returns 1, 1.5, 1.75.
  norm.normalise(0, 1.0);
  norm.normalise(0, 1.0);
  const double last = norm.normalise(0, 1.0);
  RunningMeanStd ref(1);
  const std::vector<float> returns = {1.0F, 1.5F, 1.75F};
  ref.update(returns.data(), 1);
  ref.update(returns.data() + 1, 1);
  ref.update(returns.data() + 2, 1);
  EXPECT_NEAR(last, 1.0 / std::sqrt(ref.variance()[0] + 1e-8), 1e-6);
  norm.endEpisode(0);
  EXPECT_THROW(norm.normalise(2, 1.0), std::out_of_range);
}

}  // namespace
}  // namespace lidar_active_slam::learning
