#pragma once

#include <string>
#include <vector>

#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// Splits a GAZEBO_MODEL_PATH-like "dir1:dir2" into folders (empty parts dropped).
std::vector<std::string> splitModelPath(const std::string& model_path);

/// Loads the collision geometry of the first <world> of a Gazebo .world or model.sdf file through
/// libsdformat: box, cylinder, sphere, plane and mesh collisions (STL, DAE, OBJ through assimp) of
/// every link of every model, nested models included, with model, link and collision poses
/// composed. <include>s and mesh URIs with model:// resolve along model_path (and the world's own
/// folder). <actor>s with a scripted trajectory become people walking its waypoints at its mean
/// speed. What cannot be resolved (a missing model or mesh, an unsupported geometry) is listed
/// by name in World::skipped and left out; the rest loads. Throws std::invalid_argument when the
/// file has no world and no model at all.
World loadSdfWorld(const std::string& path, const std::vector<std::string>& model_path);

/// The XML without its <state> elements (Gazebo's saved snapshot of a running world).
std::string withoutStateBlocks(const std::string& xml);

}  // namespace lidar_active_slam::sim
