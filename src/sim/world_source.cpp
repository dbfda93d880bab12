#include "lidar_active_slam/sim/world_source.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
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

WorldSource worldSourceFromYaml(const std::string& path) {
  const auto refuse = [&path](const std::string& why) {
    return std::invalid_argument("world " + path + ": " + why);
  };
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& error) {
    throw refuse(error.what());
  }
  // A scalar or a sequence has no fields: yaml-cpp throws its own YAML::BadSubscript on the
  // subscript of a scalar (evaluate said "operator[] call on a scalar"), and a sequence would
  // silently become a mapping of defaults.
  if (!root.IsMap()) throw refuse("not a YAML mapping of fields");
  WorldSource source;
  source.file = path;
  if (root["image"]) {
    source.type = "map";
    return source;
  }
  const YAML::Node spec = root["procedural"] ? root["procedural"] : root;
  if (!spec.IsMap()) throw refuse("procedural: not a YAML mapping of fields");
  source.type = "procedural";
  ProceduralWorldConfig& p = source.procedural;
  try {
    const auto get = [&spec](const char* key, double* v) {
      if (spec[key]) *v = spec[key].as<double>();
    };
    get("size_x", &p.size_x);
    get("size_y", &p.size_y);
    get("wall_height", &p.wall_height);
    get("wall_thickness", &p.wall_thickness);
    get("block_min", &p.block_min);
    get("block_max", &p.block_max);
    get("corridor_width", &p.corridor_width);
    get("door_width", &p.door_width);
    get("open_fraction", &p.open_fraction);
    get("room_clutter", &p.room_clutter);
    get("open_clutter", &p.open_clutter);
    if (spec["seed"]) p.seed = spec["seed"].as<std::uint64_t>();
    if (spec["pedestrians"]) p.pedestrians = spec["pedestrians"].as<int>();
  } catch (const std::exception& error) {
    throw refuse(std::string("bad procedural spec: ") + error.what());
  }
  source.file.clear();  // a procedural world has no file; people come from --pedestrians only
  return source;
}

}  // namespace lidar_active_slam::sim
