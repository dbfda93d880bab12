#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"

namespace octomap {
class OcTree;
}

namespace lidar_active_slam::mapping {

/// Parameters of the 3D OctoMap built beside the 2D grid.
struct OctoMapConfig {
  bool enabled = true;
  double resolution = 0.2;  ///< m, leaf voxel size
  double max_range = 30.0;  ///< m; longer rays are clipped (free up to here, no hit)
  double hit_probability = 0.7;
  double miss_probability = 0.4;
  double min_probability = 0.12;
  double max_probability = 0.97;
  bool discretize = true;  ///< octomap's discretised insertion: one ray per end voxel
  std::string validate() const;
};

/// A liboctomap OcTree of the registered scans; saved as .bt (octovis opens it).
class OctoMap3D {
 public:
  explicit OctoMap3D(const OctoMapConfig& config);
  ~OctoMap3D();
  OctoMap3D(const OctoMap3D&) = delete;
  OctoMap3D& operator=(const OctoMap3D&) = delete;

  /// Points in the map frame; non-finite points and those within min_range of the origin (the
  /// robot itself) are skipped. Returns the points inserted.
  std::size_t insert(const std::vector<common::LidarPoint>& points, double origin_x,
                     double origin_y, double origin_z, double min_range = 0.0);
  /// Centres of the occupied leaves (pruned leaves expanded to their centre only).
  std::vector<std::array<float, 3>> occupiedVoxels() const;
  /// p(occupied) at a point; 0.5 where the tree knows nothing.
  double occupancyAt(double x, double y, double z) const;
  std::size_t leafCount() const;
  std::size_t memoryBytes() const;
  double resolution() const { return config_.resolution; }

  /// Writes the binary .bt file; false with `error` set when it fails.
  bool save(const std::string& path, std::string* error) const;
  /// Replaces the tree by a .bt file's; false with `error` set when it fails.
  bool load(const std::string& path, std::string* error);

 private:
  OctoMapConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace lidar_active_slam::mapping
