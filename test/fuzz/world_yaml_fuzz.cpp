// World YAML files (evaluate's --world FILE.yaml): a map_server YAML or a procedural spec, through
// sim::worldSourceFromYaml. What it accepts must validate without throwing.
#include <cstdint>
#include <stdexcept>

#include "fuzz_files.hpp"
#include "lidar_active_slam/sim/world_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lidar_active_slam::fuzz::writeScratch("world.yaml", data, size);
  try {
    const lidar_active_slam::sim::WorldSource source =
        lidar_active_slam::sim::worldSourceFromYaml(path);
    (void)source.validate();
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
  return 0;
}
