#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "lidar_active_slam/sim/world.hpp"

namespace lidar_active_slam::sim {

/// Reads every triangle of a mesh file (STL, DAE, OBJ, ... anything assimp opens), with its node
/// transforms applied and scaled per axis. Returns nullptr and sets *error when it cannot.
std::shared_ptr<const TriangleMesh> loadMeshFile(const std::string& path,
                                                 const Eigen::Vector3d& scale, std::string* error);

}  // namespace lidar_active_slam::sim
