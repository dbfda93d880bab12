#pragma once

#include <string>

#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// Writes the world's boxes, cylinders, spheres and planes as an SDF 1.7 world that Gazebo and
/// loadSdfWorld() both open: one static model named after the world, one link, a collision and a
/// visual per shape (meshes are skipped: they have no file). People go to
/// `<path without extension>.pedestrians.yaml` (the file the loaders look for beside a world)
/// when there are any. Throws std::runtime_error when a file cannot be written.
void writeSdfWorld(const World& world, const std::string& path);

/// The people as the YAML loadPedestrianRoutes() reads.
void writePedestrianRoutes(const World& world, const std::string& path);

}  // namespace lidar_active_slam::sim
