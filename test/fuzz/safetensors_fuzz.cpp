// A weights file as it may come from disk: truncated, with a bad header length, malformed JSON,
// wrong dtypes, overlapping or out-of-file offsets, NaN values.
#include <cstdint>

#include "fuzz_files.hpp"
#include "lidar_active_slam/nn/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lidar_active_slam::fuzz::writeScratch("weights.safetensors", data, size);
  try {
    lidar_active_slam::nn::readSafetensors(path);
  } catch (const lidar_active_slam::nn::WeightFileError&) {
    // refused with a reason: fine
  }
  return 0;
}
