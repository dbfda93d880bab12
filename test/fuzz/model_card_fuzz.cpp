// The YAML model card: anything that parses as YAML, or not.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "lidar_active_slam/nn/model_card.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto card = lidar_active_slam::nn::ModelCard::fromYaml(text, "fuzz card");
    card.validate();
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
  return 0;
}
