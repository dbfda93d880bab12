// Gazebo .world / model.sdf files through libsdformat and our reading of their geometry.
#include <cstdint>
#include <stdexcept>

#include "fuzz_files.hpp"
#include "lidar_active_slam/sim/sdf_world_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lidar_active_slam::fuzz::writeScratch("fuzz.world", data, size);
  try {
    lidar_active_slam::sim::loadSdfWorld(path, {});
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
  return 0;
}
