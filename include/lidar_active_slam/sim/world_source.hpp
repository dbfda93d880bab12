#pragma once

#include <memory>
#include <string>

#include "lidar_active_slam/sim/procedural_world.hpp"
#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// Where an episode's world comes from: what sim_node and the training tools are configured with.
struct WorldSource {
  std::string type = "procedural";  ///< sdf | map | procedural
  std::string file;                 ///< .world / model.sdf, or map_server .yaml
  std::string model_path;           ///< "dir1:dir2", like GAZEBO_MODEL_PATH, for sdf
  double wall_height = 2.5;         ///< m, for map
  std::string pedestrians_file;  ///< YAML of people; "" = <file without extension>.pedestrians.yaml
                                 ///< if it exists
  ProceduralWorldConfig procedural;  ///< for procedural
  std::string validate() const;
};

/// Loads or generates the world, with its people. Throws std::invalid_argument saying why not.
std::shared_ptr<const World> loadWorld(const WorldSource& source);

/// The source a world YAML names (evaluate's --world FILE.yaml): a map_server YAML (it has
/// `image`) is a map world of that file; anything else is a procedural spec, its fields
/// (size_x, size_y, seed, pedestrians, wall_height, ...) at the top or under `procedural`, the
/// rest ProceduralWorldConfig's defaults. Throws std::invalid_argument naming the file and why
/// (unreadable, not YAML, not a mapping, a field of the wrong type); the source is not validated.
WorldSource worldSourceFromYaml(const std::string& path);

}  // namespace lidar_active_slam::sim
