// Every node's config loader on YAML text: a value of the wrong type, out of range, NaN, a list
// where a scalar belongs. Each must either load or refuse with std::invalid_argument.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "lidar_active_slam/learning/trainer_config.hpp"
#include "lidar_active_slam/ros/encoding_params.hpp"
#include "lidar_active_slam/ros/frontier_params.hpp"
#include "lidar_active_slam/ros/lio_params.hpp"
#include "lidar_active_slam/ros/monitor_params.hpp"
#include "lidar_active_slam/ros/occupancy_params.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/policy_params.hpp"
#include "lidar_active_slam/ros/safety_params.hpp"
#include "lidar_active_slam/ros/sim_params.hpp"

namespace {

template <typename Load>
void refuseOrLoad(const lidar_active_slam::ros_conversions::ParamReader& params, Load load) {
  try {
    load(params);
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidar_active_slam::ros_conversions;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The trainer's config (train_policy --config): refused with the key, or loaded; what loads
  // is written back (the run folder's config.yaml) and must load again.
  lidar_active_slam::learning::TrainerConfig trainer;
  bool trainer_loaded = false;
  try {
    trainer = lidar_active_slam::learning::parseTrainerConfig(text, "fuzz");
    trainer_loaded = true;
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
  if (trainer_loaded) {
    try {
      lidar_active_slam::learning::parseTrainerConfig(lidar_active_slam::learning::toYaml(trainer),
                                                      "the written config");
    } catch (const std::invalid_argument& error) {
      throw std::logic_error(std::string("a loaded trainer config does not load again: ") +
                             error.what());
    }
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;  // not YAML: the file reader refuses it before any loader sees it
  }
  if (!root.IsMap()) return 0;
  const YamlParamReader params(root);
  refuseOrLoad(params, loadDepthImageNodeConfig);
  refuseOrLoad(params, loadOccupancyNodeConfig);
  refuseOrLoad(params, loadMonitorNodeConfig);
  refuseOrLoad(params, loadPolicyNodeConfig);
  refuseOrLoad(params, loadSimNodeConfig);
  refuseOrLoad(params, loadFrontierNodeConfig);
  refuseOrLoad(params, loadSafetyFilterNodeConfig);
  refuseOrLoad(params, loadLioNodeConfig);
  return 0;
}
