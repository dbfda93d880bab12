#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_active_slam/nn/layers.hpp"
#include "lidar_active_slam/nn/model_card.hpp"
#include "lidar_active_slam/nn/tensor.hpp"
#include "lidar_active_slam/nn/worker_pool.hpp"

namespace lidar_active_slam::nn {

/// The feature net of random network distillation (paper eq. 6): a CNN + linear stack on the depth
/// stack, built from a model card of architecture `rnd_feature_net` (models/rnd.yaml; the same
/// card format and weights loader as the Q network). RND uses two: a fixed, randomly initialised
/// target f and a trained predictor f^; the intrinsic reward is ||f^(s) - f(s)||^2.
class FeatureNetwork {
 public:
  /// Throws std::invalid_argument when the card is not an rnd_feature_net or does not chain.
  explicit FeatureNetwork(const ModelCard& card);
  FeatureNetwork(const FeatureNetwork& other) = default;
  FeatureNetwork& operator=(const FeatureNetwork& other) = default;
  FeatureNetwork(FeatureNetwork&&) noexcept = default;
  FeatureNetwork& operator=(FeatureNetwork&&) noexcept = default;

  /// Seeded U[-1/sqrt(fan_in), 1/sqrt(fan_in)] for every layer (target and predictor differ by
  /// seed).
  void initialise(std::uint64_t seed);
  /// Throws WeightFileError when the file does not match the card exactly.
  void loadWeights(const std::string& path);
  void saveWeights(const std::string& path) const;
  /// Copies every learnable tensor of `other` (same shapes, else std::invalid_argument).
  void copyWeightsFrom(const FeatureNetwork& other);

  /// One depth stack (the card's input shape) -> featureCount() values.
  const Tensor& forward(const Tensor& depth);
  /// (N, C, H, W) -> (N, featureCount()); the input must stay alive until backward().
  const Tensor& forwardBatch(const Tensor& depth);
  /// Backward of the last forwardBatch from dL/dfeatures (N, featureCount()).
  void backward(const Tensor& grad_features);
  void zeroGradients();

  std::vector<Parameter> parameters();
  std::size_t parameterCount();
  int featureCount() const { return features_; }
  void setWorkers(WorkerPool* pool) { stack_.setWorkers(pool); }
  const ModelCard& card() const { return card_; }
  Sequential& stack() { return stack_; }

 private:
  ModelCard card_;
  Sequential stack_;
  int features_ = 0;
};

}  // namespace lidar_active_slam::nn
