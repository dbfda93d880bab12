#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "lidar_active_slam/nn/adam.hpp"
#include "lidar_active_slam/nn/layers.hpp"
#include "lidar_active_slam/nn/safetensors.hpp"

namespace lidar_active_slam::nn {

/// A checkpoint that cannot be used; the message names the file and the reason.
class CheckpointError : public WeightFileError {
 public:
  using WeightFileError::WeightFileError;
};

/// What a training run saves and resumes, in one safetensors file: the weights of any number of
/// networks (prefixed tensor names), extra tensors, Adam moments and step counts, and text
/// metadata (the trainer's counters, exactly as strings). Register the parts, then save() or
/// load(); load() refuses (CheckpointError) a file that lacks a registered tensor, holds one it
/// does not know, a shape other than the registered one, a missing or malformed step count, or
/// any reason the safetensors reader gives (truncation, bad header, NaN), and then changes
/// nothing.
class Checkpoint {
 public:
  /// Every parameter as "<prefix>.<name>" (e.g. network.parameters()).
  void addParameters(const std::string& prefix, const std::vector<Parameter>& parameters);
  void addTensor(const std::string& name, Tensor* tensor);
  /// The optimiser's moments as "<prefix>.<group>.<parameter>.m|v", its step as metadata.
  void addOptimiser(const std::string& prefix, Adam* adam);
  /// Text saved and restored as is ("format" and "<prefix>.adam_step" are reserved).
  std::map<std::string, std::string>& metadata() { return metadata_; }

  void save(const std::string& path) const;
  void load(const std::string& path);

 private:
  std::vector<std::pair<std::string, Tensor*>> tensors_;
  std::vector<std::pair<std::string, Adam*>> optimisers_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace lidar_active_slam::nn
