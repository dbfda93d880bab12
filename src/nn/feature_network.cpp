#include "lidar_active_slam/nn/feature_network.hpp"

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/safetensors.hpp"

namespace lidar_active_slam::nn {

FeatureNetwork::FeatureNetwork(const ModelCard& card) : card_(card) {
  const auto fail = [&card](const std::string& what) {
    return std::invalid_argument("model card '" + card.name + "': " + what);
  };
  if (!card.isFeatureNet()) {
    throw fail("architecture '" + card.architecture + "' is not rnd_feature_net");
  }
  const std::string why = card.validate();
  if (!why.empty()) throw fail(why);
  std::vector<int> shape = {card.depth_input.channels, card.depth_input.height,
                            card.depth_input.width};
  try {
    stack_ = buildLayerStack("branches.depth", card.depth_branch, &shape);
  } catch (const std::invalid_argument& error) {
    throw fail(error.what());
  }
  if (shape.size() != 1) throw fail("the feature net must end in a linear layer (flat features)");
  features_ = shape[0];
}

void FeatureNetwork::initialise(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (auto& layer : stack_.layers()) {
    std::size_t fan_in = 0;
    if (auto* conv = dynamic_cast<Conv2d*>(layer.get())) {
      fan_in = static_cast<std::size_t>(conv->geometry().patchSize());
    } else if (auto* linear = dynamic_cast<Linear*>(layer.get())) {
      fan_in = static_cast<std::size_t>(linear->inFeatures());
    } else if (auto* noisy = dynamic_cast<NoisyLinear*>(layer.get())) {
      fan_in = static_cast<std::size_t>(noisy->inFeatures());
    }
    if (fan_in == 0) continue;
    std::uniform_real_distribution<float> u(-1.0F / std::sqrt(static_cast<float>(fan_in)),
                                            1.0F / std::sqrt(static_cast<float>(fan_in)));
    for (const Parameter& p : layer->parameters()) {
      if (p.name.find("sigma") != std::string::npos) {
        p.value->fill(0.0F);  // a noisy layer in a feature net acts as a plain one
        continue;
      }
      for (std::size_t i = 0; i < p.value->size(); ++i) (*p.value)[i] = u(rng);
    }
  }
}

std::vector<Parameter> FeatureNetwork::parameters() {
  std::vector<Parameter> out;
  for (std::size_t i = 0; i < stack_.layers().size(); ++i) {
    for (const Parameter& p : stack_.layers()[i]->parameters()) {
      out.push_back({"features." + std::to_string(i) + "." + p.name, p.value, p.grad});
    }
  }
  return out;
}

std::size_t FeatureNetwork::parameterCount() {
  std::size_t n = 0;
  for (const Parameter& p : parameters()) n += p.value->size();
  return n;
}

void FeatureNetwork::zeroGradients() {
  for (const Parameter& p : parameters()) p.grad->fill(0.0F);
}

void FeatureNetwork::loadWeights(const std::string& path) {
  SafetensorsFile file = readSafetensors(path);
  std::map<std::string, Tensor*> wanted;
  for (const Parameter& p : parameters()) wanted[p.name] = p.value;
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
  }
  for (auto& [name, target] : wanted) *target = std::move(file.tensors.at(name));
}

void FeatureNetwork::saveWeights(const std::string& path) const {
  std::vector<NamedTensor> tensors;
  for (const Parameter& p : const_cast<FeatureNetwork*>(this)->parameters()) {
    tensors.push_back({p.name, p.value->shape(), p.value->data()});
  }
  writeSafetensors(path, tensors, {{"model_card", card_.name}, {"format", "lidar_active_slam"}});
}

void FeatureNetwork::copyWeightsFrom(const FeatureNetwork& other) {
  auto mine = parameters();
  auto theirs = const_cast<FeatureNetwork&>(other).parameters();
  if (mine.size() != theirs.size()) {
    throw std::invalid_argument("copyWeightsFrom: the feature nets have different layer lists");
  }
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (mine[i].value->shape() != theirs[i].value->shape()) {
      throw std::invalid_argument("copyWeightsFrom: tensor '" + theirs[i].name +
                                  "' does not fit '" + mine[i].name + "'");
    }
  }
  for (std::size_t i = 0; i < mine.size(); ++i) *mine[i].value = *theirs[i].value;
}

const Tensor& FeatureNetwork::forward(const Tensor& depth) { return stack_.forward(depth); }

const Tensor& FeatureNetwork::forwardBatch(const Tensor& depth) {
  return stack_.forwardBatch(depth);
}

void FeatureNetwork::backward(const Tensor& grad_features) {
  stack_.backward(grad_features, false);
}

}  // namespace lidar_active_slam::nn
