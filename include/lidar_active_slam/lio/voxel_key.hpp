#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace lidar_active_slam::lio {

/// Integer coordinates of a voxel.
using VoxelKey = Eigen::Vector3i;

inline VoxelKey voxelOf(const Eigen::Vector3d& p, double size) {
  return VoxelKey(static_cast<int>(std::floor(p.x() / size)),
                  static_cast<int>(std::floor(p.y() / size)),
                  static_cast<int>(std::floor(p.z() / size)));
}

/// The spatial hash of Teschner et al. (as kiss-icp's VoxelHashMap uses).
struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    return static_cast<std::size_t>((static_cast<std::uint32_t>(k.x()) * 73856093U) ^
                                    (static_cast<std::uint32_t>(k.y()) * 19349669U) ^
                                    (static_cast<std::uint32_t>(k.z()) * 83492791U));
  }
};

}  // namespace lidar_active_slam::lio
