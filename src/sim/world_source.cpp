#include "lidar_active_slam/sim/world_source.hpp"

#include <filesystem>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"
#include "lidar_active_slam/sim/map_image_world.hpp"
#include "lidar_active_slam/sim/pedestrians.hpp"
#include "lidar_active_slam/sim/sdf_world_loader.hpp"

namespace lidar_active_slam::sim {

std::string WorldSource::validate() const {
  if (type != "sdf" && type != "map" && type != "procedural") {
    return "world_type = '" + type + "': must be sdf, map or procedural";
  }
  if (type != "procedural" && file.empty()) return "world_file is empty for world_type " + type;
  if (!(wall_height > 0.0)) return common::badValue("wall_height", wall_height, "must be > 0");
  if (type == "procedural") return procedural.validate();
  return "";
}

std::shared_ptr<const World> loadWorld(const WorldSource& source) {
  const std::string why = source.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  auto world = std::make_shared<World>();
  if (source.type == "sdf") {
    *world = loadSdfWorld(source.file, splitModelPath(source.model_path));
  } else if (source.type == "map") {
    *world = extrudeMapImage(common::loadMapServer(source.file), source.wall_height, source.file);
  } else {
    *world = generateProceduralWorld(source.procedural);
  }
  std::string people = source.pedestrians_file;
  if (people.empty() && !source.file.empty()) {
    const std::string beside =
        std::filesystem::path(source.file).replace_extension(".pedestrians.yaml").string();
    if (std::filesystem::is_regular_file(beside)) people = beside;
  }
  if (!people.empty()) {
    for (PedestrianRoute& route : loadPedestrianRoutes(people)) {
      world->pedestrians.push_back(std::move(route));
    }
  }
  return world;
}

}  // namespace lidar_active_slam::sim
