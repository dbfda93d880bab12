// Eq. 7 at and around its threshold, and action selection on hand-made Q values.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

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

// 3 linear x 2 angular actions; the mask is linear-major.
TEST(SelectAction, WithoutAMaskItIsArgmaxAndEq7) {
  const std::vector<float> q1 = {0.1F, 0.9F, 0.3F};
  const std::vector<float> q2 = {0.2F, 0.4F};
  const ActionChoice c = selectAction(q1, q2, -1, 0.05, {}, 0, 0);
  EXPECT_EQ(c.linear, 1);
  EXPECT_EQ(c.angular, 1);
  EXPECT_FALSE(c.masked);
  // beta-consistency as selectAngular: a large beta keeps the previous turn.
  const ActionChoice kept = selectAction(q1, q2, 0, 0.9, {}, 0, 0);
  EXPECT_EQ(kept.angular, 0);
  EXPECT_TRUE(kept.kept_previous);
  // An all-allowed mask changes nothing.
  const ActionChoice same = selectAction(q1, q2, 0, 0.9, std::vector<std::uint8_t>(6, 1), 0, 0);
  EXPECT_EQ(same.linear, kept.linear);
  EXPECT_EQ(same.angular, kept.angular);
  EXPECT_FALSE(same.masked);
}

TEST(SelectAction, AMaskedChoiceTakesTheBestAllowedPair) {
  const std::vector<float> q1 = {0.1F, 0.9F, 0.3F};
  const std::vector<float> q2 = {0.2F, 0.4F};
  // (1, 1) and (1, 0) masked: the best allowed sum is (2, 1) = 0.7, not (0, 1) = 0.5.
  const std::vector<std::uint8_t> allowed = {1, 1, 0, 0, 1, 1};
  const ActionChoice c = selectAction(q1, q2, -1, 0.05, allowed, 0, 0);
  EXPECT_EQ(c.linear, 2);
  EXPECT_EQ(c.angular, 1);
  EXPECT_TRUE(c.masked);
  EXPECT_FALSE(c.all_masked);
  // A kept turn that is masked is not kept: (1, 0) masked, (1, 1) is the best allowed pair.
  const ActionChoice k = selectAction(q1, q2, 0, 0.9, {1, 1, 0, 1, 1, 1}, 0, 0);
  EXPECT_EQ(k.linear, 1);
  EXPECT_EQ(k.angular, 1);
  EXPECT_FALSE(k.kept_previous);
}

TEST(SelectAction, NothingAllowedTakesTheStopAction) {
  const ActionChoice c = selectAction({0.1F, 0.9F, 0.3F}, {0.2F, 0.4F}, -1, 0.05,
                                      std::vector<std::uint8_t>(6, 0), 0, 1);
  EXPECT_EQ(c.linear, 0);
  EXPECT_EQ(c.angular, 1);
  EXPECT_TRUE(c.all_masked);
  EXPECT_THROW(selectAction({0.1F, 0.9F}, {0.2F, 0.4F}, -1, 0.05, {1, 1, 1}, 0, 0),
               std::invalid_argument);
}

// 3 linear x 3 angular actions, the stop pair (0, 1): linear 0 stands, angular 1 goes straight.
TEST(SelectAction, AForbiddenStopIsReplacedByTheBestOtherPair) {
  const std::vector<float> q1 = {0.9F, 0.5F, 0.1F};
  const std::vector<float> q2 = {0.3F, 0.8F, 0.2F};
  // Allowed, the stop pair is the choice; forbidden, the best other sum: (1, 1) = 1.3 beats
  // (0, 0) = 1.2 and (0, 2) = 1.1.
  const ActionChoice plain = selectAction(q1, q2, -1, 0.05, {}, 0, 1);
  EXPECT_EQ(plain.linear, 0);
  EXPECT_EQ(plain.angular, 1);
  const ActionChoice c = selectAction(q1, q2, -1, 0.05, {}, 0, 1, true);
  EXPECT_EQ(c.linear, 1);
  EXPECT_EQ(c.angular, 1);
  EXPECT_TRUE(c.stop_avoided);
  EXPECT_FALSE(c.masked);
  EXPECT_FALSE(c.all_masked);
  // Driving forward masked (a wall ahead): a turn on the spot, (0, 0) = 1.2.
  const std::vector<std::uint8_t> wall = {1, 1, 1, 0, 0, 0, 0, 0, 0};
  const ActionChoice t = selectAction(q1, q2, -1, 0.05, wall, 0, 1, true);
  EXPECT_EQ(t.linear, 0);
  EXPECT_EQ(t.angular, 0);
  EXPECT_TRUE(t.stop_avoided);
  // A choice other than the stop pair is not touched.
  const ActionChoice go = selectAction({0.1F, 0.9F, 0.3F}, q2, -1, 0.05, {}, 0, 1, true);
  EXPECT_EQ(go.linear, 1);
  EXPECT_EQ(go.angular, 1);
  EXPECT_FALSE(go.stop_avoided);
}

TEST(SelectAction, AReplacedChoiceKeepsThePreviousTurn) {
  const std::vector<float> q1 = {0.9F, 0.5F, 0.1F};
  const std::vector<float> q2 = {0.3F, 0.8F, 0.2F};
  // The previous turn was angular 2 (lower Q2 than angular 0): the robot keeps turning that way.
  const ActionChoice c = selectAction(q1, q2, 2, 0.0, {}, 0, 1, true);
  EXPECT_EQ(c.linear, 0);
  EXPECT_EQ(c.angular, 2);
  EXPECT_TRUE(c.stop_avoided);
  EXPECT_FALSE(c.kept_previous);
  EXPECT_TRUE(c.kept_turn);
  // That turn masked on the spot: the best allowed speed with it, (1, 2).
  const std::vector<std::uint8_t> side = {1, 1, 0, 1, 1, 1, 1, 1, 1};
  const ActionChoice m = selectAction(q1, q2, 2, 0.0, side, 0, 1, true);
  EXPECT_EQ(m.linear, 1);
  EXPECT_EQ(m.angular, 2);
  // Masked at every speed: the best other allowed pair, (1, 1).
  const std::vector<std::uint8_t> blocked = {1, 1, 0, 1, 1, 0, 1, 1, 0};
  const ActionChoice b = selectAction(q1, q2, 2, 0.0, blocked, 0, 1, true);
  EXPECT_EQ(b.linear, 1);
  EXPECT_EQ(b.angular, 1);
  EXPECT_FALSE(b.kept_turn);
  // A previous straight decision (the stop pair's angular) is no turn to keep.
  const ActionChoice s = selectAction(q1, q2, 1, 0.0, {}, 0, 1, true);
  EXPECT_EQ(s.linear, 1);
  EXPECT_EQ(s.angular, 1);
  // The swing on the spot: driving and the stop masked, the best sum turns right (0, 0) = 1.2
  // after a left turn (angular 2): it keeps turning left, (0, 2); without the rule it swings.
  const std::vector<float> g1 = {0.9F, 1.0F, 0.1F};
  const std::vector<std::uint8_t> spot = {1, 0, 1, 0, 0, 0, 0, 0, 0};
  const ActionChoice left = selectAction(g1, q2, 2, 0.0, spot, 0, 1, true);
  EXPECT_EQ(left.linear, 0);
  EXPECT_EQ(left.angular, 2);
  EXPECT_TRUE(left.masked);
  EXPECT_TRUE(left.kept_turn);
  const ActionChoice swing = selectAction(g1, q2, 2, 0.0, spot, 0, 1, false);
  EXPECT_EQ(swing.linear, 0);
  EXPECT_EQ(swing.angular, 0);
  EXPECT_FALSE(swing.kept_turn);
}

TEST(SelectAction, AForbiddenStopStaysWhenNothingElseIsAllowed) {
  const std::vector<float> q1 = {0.9F, 0.5F, 0.1F};
  const std::vector<float> q2 = {0.3F, 0.8F, 0.2F};
  std::vector<std::uint8_t> only_stop(9, 0);
  only_stop[1] = 1;
  const ActionChoice c = selectAction(q1, q2, 0, 0.05, only_stop, 0, 1, true);
  EXPECT_EQ(c.linear, 0);
  EXPECT_EQ(c.angular, 1);
  EXPECT_FALSE(c.masked);
  EXPECT_FALSE(c.all_masked);
  EXPECT_FALSE(c.stop_avoided);
  // Another choice masked, only the stop pair left: the stop pair, as everything masked.
  const ActionChoice d = selectAction({0.1F, 0.9F, 0.3F}, q2, -1, 0.05, only_stop, 0, 1, true);
  EXPECT_EQ(d.linear, 0);
  EXPECT_EQ(d.angular, 1);
  EXPECT_TRUE(d.masked);
  EXPECT_TRUE(d.all_masked);
  const ActionChoice e =
      selectAction(q1, q2, -1, 0.05, std::vector<std::uint8_t>(9, 0), 0, 1, true);
  EXPECT_EQ(e.linear, 0);
  EXPECT_EQ(e.angular, 1);
  EXPECT_TRUE(e.all_masked);
  EXPECT_THROW(selectAction(q1, q2, -1, 0.05, {1, 1}, 0, 1, true), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::policy
