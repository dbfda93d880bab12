// Pedestrian route files (YAML).
#include <cstdint>
#include <stdexcept>

#include "fuzz_files.hpp"
#include "lidar_active_slam/sim/pedestrians.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      lidar_active_slam::fuzz::writeScratch("people.pedestrians.yaml", data, size);
  try {
    lidar_active_slam::sim::loadPedestrianRoutes(path);
  } catch (const std::invalid_argument&) {
    // refused with a reason: fine
  }
  return 0;
}
