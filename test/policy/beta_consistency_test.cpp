// Eq. 7 at and around its threshold, and action selection on hand-made Q values.
#include <cmath>

#include <gtest/gtest.h>

#include "lidar_active_slam/policy/beta_consistency.hpp"

namespace lidar_active_slam::policy {
namespace {

// Q2 whose softmax gives p[best] - p[previous] = gap exactly for a 2-action table:
// p0 - p1 = tanh((q0 - q1) / 2), so q0 - q1 = 2 atanh(gap).
std::vector<float> twoActionsWithGap(double gap) {
  return {static_cast<float>(2.0 * std::atanh(gap)), 0.0F};
}

TEST(Softmax, IsStableAndSumsToOne) {
  const std::vector<double> p = softmax({1000.0F, 1000.0F, 999.0F});
  EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-12);
  EXPECT_NEAR(p[0], p[1], 1e-12);
  EXPECT_NEAR(p[0] / p[2], std::exp(1.0), 1e-9);
}

TEST(BetaConsistency, WithoutAPreviousTurnTheBestIsTaken) {
  const AngularChoice c = selectAngular({0.1F, 0.7F, 0.3F}, -1, 0.5);
  EXPECT_EQ(c.index, 1);
  EXPECT_FALSE(c.kept_previous);
  EXPECT_EQ(selectAngular({0.1F, 0.7F, 0.3F}, 9, 0.5).index, 1);  // out of the table
}

TEST(BetaConsistency, KeepsThePreviousTurnBelowTheThreshold) {
  const double beta = 0.05;
  const AngularChoice below = selectAngular(twoActionsWithGap(0.049), 1, beta);
  EXPECT_EQ(below.index, 1);
  EXPECT_TRUE(below.kept_previous);
  const AngularChoice above = selectAngular(twoActionsWithGap(0.051), 1, beta);
  EXPECT_EQ(above.index, 0);
  EXPECT_FALSE(above.kept_previous);
}

TEST(BetaConsistency, AtTheThresholdTheBestWins) {
  // "kept while difference < beta": a difference of exactly beta changes the turn. Use a beta
  // computed from the float Q values themselves so the comparison is exact.
  const std::vector<float> q = twoActionsWithGap(0.05);
  const std::vector<double> p = softmax(q);
  const double gap = p[0] - p[1];
  EXPECT_EQ(selectAngular(q, 1, gap).index, 0);
  EXPECT_EQ(selectAngular(q, 1, std::nextafter(gap, 1.0)).index, 1);
}

TEST(BetaConsistency, BetaZeroAlwaysTakesTheBestAndTheSameTurnIsNotAHold) {
  EXPECT_EQ(selectAngular(twoActionsWithGap(1e-6), 1, 0.0).index, 0);
  const AngularChoice same = selectAngular({0.0F, 1.0F, 0.0F}, 1, 0.9);
  EXPECT_EQ(same.index, 1);
  EXPECT_FALSE(same.kept_previous);
}

TEST(BetaConsistency, NineActionTable) {
  std::vector<float> q(9, 0.0F);
  q[4] = 0.02F;  // go straight is marginally best
  q[2] = 0.0F;   // the previous turn, -pi/6
  const std::vector<double> p = softmax(q);
  ASSERT_LT(p[4] - p[2], 0.05);
  EXPECT_EQ(selectAngular(q, 2, 0.05).index, 2);
  q[4] = 3.0F;  // now clearly best
  EXPECT_EQ(selectAngular(q, 2, 0.05).index, 4);
}

TEST(ActionSelection, ArgmaxTakesTheFirstOfTies) {
  EXPECT_EQ(argmax({0.5F, 2.0F, 2.0F, -1.0F}), 1);
  EXPECT_EQ(argmax({-3.0F}), 0);
}

TEST(BetaSchedule, RampsLinearlyFromStartToEnd) {
  EXPECT_DOUBLE_EQ(betaSchedule(0), 0.001);
  EXPECT_DOUBLE_EQ(betaSchedule(100000), 0.0255);
  EXPECT_DOUBLE_EQ(betaSchedule(200000), 0.05);
  EXPECT_DOUBLE_EQ(betaSchedule(500000), 0.05);
  EXPECT_DOUBLE_EQ(betaSchedule(-5), 0.001);
}

}  // namespace
}  // namespace lidar_active_slam::policy
