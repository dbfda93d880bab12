#include "lidar_active_slam/learning/sum_tree.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace lidar_active_slam::learning {
namespace {

// The oracle: the first k whose running sum passes the prefix, by a linear scan.
std::size_t linearFind(const std::vector<double>& p, double prefix) {
  double sum = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k] > 0.0) last_positive = k;
    sum += p[k];
    if (prefix < sum && p[k] > 0.0) return k;
  }
  return last_positive;
}

TEST(SumTree, MatchesLinearScanOnRandomPriorities) {
  for (std::size_t capacity : {1UL, 2UL, 7UL, 64UL, 1000UL}) {
    SumTree tree(capacity);
    std::vector<double> p(capacity, 0.0);
    std::mt19937_64 rng(capacity);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int round = 0; round < 2000; ++round) {
      const std::size_t k = rng() % capacity;
      p[k] = u(rng) < 0.2 ? 0.0 : u(rng) * 10.0;
      tree.set(k, p[k]);
      double total = 0.0;
      for (double x : p) total += x;
      ASSERT_NEAR(tree.total(), total, 1e-9 * (1.0 + total));
      if (total <= 0.0) continue;
      const double prefix = u(rng) * total;
      const std::size_t expected = linearFind(p, prefix);
      const std::size_t got = tree.find(prefix);
      // Rounding may put a prefix that sits exactly on a boundary on either side.
      if (got != expected) {
        double before = 0.0;
        for (std::size_t i = 0; i < expected; ++i) before += p[i];
        ASSERT_NEAR(prefix, got < expected ? before : before + p[expected], 1e-9 * total)
            << "capacity " << capacity << " round " << round;
      }
      ASSERT_GT(p[got], 0.0);
    }
  }
}

TEST(SumTree, SamplingFrequenciesFollowPriorities) {
  SumTree tree(5);
  const std::vector<double> p = {1.0, 0.0, 3.0, 4.0, 2.0};
  for (std::size_t k = 0; k < p.size(); ++k) tree.set(k, p[k]);
  std::vector<int> counts(p.size(), 0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int draws = 100000;
  for (int i = 0; i < draws; ++i) ++counts[tree.find(u(rng) * tree.total())];
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(counts[k] / static_cast<double>(draws), p[k] / 10.0, 0.01) << k;
  }
  EXPECT_EQ(counts[1], 0);
}

TEST(SumTree, ClampsPrefixAndTracksMinAndMax) {
  SumTree tree(4);
  EXPECT_THROW(tree.find(0.0), std::logic_error);
  EXPECT_EQ(tree.minPositive(), 0.0);
  tree.set(1, 2.0);
  tree.set(3, 0.5);
  EXPECT_EQ(tree.find(-5.0), 1U);
  EXPECT_EQ(tree.find(100.0), 3U);
  EXPECT_EQ(tree.find(tree.total()), 3U);
  EXPECT_DOUBLE_EQ(tree.minPositive(), 0.5);
  EXPECT_DOUBLE_EQ(tree.maxPriority(), 2.0);
  tree.set(3, 0.0);
  EXPECT_DOUBLE_EQ(tree.minPositive(), 2.0);
  EXPECT_EQ(tree.find(100.0), 1U);
}

TEST(SumTree, RejectsBadInput) {
  EXPECT_THROW(SumTree(0), std::invalid_argument);
  SumTree tree(3);
  EXPECT_THROW(tree.set(3, 1.0), std::invalid_argument);
  EXPECT_THROW(tree.set(0, -1.0), std::invalid_argument);
  EXPECT_THROW(tree.set(0, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(tree.set(0, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::learning
