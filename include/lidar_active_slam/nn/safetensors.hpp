#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_active_slam/nn/tensor.hpp"

namespace lidar_active_slam::nn {

/// A weights file that cannot be used; the message says exactly what is wrong.
class WeightFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A tensor to write: name, shape and float32 data.
struct NamedTensor {
  std::string name;
  std::vector<int> shape;
  const float* data;
};

/// Writes the safetensors layout: an 8-byte little-endian header length, a JSON header
/// {"name": {"dtype": "F32", "shape": [...], "data_offsets": [begin, end]}, "__metadata__": {...}}
/// and the raw little-endian tensors. Throws WeightFileError when the file cannot be written.
void writeSafetensors(const std::string& path, const std::vector<NamedTensor>& tensors,
                      const std::map<std::string, std::string>& metadata = {});

/// The tensors and metadata of a safetensors file.
struct SafetensorsFile {
  std::map<std::string, Tensor> tensors;
  std::map<std::string, std::string> metadata;
};

/// Reads every tensor; refuses (WeightFileError) a missing or truncated file, a malformed header,
/// a dtype other than F32, offsets that disagree with the shape, overlapping or out-of-file data,
/// and NaN or infinite values.
SafetensorsFile readSafetensors(const std::string& path);

}  // namespace lidar_active_slam::nn
