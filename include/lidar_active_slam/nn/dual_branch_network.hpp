#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "lidar_active_slam/nn/layers.hpp"
#include "lidar_active_slam/nn/model_card.hpp"
#include "lidar_active_slam/nn/tensor.hpp"

namespace lidar_active_slam::nn {

/// Q values of the two action branches (eq. 3).
struct QValues {
  std::vector<float> linear;   ///< Q1, one per linear-velocity action
  std::vector<float> angular;  ///< Q2, one per angular-velocity action
};

/// Eq. 3: q[i] = value + advantage[i] - mean(advantage), for one action branch.
void duelingAggregate(float value, const float* advantage, int n, float* q);

/// The dual-branch dueling double DQN of the paper (Fig. 2): a depth-image branch and a local-map
/// branch, concatenated, feed a value stream and two advantage streams of NoisyLinear layers.
/// Built from a model card; throws std::invalid_argument when the card's layers do not chain.
class DualBranchQNetwork {
 public:
  explicit DualBranchQNetwork(const ModelCard& card);

  /// Seeded NoisyNet initialisation (eq. 4-5): mu ~ U[-1/sqrt(p), 1/sqrt(p)], sigma = sigma0 /
  /// sqrt(p) for NoisyLinear (p = inputs); U[-1/sqrt(fan_in), 1/sqrt(fan_in)] for conv and linear.
  void initialise(std::uint64_t seed);

  /// Loads a safetensors file; throws WeightFileError when it does not match the card exactly.
  void loadWeights(const std::string& path);
  void saveWeights(const std::string& path) const;

  /// depth: the card's depth input shape, map: its map input shape, both normalised.
  const QValues& forward(const Tensor& depth, const Tensor& map);

  /// Noisy acting: NoisyLinear layers use their current noise (resampleNoise draws new noise).
  void setNoisy(bool noisy);
  void resampleNoise(std::mt19937_64& rng);
  /// Storage of every fully connected layer's (mean) weights for the forward pass: batch-1
  /// inference reads each weight once, so int8 cuts the time of these bandwidth-bound layers
  /// (the 50176 -> 1024 one above all). The fp32 weights stay the master copy; call again after
  /// changing weights by hand (initialise and loadWeights do it themselves).
  void setLinearPrecision(WeightPrecision precision);
  WeightPrecision linearPrecision() const { return linear_precision_; }

  /// Every learnable tensor with its weights-file name, in a fixed order.
  std::vector<std::pair<std::string, Tensor*>> namedParameters();
  std::vector<std::pair<std::string, const Tensor*>> namedParameters() const;
  std::size_t parameterCount() const;
  /// The shapes the card implies, by weights-file name.
  std::vector<std::pair<std::string, std::vector<int>>> expectedShapes() const;

  const ModelCard& card() const { return card_; }
  Sequential& depthBranch() { return depth_; }
  Sequential& mapBranch() { return map_; }
  Sequential& valueStream() { return value_; }
  Sequential& linearAdvantageStream() { return linear_advantage_; }
  Sequential& angularAdvantageStream() { return angular_advantage_; }
  /// The concatenated branch features of the last forward pass.
  const Tensor& features() const { return features_; }

 private:
  std::vector<std::pair<std::string, Sequential*>> parts();
  std::vector<std::pair<std::string, const Sequential*>> parts() const;

  ModelCard card_;
  Sequential depth_;
  Sequential map_;
  Sequential value_;
  Sequential linear_advantage_;
  Sequential angular_advantage_;
  Tensor features_;
  QValues q_;
  WeightPrecision linear_precision_ = WeightPrecision::kFloat32;
};

}  // namespace lidar_active_slam::nn
