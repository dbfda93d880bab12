// Every node's config loader on YAML text: a value of the wrong type, out of range, NaN, a list
// where a scalar belongs. Each must either load or refuse with std::invalid_argument.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "lidar_active_slam/ros/encoding_params.hpp"
#include "lidar_active_slam/ros/monitor_params.hpp"
#include "lidar_active_slam/ros/occupancy_params.hpp"
#include "lidar_active_slam/ros/param_reader.hpp"
#include "lidar_active_slam/ros/policy_params.hpp"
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
  YAML::Node root;
  try {
    root = YAML::Load(std::string(reinterpret_cast<const char*>(data), size));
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
  return 0;
}
