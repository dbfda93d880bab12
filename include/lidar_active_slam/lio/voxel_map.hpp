#pragma once

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "lidar_active_slam/lio/voxel_key.hpp"

namespace lidar_active_slam::lio {

/// The local map: world points hashed into voxels, a bounded number per voxel, updated in place
/// (points added, far voxels dropped) so that no scan rebuilds it (kiss-icp's VoxelHashMap).
class VoxelMap {
 public:
  VoxelMap(double voxel_size, int points_per_voxel);

  void add(const std::vector<Eigen::Vector3d>& world_points);
  /// Drops the voxels farther than radius from centre.
  void removeFar(const Eigen::Vector3d& centre, double radius);
  void clear() { voxels_.clear(); }

  /// Up to k nearest points within the 27 voxels around query, nearest first; returns how many.
  int nearest(const Eigen::Vector3d& query, int k, Eigen::Vector3d* points,
              double* squared_distances) const;
  /// The same by sorting every candidate (no pruning): the reference nearest() is tested against.
  int nearestNaive(const Eigen::Vector3d& query, int k, Eigen::Vector3d* points,
                   double* squared_distances) const;

  std::size_t voxelCount() const { return voxels_.size(); }
  std::size_t pointCount() const;
  std::vector<Eigen::Vector3d> points() const;

 private:
  double voxel_size_;
  std::size_t points_per_voxel_;
  std::unordered_map<VoxelKey, std::vector<Eigen::Vector3f>, VoxelKeyHash> voxels_;
};

/// A plane n . x + d = 0 fitted to neighbours, or a line through anchor along direction.
struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0.0;
};
struct LineFit {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

/// Principal-component fits (LOAM, sec. VI): a plane when every point lies within thickness of it,
/// a line when the largest spread is at least three times the second.
bool fitPlane(const Eigen::Vector3d* points, int count, double thickness, PlaneFit* fit);
bool fitLine(const Eigen::Vector3d* points, int count, LineFit* fit);

/// Writes points as an ASCII PCD file (x y z); false when the file cannot be written.
bool writePcd(const std::string& path, const std::vector<Eigen::Vector3d>& points);

}  // namespace lidar_active_slam::lio
