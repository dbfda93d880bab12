#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/nn/layers.hpp"
#include "lidar_active_slam/nn/tensor.hpp"

namespace lidar_active_slam::nn {

/// Adam (Kingma and Ba) with the paper's learning rate (Table I) and the usual moments.
struct AdamConfig {
  double learning_rate = 1e-4;  ///< Table I
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  /// > 0: before each step the gradients of all groups together are scaled down to this global
  /// L2 norm when they exceed it; 0: no clipping.
  double max_gradient_norm = 0.0;

  /// Empty, or a sentence naming the bad field and its value.
  std::string validate() const;
};

/// A set of parameters that share a learning rate (e.g. the online network, the RND predictor).
struct ParameterGroup {
  std::string name;
  std::vector<Parameter> parameters;
  double learning_rate = 0.0;  ///< 0: the config's
};

/// Adam over parameter groups; it owns the first and second moments and the step count, which a
/// checkpoint stores, so that a resumed run continues bit for bit.
class Adam {
 public:
  /// Throws std::invalid_argument with the config's validation message.
  explicit Adam(const AdamConfig& config = AdamConfig{});

  /// Adds a group (its moments zero); throws std::invalid_argument when a parameter has no
  /// gradient tensor or one of another shape, or when the name is taken.
  void addGroup(ParameterGroup group);
  /// Clears every gradient of every group.
  void zeroGradients();
  /// The global L2 norm of all gradients (double accumulation).
  double gradientNorm() const;
  /// One update of every parameter from its gradient (eq.: m = b1 m + (1 - b1) g,
  /// v = b2 v + (1 - b2) g^2, p -= lr * m_hat / (sqrt(v_hat) + eps)), after clipping when
  /// configured. Returns the gradient norm before clipping. Non-finite gradients are refused
  /// (std::runtime_error, nothing updated).
  double step();

  std::int64_t stepCount() const { return step_; }
  void setStepCount(std::int64_t step) { step_ = step; }
  const AdamConfig& config() const { return config_; }
  const std::vector<ParameterGroup>& groups() const { return groups_; }

  /// The moments, by "<group>.<parameter>.m" / ".v", for checkpoints.
  struct Moment {
    std::string name;
    Tensor* value;
  };
  std::vector<Moment> moments();

 private:
  AdamConfig config_;
  std::vector<ParameterGroup> groups_;
  std::vector<std::vector<Tensor>> first_;   // [group][parameter]
  std::vector<std::vector<Tensor>> second_;  // [group][parameter]
  std::int64_t step_ = 0;
};

}  // namespace lidar_active_slam::nn
