#include "lidar_active_slam/nn/checkpoint.hpp"

#include <cstdlib>
#include <set>

namespace lidar_active_slam::nn {

namespace {

constexpr const char* kFormat = "lidar_active_slam checkpoint 1";

std::string stepKey(const std::string& prefix) { return prefix + ".adam_step"; }

}  // namespace

void Checkpoint::addParameters(const std::string& prefix,
                               const std::vector<Parameter>& parameters) {
  for (const Parameter& p : parameters) tensors_.emplace_back(prefix + "." + p.name, p.value);
}

void Checkpoint::addTensor(const std::string& name, Tensor* tensor) {
  tensors_.emplace_back(name, tensor);
}

void Checkpoint::addOptimiser(const std::string& prefix, Adam* adam) {
  optimisers_.emplace_back(prefix, adam);
}

void Checkpoint::save(const std::string& path) const {
  std::vector<NamedTensor> out;
  std::set<std::string> names;
  const auto add = [&](const std::string& name, const Tensor* t) {
    if (!names.insert(name).second) {
      throw CheckpointError("checkpoint " + path + ": tensor name '" + name + "' registered twice");
    }
    out.push_back({name, t->shape(), t->data()});
  };
  for (const auto& [name, tensor] : tensors_) add(name, tensor);
  std::map<std::string, std::string> metadata = metadata_;
  metadata["format"] = kFormat;
  for (const auto& [prefix, adam] : optimisers_) {
    for (const Adam::Moment& m : adam->moments()) add(prefix + "." + m.name, m.value);
    metadata[stepKey(prefix)] = std::to_string(adam->stepCount());
  }
  try {
    writeSafetensors(path, out, metadata);
  } catch (const WeightFileError& error) {
    throw CheckpointError(std::string("checkpoint: ") + error.what());
  }
}

void Checkpoint::load(const std::string& path) {
  SafetensorsFile file;
  try {
    file = readSafetensors(path);
  } catch (const WeightFileError& error) {
    throw CheckpointError(std::string("checkpoint: ") + error.what());
  }
  const auto fail = [&path](const std::string& what) {
    return CheckpointError("checkpoint " + path + ": " + what);
  };
  const auto format = file.metadata.find("format");
  if (format == file.metadata.end() || format->second != kFormat) {
    throw fail("not a checkpoint (metadata 'format' is not '" + std::string(kFormat) + "')");
  }
  // Everything is checked before anything is changed.
  std::vector<std::pair<std::string, Tensor*>> wanted = tensors_;
  std::vector<std::int64_t> steps;
  for (const auto& [prefix, adam] : optimisers_) {
    for (const Adam::Moment& m : adam->moments())
      wanted.emplace_back(prefix + "." + m.name, m.value);
    const auto found = file.metadata.find(stepKey(prefix));
    if (found == file.metadata.end()) throw fail("lacks the step count '" + stepKey(prefix) + "'");
    char* end = nullptr;
    const long long step = std::strtoll(found->second.c_str(), &end, 10);
    if (found->second.empty() || *end != '\0' || step < 0) {
      throw fail("step count '" + stepKey(prefix) + "' = '" + found->second +
                 "' is not a count >= 0");
    }
    steps.push_back(step);
  }
  std::set<std::string> known;
  for (const auto& [name, tensor] : wanted) {
    known.insert(name);
    const auto found = file.tensors.find(name);
    if (found == file.tensors.end()) throw fail("lacks tensor '" + name + "'");
    if (found->second.shape() != tensor->shape()) {
      throw fail("tensor '" + name + "' has shape " + shapeToString(found->second.shape()) +
                 " but the run wants " + shapeToString(tensor->shape()));
    }
  }
  for (const auto& [name, tensor] : file.tensors) {
    if (known.count(name) == 0)
      throw fail("holds tensor '" + name + "' that this run does not know");
  }
  for (auto& [name, tensor] : wanted) *tensor = file.tensors.at(name);
  for (std::size_t i = 0; i < optimisers_.size(); ++i)
    optimisers_[i].second->setStepCount(steps[i]);
  for (const auto& [key, value] : file.metadata) {
    if (key == "format") continue;
    metadata_[key] = value;
  }
}

}  // namespace lidar_active_slam::nn
