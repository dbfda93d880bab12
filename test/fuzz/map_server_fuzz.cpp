// map_server maps: a YAML and its PGM through the one loader (common::loadMapServer), then into
// the grid's helpers and the simulator's extrusion. The input is the YAML, a NUL byte, then the
// image file's bytes.
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "fuzz_files.hpp"
#include "lidar_active_slam/mapping/map_server_io.hpp"
#include "lidar_active_slam/sim/map_image_world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using lidar_active_slam::fuzz::writeScratch;
  const auto* split = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t yaml_size = split != nullptr ? static_cast<std::size_t>(split - data) : size;
  const std::string yaml = writeScratch("map.yaml", data, yaml_size);
  const std::size_t image_begin = split != nullptr ? yaml_size + 1 : size;
  writeScratch("map.pgm", data + image_begin, size - image_begin);
  try {
    const auto map = lidar_active_slam::mapping::loadMapServer(yaml);
    if (map.cells.size() != static_cast<std::size_t>(map.width) * map.height) {
      throw std::logic_error("cells disagree with the size");
    }
    lidar_active_slam::mapping::freeArea(map);
    if (map.width <= 2000 && map.height <= 2000) {
      lidar_active_slam::sim::extrudeMapImage(map, 2.5);
    }
  } catch (const std::runtime_error&) {
    // refused with a reason: fine
  }
  return 0;
}
