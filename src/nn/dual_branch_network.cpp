#include "lidar_active_slam/nn/dual_branch_network.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include "lidar_active_slam/nn/safetensors.hpp"

namespace lidar_active_slam::nn {

// Builds one layer stack from the card; `shape` enters as the stack's input and leaves as its
// output, so a layer whose input does not fit throws with the stack's name.
Sequential buildLayerStack(const std::string& name, const std::vector<LayerSpec>& specs,
                           std::vector<int>* shape) {
  Sequential stack;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const LayerSpec& s = specs[i];
    const std::string where = name + "[" + std::to_string(i) + "] (" + s.type + ")";
    try {
      std::unique_ptr<Layer> layer;
      if (s.type == "relu") {
        layer = std::make_unique<Relu>();
      } else if (s.type == "conv2d") {
        if (shape->size() != 3) {
          throw std::invalid_argument("wants a (C, H, W) input, gets " + shapeToString(*shape));
        }
        ConvGeometry g;
        g.in_channels = (*shape)[0];
        g.in_height = (*shape)[1];
        g.in_width = (*shape)[2];
        g.out_channels = s.out;
        g.kernel_h = s.kernel_h;
        g.kernel_w = s.kernel_w;
        g.stride_h = s.stride_h;
        g.stride_w = s.stride_w;
        g.pad_h = s.pad_h;
        g.pad_w = s.pad_w;
        layer = std::make_unique<Conv2d>(g);
      } else if (s.type == "linear") {
        layer = std::make_unique<Linear>(static_cast<int>(shapeSize(*shape)), s.out);
      } else if (s.type == "noisy_linear") {
        layer = std::make_unique<NoisyLinear>(static_cast<int>(shapeSize(*shape)), s.out);
      } else {
        throw std::invalid_argument("unknown layer type");
      }
      *shape = layer->outputShape(*shape);
      stack.add(std::move(layer));
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(where + ": " + error.what());
    }
  }
  return stack;
}

namespace {

Sequential buildStack(const std::string& name, const std::vector<LayerSpec>& specs,
                      std::vector<int>* shape) {
  return buildLayerStack(name, specs, shape);
}

void uniformFill(Tensor* t, float bound, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-bound, bound);
  for (std::size_t i = 0; i < t->size(); ++i) (*t)[i] = u(rng);
}

}  // namespace

void duelingAggregate(float value, const float* advantage, int n, float* q) {
  float mean = 0.0F;
  for (int i = 0; i < n; ++i) mean += advantage[i];
  mean /= static_cast<float>(n);
  for (int i = 0; i < n; ++i) q[i] = value + advantage[i] - mean;
}

void duelingBackward(const float* grad_q, int n, float* grad_value, float* grad_advantage) {
  float sum = 0.0F;
  for (int i = 0; i < n; ++i) sum += grad_q[i];
  *grad_value += sum;
  const float mean = sum / static_cast<float>(n);
  for (int i = 0; i < n; ++i) grad_advantage[i] = grad_q[i] - mean;
}

DualBranchQNetwork::DualBranchQNetwork(const DualBranchQNetwork& other) = default;
DualBranchQNetwork& DualBranchQNetwork::operator=(const DualBranchQNetwork& other) = default;

DualBranchQNetwork::DualBranchQNetwork(const ModelCard& card) : card_(card) {
  const std::string why = card.validate();
  if (!why.empty()) throw std::invalid_argument("model card '" + card.name + "': " + why);
  const auto fail = [&card](const std::string& what) {
    return std::invalid_argument("model card '" + card.name + "': " + what);
  };
  try {
    std::vector<int> depth_shape = {card.depth_input.channels, card.depth_input.height,
                                    card.depth_input.width};
    depth_ = buildStack("branches.depth", card.depth_branch, &depth_shape);
    std::vector<int> map_shape = {card.map_input.channels, card.map_input.height,
                                  card.map_input.width};
    map_ = buildStack("branches.map", card.map_branch, &map_shape);
    if (depth_shape.size() != 1 || map_shape.size() != 1) {
      throw std::invalid_argument("each branch must end in a linear layer (flat features)");
    }
    const std::vector<int> joint = {depth_shape[0] + map_shape[0]};
    const auto stream = [&joint](const std::string& name, const std::vector<LayerSpec>& specs,
                                 int outputs) {
      std::vector<int> shape = joint;
      Sequential s = buildStack(name, specs, &shape);
      if (shape != std::vector<int>{outputs}) {
        throw std::invalid_argument(name + " ends in " + shapeToString(shape) + " but must give " +
                                    std::to_string(outputs) + " values");
      }
      return s;
    };
    value_ = stream("streams.value", card.value_stream, 1);
    linear_advantage_ = stream("streams.linear_advantage", card.linear_advantage_stream,
                               static_cast<int>(card.linear_actions.size()));
    angular_advantage_ = stream("streams.angular_advantage", card.angular_advantage_stream,
                                static_cast<int>(card.angular_actions.size()));
  } catch (const std::invalid_argument& error) {
    throw fail(error.what());
  }
  q_.linear.resize(card.linear_actions.size());
  q_.angular.resize(card.angular_actions.size());
}

std::vector<std::pair<std::string, Sequential*>> DualBranchQNetwork::parts() {
  return {{"depth", &depth_},
          {"map", &map_},
          {"value", &value_},
          {"linear_advantage", &linear_advantage_},
          {"angular_advantage", &angular_advantage_}};
}

std::vector<std::pair<std::string, const Sequential*>> DualBranchQNetwork::parts() const {
  return {{"depth", &depth_},
          {"map", &map_},
          {"value", &value_},
          {"linear_advantage", &linear_advantage_},
          {"angular_advantage", &angular_advantage_}};
}

std::vector<std::pair<std::string, Tensor*>> DualBranchQNetwork::namedParameters() {
  std::vector<std::pair<std::string, Tensor*>> out;
  for (auto& [prefix, stack] : parts()) {
    for (std::size_t i = 0; i < stack->layers().size(); ++i) {
      for (const Parameter& p : stack->layers()[i]->parameters()) {
        out.emplace_back(prefix + "." + std::to_string(i) + "." + p.name, p.value);
      }
    }
  }
  return out;
}

std::vector<std::pair<std::string, const Tensor*>> DualBranchQNetwork::namedParameters() const {
  std::vector<std::pair<std::string, const Tensor*>> out;
  for (auto& [name, tensor] : const_cast<DualBranchQNetwork*>(this)->namedParameters()) {
    out.emplace_back(name, tensor);
  }
  return out;
}

std::size_t DualBranchQNetwork::parameterCount() const {
  std::size_t n = 0;
  for (const auto& [name, tensor] : namedParameters()) n += tensor->size();
  return n;
}

std::vector<std::pair<std::string, std::vector<int>>> DualBranchQNetwork::expectedShapes() const {
  std::vector<std::pair<std::string, std::vector<int>>> out;
  for (const auto& [name, tensor] : namedParameters()) out.emplace_back(name, tensor->shape());
  return out;
}

void DualBranchQNetwork::initialise(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (auto& [prefix, stack] : parts()) {
    for (auto& layer : stack->layers()) {
      if (auto* conv = dynamic_cast<Conv2d*>(layer.get())) {
        const float bound = 1.0F / std::sqrt(static_cast<float>(conv->geometry().patchSize()));
        uniformFill(&conv->weight, bound, rng);
        uniformFill(&conv->bias, bound, rng);
      } else if (auto* linear = dynamic_cast<Linear*>(layer.get())) {
        const float bound = 1.0F / std::sqrt(static_cast<float>(linear->inFeatures()));
        uniformFill(&linear->weight, bound, rng);
        uniformFill(&linear->bias, bound, rng);
      } else if (auto* noisy = dynamic_cast<NoisyLinear*>(layer.get())) {
        const float p = static_cast<float>(noisy->inFeatures());
        const float bound = 1.0F / std::sqrt(p);
        uniformFill(&noisy->weight_mu, bound, rng);
        uniformFill(&noisy->bias_mu, bound, rng);
        noisy->weight_sigma.fill(static_cast<float>(card_.noisy_sigma0) / std::sqrt(p));
        noisy->bias_sigma.fill(static_cast<float>(card_.noisy_sigma0) / std::sqrt(p));
      }
    }
  }
  setLinearPrecision(linear_precision_);  // re-quantises the new weights
}

void DualBranchQNetwork::loadWeights(const std::string& path) {
  SafetensorsFile file = readSafetensors(path);
  std::map<std::string, Tensor*> wanted;
  for (auto& [name, tensor] : namedParameters()) wanted[name] = tensor;
  const std::string against = " (model card '" + card_.name + "')";
  for (const auto& [name, tensor] : file.tensors) {
    if (wanted.count(name) == 0) {
      throw WeightFileError("weights file " + path + ": holds tensor '" + name +
                            "' that the model card does not name" + against);
    }
  }
  for (auto& [name, target] : wanted) {
    const auto found = file.tensors.find(name);
    if (found == file.tensors.end()) {
      throw WeightFileError("weights file " + path + ": lacks tensor '" + name + "'" + against);
    }
    if (found->second.shape() != target->shape()) {
      throw WeightFileError("weights file " + path + ": tensor '" + name + "' has shape " +
                            shapeToString(found->second.shape()) + " but the card wants " +
                            shapeToString(target->shape()) + against);
    }
    *target = std::move(found->second);
  }
  setLinearPrecision(linear_precision_);
}

void DualBranchQNetwork::saveWeights(const std::string& path) const {
  std::vector<NamedTensor> tensors;
  for (const auto& [name, tensor] : namedParameters()) {
    tensors.push_back({name, tensor->shape(), tensor->data()});
  }
  writeSafetensors(path, tensors, {{"model_card", card_.name}, {"format", "lidar_active_slam"}});
}

void DualBranchQNetwork::copyWeightsFrom(const DualBranchQNetwork& other) {
  auto mine = namedParameters();
  const auto theirs = other.namedParameters();
  if (mine.size() != theirs.size()) {
    throw std::invalid_argument("copyWeightsFrom: model card '" + other.card_.name + "' has " +
                                std::to_string(theirs.size()) + " tensors, '" + card_.name +
                                "' has " + std::to_string(mine.size()));
  }
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (mine[i].first != theirs[i].first || mine[i].second->shape() != theirs[i].second->shape()) {
      throw std::invalid_argument("copyWeightsFrom: tensor '" + theirs[i].first + "' " +
                                  shapeToString(theirs[i].second->shape()) + " does not fit '" +
                                  mine[i].first + "' " + shapeToString(mine[i].second->shape()));
    }
  }
  for (std::size_t i = 0; i < mine.size(); ++i) *mine[i].second = *theirs[i].second;
  setLinearPrecision(linear_precision_);
}

std::vector<Parameter> DualBranchQNetwork::parameters() {
  std::vector<Parameter> out;
  for (auto& [prefix, stack] : parts()) {
    for (std::size_t i = 0; i < stack->layers().size(); ++i) {
      for (const Parameter& p : stack->layers()[i]->parameters()) {
        out.push_back({prefix + "." + std::to_string(i) + "." + p.name, p.value, p.grad});
      }
    }
  }
  return out;
}

void DualBranchQNetwork::zeroGradients() {
  for (auto& [prefix, stack] : parts()) {
    for (auto& layer : stack->layers()) {
      for (const Parameter& p : layer->parameters()) p.grad->fill(0.0F);
    }
  }
}

void DualBranchQNetwork::setWorkers(WorkerPool* pool) {
  for (auto& [prefix, stack] : parts()) stack->setWorkers(pool);
}

const BatchQValues& DualBranchQNetwork::forwardBatch(const Tensor& depth, const Tensor& map) {
  if (depth.shape().size() != 4 || map.shape().size() != 4 || depth.dim(0) != map.dim(0) ||
      depth.dim(0) <= 0) {
    throw std::invalid_argument("forwardBatch: depth " + shapeToString(depth.shape()) +
                                " and map " + shapeToString(map.shape()) +
                                " must be (N, C, H, W) with the same N > 0");
  }
  const int batch = depth.dim(0);
  const Tensor& depth_features = depth_.forwardBatch(depth);
  const Tensor& map_features = map_.forwardBatch(map);
  concatenateBatch({&depth_features, &map_features}, batch, &batch_features_);
  const Tensor& value = value_.forwardBatch(batch_features_);
  const Tensor& a1 = linear_advantage_.forwardBatch(batch_features_);
  const Tensor& a2 = angular_advantage_.forwardBatch(batch_features_);
  const int n1 = static_cast<int>(card_.linear_actions.size());
  const int n2 = static_cast<int>(card_.angular_actions.size());
  batch_q_.batch = batch;
  if (batch_q_.linear.size() != static_cast<std::size_t>(batch) * n1) {
    batch_q_.linear.reshape({batch, n1});
  }
  if (batch_q_.angular.size() != static_cast<std::size_t>(batch) * n2) {
    batch_q_.angular.reshape({batch, n2});
  }
  for (int n = 0; n < batch; ++n) {
    duelingAggregate(value[n], a1.data() + static_cast<std::size_t>(n) * n1, n1,
                     batch_q_.linear.data() + static_cast<std::size_t>(n) * n1);
    duelingAggregate(value[n], a2.data() + static_cast<std::size_t>(n) * n2, n2,
                     batch_q_.angular.data() + static_cast<std::size_t>(n) * n2);
  }
  return batch_q_;
}

void DualBranchQNetwork::backward(const Tensor& grad_linear_q, const Tensor& grad_angular_q) {
  const int batch = batch_q_.batch;
  const int n1 = static_cast<int>(card_.linear_actions.size());
  const int n2 = static_cast<int>(card_.angular_actions.size());
  if (batch == 0 || grad_linear_q.size() != static_cast<std::size_t>(batch) * n1 ||
      grad_angular_q.size() != static_cast<std::size_t>(batch) * n2) {
    throw std::invalid_argument("backward: gradients " + shapeToString(grad_linear_q.shape()) +
                                " and " + shapeToString(grad_angular_q.shape()) +
                                " do not match the last forwardBatch");
  }
  if (grad_value_.size() != static_cast<std::size_t>(batch)) grad_value_.reshape({batch, 1});
  if (grad_linear_advantage_.size() != batch_q_.linear.size()) {
    grad_linear_advantage_.reshape({batch, n1});
  }
  if (grad_angular_advantage_.size() != batch_q_.angular.size()) {
    grad_angular_advantage_.reshape({batch, n2});
  }
  for (int n = 0; n < batch; ++n) {
    grad_value_[n] = 0.0F;
    // Eq. 3 is applied to both branches with the one value V: its gradient is both sums.
    duelingBackward(grad_linear_q.data() + static_cast<std::size_t>(n) * n1, n1, &grad_value_[n],
                    grad_linear_advantage_.data() + static_cast<std::size_t>(n) * n1);
    duelingBackward(grad_angular_q.data() + static_cast<std::size_t>(n) * n2, n2, &grad_value_[n],
                    grad_angular_advantage_.data() + static_cast<std::size_t>(n) * n2);
  }
  const Tensor& from_value = value_.backward(grad_value_);
  if (grad_features_.size() != from_value.size()) grad_features_.reshape(from_value.shape());
  std::copy(from_value.data(), from_value.data() + from_value.size(), grad_features_.data());
  for (Sequential* stream : {&linear_advantage_, &angular_advantage_}) {
    const Tensor& g = stream == &linear_advantage_ ? stream->backward(grad_linear_advantage_)
                                                   : stream->backward(grad_angular_advantage_);
    for (std::size_t i = 0; i < g.size(); ++i) grad_features_[i] += g[i];
  }
  const Tensor& depth_out = depth_.activations().back();
  const Tensor& map_out = map_.activations().back();
  if (grad_depth_features_.size() != depth_out.size()) {
    grad_depth_features_.reshape(depth_out.shape());
  }
  if (grad_map_features_.size() != map_out.size()) grad_map_features_.reshape(map_out.shape());
  splitBatch(grad_features_, batch, {&grad_depth_features_, &grad_map_features_});
  depth_.backward(grad_depth_features_, false);
  map_.backward(grad_map_features_, false);
}

void DualBranchQNetwork::setNoisy(bool noisy) {
  for (auto& [prefix, stack] : parts()) {
    for (auto& layer : stack->layers()) {
      if (auto* n = dynamic_cast<NoisyLinear*>(layer.get())) n->setNoisy(noisy);
    }
  }
}

void DualBranchQNetwork::resampleNoise(std::mt19937_64& rng) {
  for (auto& [prefix, stack] : parts()) {
    for (auto& layer : stack->layers()) {
      if (auto* n = dynamic_cast<NoisyLinear*>(layer.get())) n->resampleNoise(rng);
    }
  }
}

void DualBranchQNetwork::setLinearPrecision(WeightPrecision precision) {
  linear_precision_ = precision;
  for (auto& [prefix, stack] : parts()) {
    for (auto& layer : stack->layers()) {
      if (auto* linear = dynamic_cast<Linear*>(layer.get())) linear->setPrecision(precision);
      if (auto* noisy = dynamic_cast<NoisyLinear*>(layer.get())) noisy->setPrecision(precision);
    }
  }
}

const QValues& DualBranchQNetwork::forward(const Tensor& depth, const Tensor& map) {
  const Tensor& depth_features = depth_.forward(depth);
  const Tensor& map_features = map_.forward(map);
  concatenate({&depth_features, &map_features}, &features_);
  const float value = value_.forward(features_)[0];
  const Tensor& a1 = linear_advantage_.forward(features_);
  const Tensor& a2 = angular_advantage_.forward(features_);
  duelingAggregate(value, a1.data(), static_cast<int>(a1.size()), q_.linear.data());
  duelingAggregate(value, a2.data(), static_cast<int>(a2.size()), q_.angular.data());
  return q_;
}

}  // namespace lidar_active_slam::nn
