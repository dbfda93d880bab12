#include "lidar_active_slam/learning/dqn_loss.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::learning {

namespace {

void checkShape(const BranchQ& q, const BranchQ& reference, const char* name) {
  if (q.batch != reference.batch || q.linear_actions != reference.linear_actions ||
      q.angular_actions != reference.angular_actions ||
      q.linear.size() != static_cast<std::size_t>(q.batch) * q.linear_actions ||
      q.angular.size() != static_cast<std::size_t>(q.batch) * q.angular_actions) {
    throw std::invalid_argument(std::string("dqn loss: ") + name + " has the wrong shape");
  }
}

template <typename T>
void checkSize(const std::vector<T>* v, int batch, const char* name) {
  if (v == nullptr || v->size() != static_cast<std::size_t>(batch)) {
    throw std::invalid_argument(std::string("dqn loss: ") + name +
                                " is missing or not one per sample");
  }
}

int argmax(const float* q, int n) { return static_cast<int>(std::max_element(q, q + n) - q); }

// DQfD's J_E for one branch: max_a [Q(a) + l(a_E, a)] - Q(a_E); returns it and the maximising a.
std::pair<double, int> marginTerm(const float* q, int n, int expert, double margin) {
  int best = 0;
  double best_value = -1e300;
  for (int a = 0; a < n; ++a) {
    const double v = q[a] + (a == expert ? 0.0 : margin);
    if (v > best_value) {
      best_value = v;
      best = a;
    }
  }
  return {best_value - q[expert], best};
}

}  // namespace

DqnLossResult doubleDqnLoss(const BranchQ& online, const BranchQ& online_next,
                            const BranchQ& target_next, const DqnTargetsInput& in,
                            const DqnLossWeights& w) {
  checkShape(online, online, "online Q");
  checkShape(online_next, online, "online Q(s')");
  checkShape(target_next, online, "target Q(s')");
  const int batch = online.batch;
  if (batch <= 0) throw std::invalid_argument("dqn loss: empty batch");
  checkSize(in.linear_action, batch, "linear_action");
  checkSize(in.angular_action, batch, "angular_action");
  checkSize(in.reward, batch, "reward");
  checkSize(in.discount, batch, "discount");
  checkSize(in.weight, batch, "weight");
  checkSize(in.demonstration, batch, "demonstration");
  if ((in.expert_linear == nullptr) != (in.expert_angular == nullptr)) {
    throw std::invalid_argument("dqn loss: expert actions of one branch only");
  }
  if (in.expert_linear != nullptr) {
    checkSize(in.expert_linear, batch, "expert_linear");
    checkSize(in.expert_angular, batch, "expert_angular");
  }
  const int n1 = online.linear_actions;
  const int n2 = online.angular_actions;

  DqnLossResult r;
  r.y1.resize(batch);
  r.y2.resize(batch);
  r.td.resize(batch);
  r.gradient.batch = batch;
  r.gradient.linear_actions = n1;
  r.gradient.angular_actions = n2;
  r.gradient.linear.assign(online.linear.size(), 0.0F);
  r.gradient.angular.assign(online.angular.size(), 0.0F);
  const double inv_batch = 1.0 / batch;
  for (int k = 0; k < batch; ++k) {
    const int a1 = (*in.linear_action)[k];
    const int a2 = (*in.angular_action)[k];
    if (a1 < 0 || a1 >= n1 || a2 < 0 || a2 >= n2) {
      throw std::invalid_argument("dqn loss: action index out of range in sample " +
                                  std::to_string(k));
    }
    const float* q1 = online.linear.data() + static_cast<std::size_t>(k) * n1;
    const float* q2 = online.angular.data() + static_cast<std::size_t>(k) * n2;
    // Eq. 9: the online network (with its noise) picks, the target network (its noise) rates.
    const std::size_t o1 = static_cast<std::size_t>(k) * n1;
    const std::size_t o2 = static_cast<std::size_t>(k) * n2;
    const int next1 = argmax(online_next.linear.data() + o1, n1);
    const int next2 = argmax(online_next.angular.data() + o2, n2);
    const double reward = (*in.reward)[k];
    const double discount = (*in.discount)[k];
    const double y1 = reward + discount * target_next.linear[o1 + next1];
    const double y2 = reward + discount * target_next.angular[o2 + next2];
    const double d1 = y1 - q1[a1];
    const double d2 = y2 - q2[a2];
    const double agree = static_cast<double>(q1[a1]) - q2[a2];
    const double wk = (*in.weight)[k];
    r.loss += inv_batch * wk * (w.alpha1 * d1 * d1 + w.alpha2 * d2 * d2 + w.alpha3 * agree * agree);
    r.gradient.linear[o1 + a1] +=
        static_cast<float>(inv_batch * wk * (-2.0 * w.alpha1 * d1 + 2.0 * w.alpha3 * agree));
    r.gradient.angular[o2 + a2] +=
        static_cast<float>(inv_batch * wk * (-2.0 * w.alpha2 * d2 - 2.0 * w.alpha3 * agree));
    if ((*in.demonstration)[k] != 0 && w.margin_weight > 0.0) {
      const int e1 = in.expert_linear != nullptr ? (*in.expert_linear)[k] : a1;
      const int e2 = in.expert_angular != nullptr ? (*in.expert_angular)[k] : a2;
      if (e1 < 0 || e1 >= n1 || e2 < 0 || e2 >= n2) {
        throw std::invalid_argument("dqn loss: expert action index out of range in sample " +
                                    std::to_string(k));
      }
      const auto [m1, best1] = marginTerm(q1, n1, e1, w.margin);
      const auto [m2, best2] = marginTerm(q2, n2, e2, w.margin);
      const double scale = inv_batch * wk * w.margin_weight;
      r.margin_loss += scale * (m1 + m2);
      r.gradient.linear[o1 + best1] += static_cast<float>(scale);
      r.gradient.linear[o1 + e1] -= static_cast<float>(scale);
      r.gradient.angular[o2 + best2] += static_cast<float>(scale);
      r.gradient.angular[o2 + e2] -= static_cast<float>(scale);
    }
    r.y1[k] = static_cast<float>(y1);
    r.y2[k] = static_cast<float>(y2);
    r.td[k] = static_cast<float>(0.5 * (std::fabs(d1) + std::fabs(d2)));
  }
  r.loss += r.margin_loss;
  return r;
}

double rndLoss(const std::vector<float>& prediction, const std::vector<float>& target, int batch,
               std::vector<float>* gradient, std::vector<float>* per_sample) {
  if (batch <= 0 || prediction.size() != target.size() ||
      prediction.size() % static_cast<std::size_t>(batch) != 0 || prediction.empty()) {
    throw std::invalid_argument("rnd loss: prediction and target differ in size or batch");
  }
  const std::size_t features = prediction.size() / batch;
  gradient->assign(prediction.size(), 0.0F);
  per_sample->assign(batch, 0.0F);
  double loss = 0.0;
  const double nf = static_cast<double>(features);
  const double scale = 1.0 / (static_cast<double>(batch) * nf);
  for (int k = 0; k < batch; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < features; ++j) {
      const std::size_t i = k * features + j;
      const double e = static_cast<double>(prediction[i]) - target[i];
      sum += e * e;
      (*gradient)[i] = static_cast<float>(2.0 * e * scale);
    }
    (*per_sample)[k] = static_cast<float>(sum / nf);
    loss += sum * scale;
  }
  return loss;
}

}  // namespace lidar_active_slam::learning
