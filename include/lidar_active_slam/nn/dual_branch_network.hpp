#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "lidar_active_slam/nn/layers.hpp"
#include "lidar_active_slam/nn/model_card.hpp"
#include "lidar_active_slam/nn/tensor.hpp"
#include "lidar_active_slam/nn/worker_pool.hpp"

namespace lidar_active_slam::nn {

/// Q values of the two action branches (eq. 3).
struct QValues {
  std::vector<float> linear;   ///< Q1, one per linear-velocity action
  std::vector<float> angular;  ///< Q2, one per angular-velocity action
};

/// The Q values of a batch: row n of each is sample n's (eq. 3).
struct BatchQValues {
  int batch = 0;
  Tensor linear;   ///< Q1, (N, linear actions)
  Tensor angular;  ///< Q2, (N, angular actions)
};

/// One layer stack from a card's layer list; `shape` enters as the stack's input shape and leaves
/// as its output shape. Throws std::invalid_argument naming `name`[i] when a layer does not fit.
Sequential buildLayerStack(const std::string& name, const std::vector<LayerSpec>& specs,
                           std::vector<int>* shape);

/// Eq. 3: q[i] = value + advantage[i] - mean(advantage), for one action branch.
void duelingAggregate(float value, const float* advantage, int n, float* q);
/// The backward of eq. 3 for one sample: dvalue += sum dq, dadvantage[i] = dq[i] - mean(dq).
void duelingBackward(const float* grad_q, int n, float* grad_value, float* grad_advantage);

/// The dual-branch dueling double DQN of the paper (Fig. 2): a depth-image branch and a local-map
/// branch, concatenated, feed a value stream and two advantage streams of NoisyLinear layers.
/// Built from a model card; throws std::invalid_argument when the card's layers do not chain.
class DualBranchQNetwork {
 public:
  explicit DualBranchQNetwork(const ModelCard& card);
  /// Deep copies: the clone of the target network of double DQN (weights, noise, precision,
  /// noisy flag; gradients are copied too, workspaces are not).
  DualBranchQNetwork(const DualBranchQNetwork& other);
  DualBranchQNetwork& operator=(const DualBranchQNetwork& other);
  DualBranchQNetwork(DualBranchQNetwork&&) noexcept = default;
  DualBranchQNetwork& operator=(DualBranchQNetwork&&) noexcept = default;

  /// Copies every learnable tensor of `other` (same card architecture; throws
  /// std::invalid_argument naming the first tensor whose shape differs): the target network's
  /// sync. The noise stays this network's own.
  void copyWeightsFrom(const DualBranchQNetwork& other);

  /// Seeded NoisyNet initialisation (eq. 4-5): mu ~ U[-1/sqrt(p), 1/sqrt(p)], sigma = sigma0 /
  /// sqrt(p) for NoisyLinear (p = inputs); U[-1/sqrt(fan_in), 1/sqrt(fan_in)] for conv and linear.
  void initialise(std::uint64_t seed);

  /// Loads a safetensors file; throws WeightFileError when it does not match the card exactly.
  void loadWeights(const std::string& path);
  void saveWeights(const std::string& path) const;

  /// depth: the card's depth input shape, map: its map input shape, both normalised.
  const QValues& forward(const Tensor& depth, const Tensor& map);

  /// A batch: depth (N, C, H, W) and map (N, C, H, W) of the card's input shapes; results stay
  /// valid until the next forward. Keeps what backward() needs; the inputs must stay alive and
  /// unchanged until then. Equals N single forwards (fp32; the int8 storage is for forward()).
  const BatchQValues& forwardBatch(const Tensor& depth, const Tensor& map);
  /// Backward of the last forwardBatch: dL/dQ1 and dL/dQ2, each (N, actions); adds dL/dparameter
  /// into every parameter's gradient (zeroGradients() clears them). The input gradients are not
  /// computed (the first convolutions skip them).
  void backward(const Tensor& grad_linear_q, const Tensor& grad_angular_q);
  void zeroGradients();
  /// Every learnable tensor with its gradient, named as in the weights file, in a fixed order
  /// (what Adam and checkpoints take).
  std::vector<Parameter> parameters();
  /// The big products of every layer run on `pool` (null: this thread only, the default).
  void setWorkers(WorkerPool* pool);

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
  // batch workspaces
  BatchQValues batch_q_;
  Tensor batch_features_;
  Tensor grad_value_;
  Tensor grad_linear_advantage_;
  Tensor grad_angular_advantage_;
  Tensor grad_features_;
  Tensor grad_depth_features_;
  Tensor grad_map_features_;
  WeightPrecision linear_precision_ = WeightPrecision::kFloat32;
};

}  // namespace lidar_active_slam::nn
