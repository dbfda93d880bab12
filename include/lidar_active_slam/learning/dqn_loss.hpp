#pragma once

#include <vector>

namespace lidar_active_slam::learning {

/// The weights of the loss of eq. 10 and the DQfD large-margin term.
struct DqnLossWeights {
  double alpha1 = 0.4;         ///< linear branch TD term (paper: 0.4)
  double alpha2 = 0.4;         ///< angular branch TD term (paper: 0.4)
  double alpha3 = 0.2;         ///< branch agreement (Q1 - Q2)^2 (paper: 0.2)
  double margin = 0.8;         ///< l(a_E, a) for a != a_E (DQfD)
  double margin_weight = 1.0;  ///< lambda of the margin term, on demonstration samples only
};

/// Q values of a batch for the two branches, row-major [batch, actions].
struct BranchQ {
  int batch = 0;
  int linear_actions = 0;
  int angular_actions = 0;
  std::vector<float> linear;
  std::vector<float> angular;
};

/// What the loss needs of each sample besides the networks' outputs.
struct DqnTargetsInput {
  const std::vector<int>* linear_action = nullptr;
  const std::vector<int>* angular_action = nullptr;
  const std::vector<float>* reward = nullptr;                 ///< n-step return
  const std::vector<float>* discount = nullptr;               ///< gamma^n, 0 at a terminal
  const std::vector<float>* weight = nullptr;                 ///< importance weight
  const std::vector<unsigned char>* demonstration = nullptr;  ///< margin term applies
  /// The teacher's action a_E of the margin term where it applies; null: the taken action.
  const std::vector<int>* expert_linear = nullptr;
  const std::vector<int>* expert_angular = nullptr;
};

/// The loss of one batch and its gradient with respect to the online Q values at s_t.
struct DqnLossResult {
  double loss = 0.0;          ///< mean over the batch, importance-weighted
  double margin_loss = 0.0;   ///< its DQfD part (mean over the batch)
  std::vector<float> y1, y2;  ///< eq. 9 targets
  std::vector<float> td;      ///< |delta| for the priorities: (|y1 - Q1| + |y2 - Q2|) / 2
  BranchQ gradient;           ///< dloss / dQ(s_t), zero but at the taken (and margin) actions
};

/// Eq. 9 and 10 for a batch: y_i = R + discount * Q_i(s', argmax_a Q_i(s', a; online, eps);
/// target, eps-), loss = mean_k w_k [a1 (y1 - Q1)^2 + a2 (y2 - Q2)^2 + a3 (Q1 - Q2)^2] plus, for
/// demonstrations, w_k lambda sum_branches [max_a (Q(a) + l(a_E, a)) - Q(a_E)], a_E the expert
/// action (the taken one when the input has none). The targets are
/// constants (no gradient flows into s'). Throws std::invalid_argument on mismatched sizes.
DqnLossResult doubleDqnLoss(const BranchQ& online, const BranchQ& online_next,
                            const BranchQ& target_next, const DqnTargetsInput& input,
                            const DqnLossWeights& weights);

/// Loss of eq. 6 averaged over a batch, mean_k mean_j (p_kj - t_kj)^2, and its gradient in
/// `gradient` (same layout as prediction); per-sample errors (the intrinsic bonuses) in
/// `per_sample`.
double rndLoss(const std::vector<float>& prediction, const std::vector<float>& target, int batch,
               std::vector<float>* gradient, std::vector<float>* per_sample);

}  // namespace lidar_active_slam::learning
