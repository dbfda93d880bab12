#include "lidar_active_slam/learning/dqn_loss.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace lidar_active_slam::learning {
namespace {

BranchQ randomQ(int batch, int n1, int n2, std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.0F, 1.0F);
  BranchQ q{batch, n1, n2, std::vector<float>(batch * n1), std::vector<float>(batch * n2)};
  for (float& x : q.linear) x = n(rng);
  for (float& x : q.angular) x = n(rng);
  return q;
}

struct Inputs {
  std::vector<int> a1, a2;
  std::vector<float> reward, discount, weight;
  std::vector<unsigned char> demo;
  std::vector<int> e1, e2;  // the teacher's advice; empty: the margin is on the taken action
  DqnTargetsInput view() const {
    DqnTargetsInput v{&a1, &a2, &reward, &discount, &weight, &demo};
    if (!e1.empty()) {
      v.expert_linear = &e1;
      v.expert_angular = &e2;
    }
    return v;
  }
};

Inputs randomInputs(int batch, int n1, int n2, std::mt19937_64& rng) {
  Inputs in;
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  for (int k = 0; k < batch; ++k) {
    in.a1.push_back(static_cast<int>(rng() % n1));
    in.a2.push_back(static_cast<int>(rng() % n2));
    in.reward.push_back(4.0F * u(rng) - 2.0F);
    in.discount.push_back(k % 3 == 0 ? 0.0F : 0.97F);
    in.weight.push_back(0.2F + 0.8F * u(rng));
    in.demo.push_back(k % 2 == 0 ? 1 : 0);
  }
  return in;
}

// Central differences of the loss against the analytic gradient, for every online Q value.
void expectGradientMatchesFiniteDifferences(BranchQ online, const BranchQ& online_next,
                                            const BranchQ& target_next, const Inputs& in,
                                            const DqnLossWeights& w, const DqnLossResult& r) {
  const double h = 1e-3;
  for (int part = 0; part < 2; ++part) {
    std::vector<float>& values = part == 0 ? online.linear : online.angular;
    const std::vector<float>& grad = part == 0 ? r.gradient.linear : r.gradient.angular;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const float keep = values[i];
      values[i] = keep + static_cast<float>(h);
      const double plus = doubleDqnLoss(online, online_next, target_next, in.view(), w).loss;
      values[i] = keep - static_cast<float>(h);
      const double minus = doubleDqnLoss(online, online_next, target_next, in.view(), w).loss;
      values[i] = keep;
      EXPECT_NEAR(grad[i], (plus - minus) / (2 * h), 2e-3) << "part " << part << " index " << i;
    }
  }
}

TEST(DoubleDqnLoss, GradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  const int batch = 6, n1 = 9, n2 = 9;
  BranchQ online = randomQ(batch, n1, n2, rng);
  const BranchQ online_next = randomQ(batch, n1, n2, rng);
  const BranchQ target_next = randomQ(batch, n1, n2, rng);
  const Inputs in = randomInputs(batch, n1, n2, rng);
  DqnLossWeights w;
  w.margin = 0.3;  // below most gaps, so the margin's max has no near ties
  const DqnLossResult r = doubleDqnLoss(online, online_next, target_next, in.view(), w);
  expectGradientMatchesFiniteDifferences(online, online_next, target_next, in, w, r);
  EXPECT_GT(r.margin_loss, 0.0);
}

TEST(DoubleDqnLoss, TargetsAreDoubleDqnPerBranch) {
  // One sample, three actions: the online net picks action 2 at s', the target net rates it.
  BranchQ online{1, 3, 3, {1.0F, 2.0F, 3.0F}, {0.5F, 0.0F, -0.5F}};
  BranchQ online_next{1, 3, 3, {0.0F, 1.0F, 5.0F}, {9.0F, 0.0F, 0.0F}};
  BranchQ target_next{1, 3, 3, {10.0F, 20.0F, 30.0F}, {-1.0F, -2.0F, -3.0F}};
  Inputs in;
  in.a1 = {1};
  in.a2 = {0};
  in.reward = {1.0F};
  in.discount = {0.5F};
  in.weight = {1.0F};
  in.demo = {0};
  const DqnLossResult r = doubleDqnLoss(online, online_next, target_next, in.view(), {});
  EXPECT_FLOAT_EQ(r.y1[0], 1.0F + 0.5F * 30.0F);  // not the target's own max? it is 30 here too
  EXPECT_FLOAT_EQ(r.y2[0], 1.0F + 0.5F * -1.0F);  // online picks 0, target says -1 (its max)
  // Now the online net prefers action 0 for the linear branch: the target's 10, not its max 30.
  online_next.linear = {7.0F, 1.0F, 5.0F};
  const DqnLossResult r2 = doubleDqnLoss(online, online_next, target_next, in.view(), {});
  EXPECT_FLOAT_EQ(r2.y1[0], 1.0F + 0.5F * 10.0F);
  const double d1 = 6.0 - 2.0, d2 = 0.5 - 0.5, agree = 2.0 - 0.5;
  EXPECT_NEAR(r2.loss, 0.4 * d1 * d1 + 0.4 * d2 * d2 + 0.2 * agree * agree, 1e-5);
  EXPECT_NEAR(r2.td[0], 0.5 * (4.0 + 0.0), 1e-6);
  // A terminal sample ignores s'.
  in.discount = {0.0F};
  EXPECT_FLOAT_EQ(doubleDqnLoss(online, online_next, target_next, in.view(), {}).y1[0], 1.0F);
}

TEST(DoubleDqnLoss, MarginVanishesWhenTheExpertActionLeadsByTheMargin) {
  BranchQ online{1, 3, 3, {5.0F, 1.0F, 0.0F}, {0.0F, 3.0F, 0.0F}};
  const BranchQ next{1, 3, 3, {0.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 0.0F}};
  Inputs in;
  in.a1 = {0};
  in.a2 = {1};
  in.reward = {0.0F};
  in.discount = {0.0F};
  in.weight = {1.0F};
  in.demo = {1};
  DqnLossWeights w;
  EXPECT_NEAR(doubleDqnLoss(online, next, next, in.view(), w).margin_loss, 0.0, 1e-9);
  online.linear = {1.0F, 0.5F, 0.0F};  // leads by 0.5 < 0.8: 0.3 left
  EXPECT_NEAR(doubleDqnLoss(online, next, next, in.view(), w).margin_loss, 0.3, 1e-6);
}

TEST(DoubleDqnLoss, AdviceGradientMatchesFiniteDifferences) {
  // Teacher advice (DAgger): the margin term is on the expert action, not the taken one.
  std::mt19937_64 rng(23);
  const int batch = 6, n1 = 9, n2 = 9;
  BranchQ online = randomQ(batch, n1, n2, rng);
  const BranchQ online_next = randomQ(batch, n1, n2, rng);
  const BranchQ target_next = randomQ(batch, n1, n2, rng);
  Inputs in = randomInputs(batch, n1, n2, rng);
  for (int k = 0; k < batch; ++k) {
    in.e1.push_back((in.a1[k] + 1 + k % 3) % n1);  // never the taken action
    in.e2.push_back((in.a2[k] + 2) % n2);
  }
  DqnLossWeights w;
  w.margin = 0.3;
  const DqnLossResult r = doubleDqnLoss(online, online_next, target_next, in.view(), w);
  expectGradientMatchesFiniteDifferences(online, online_next, target_next, in, w, r);
  // On a labelled sample whose expert action does not lead, the loss pushes the expert action up.
  for (int k = 0; k < batch; ++k) {
    if (in.demo[k] == 0) continue;
    const float* q1 = online.linear.data() + k * n1;
    const float lead = q1[in.e1[k]] - *std::max_element(q1, q1 + n1);
    if (lead < 0.0F) {
      EXPECT_LT(r.gradient.linear[k * n1 + in.e1[k]], 0.0F) << "sample " << k;
    }
  }
}

TEST(DoubleDqnLoss, MarginOnAdviceVanishesWhenTheAdvisedActionLeads) {
  const BranchQ online{1, 3, 3, {5.0F, 1.0F, 0.0F}, {0.0F, 3.0F, 0.0F}};
  const BranchQ next{1, 3, 3, {0.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 0.0F}};
  Inputs in;
  in.a1 = {2};  // taken: the worst of each branch
  in.a2 = {2};
  in.reward = {0.0F};
  in.discount = {0.0F};
  in.weight = {1.0F};
  in.demo = {1};
  in.e1 = {0};  // advised: the best of each branch, by more than the margin
  in.e2 = {1};
  EXPECT_NEAR(doubleDqnLoss(online, next, next, in.view(), {}).margin_loss, 0.0, 1e-9);
  in.e1 = {1};  // 4 below the best: 4 + 0.8 (averaged over the batch of 1)
  EXPECT_NEAR(doubleDqnLoss(online, next, next, in.view(), {}).margin_loss, 4.8, 1e-6);
  in.e1 = {3};
  EXPECT_THROW(doubleDqnLoss(online, next, next, in.view(), {}), std::invalid_argument);
  in.e1 = {0, 0};
  EXPECT_THROW(doubleDqnLoss(online, next, next, in.view(), {}), std::invalid_argument);
}

TEST(DoubleDqnLoss, RejectsMismatchedInputs) {
  std::mt19937_64 rng(1);
  const BranchQ q = randomQ(2, 3, 3, rng);
  Inputs in = randomInputs(2, 3, 3, rng);
  const BranchQ small = randomQ(1, 3, 3, rng);
  EXPECT_THROW(doubleDqnLoss(q, small, q, in.view(), {}), std::invalid_argument);
  in.a1[0] = 3;
  EXPECT_THROW(doubleDqnLoss(q, q, q, in.view(), {}), std::invalid_argument);
  in = randomInputs(2, 3, 3, rng);
  in.reward.pop_back();
  EXPECT_THROW(doubleDqnLoss(q, q, q, in.view(), {}), std::invalid_argument);
}

TEST(RndLoss, GradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(2);
  std::normal_distribution<float> n(0.0F, 1.0F);
  std::vector<float> p(12), t(12);
  for (float& x : p) x = n(rng);
  for (float& x : t) x = n(rng);
  std::vector<float> g, per, g2, per2;
  const double loss = rndLoss(p, t, 3, &g, &per);
  double sum = 0.0;
  for (float e : per) sum += e;
  EXPECT_NEAR(loss, sum / 3.0, 1e-6);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float keep = p[i];
    p[i] = keep + 1e-3F;
    const double plus = rndLoss(p, t, 3, &g2, &per2);
    p[i] = keep - 1e-3F;
    const double minus = rndLoss(p, t, 3, &g2, &per2);
    p[i] = keep;
    EXPECT_NEAR(g[i], (plus - minus) / 2e-3, 1e-3);
  }
  EXPECT_THROW(rndLoss(p, std::vector<float>(11), 3, &g, &per), std::invalid_argument);
  EXPECT_THROW(rndLoss(p, t, 5, &g, &per), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_active_slam::learning
