#include "lidar_active_slam/mapping/octomap_3d.hpp"

#include "lidar_active_slam/common/atomic_file.hpp"
#include "lidar_active_slam/common/config_error.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <octomap/OcTree.h>

namespace lidar_active_slam::mapping {

std::string OctoMapConfig::validate() const {
  const auto probability = [](double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; };
  if (!std::isfinite(resolution) || resolution < 0.01 || resolution > 10.0) {
    return common::badValue("octomap_resolution", resolution, "must be in [0.01, 10] m");
  } else if (!std::isfinite(max_range) || max_range <= 0.0) {
    return common::badValue("octomap_max_range", max_range, "must be > 0 m");
  } else if (!probability(hit_probability) || hit_probability <= 0.5) {
    return common::badValue("octomap_hit_probability", hit_probability, "must be in (0.5, 1)");
  } else if (!probability(miss_probability) || miss_probability >= 0.5) {
    return common::badValue("octomap_miss_probability", miss_probability, "must be in (0, 0.5)");
  } else if (!probability(min_probability) || min_probability >= 0.5) {
    return common::badValue("octomap_min_probability", min_probability, "must be in (0, 0.5)");
  } else if (!probability(max_probability) || max_probability <= 0.5) {
    return common::badValue("octomap_max_probability", max_probability, "must be in (0.5, 1)");
  }
  return "";
}

OctoMap3D::OctoMap3D(const OctoMapConfig& config)
    : config_(config), tree_(std::make_unique<octomap::OcTree>(config.resolution)) {
  tree_->setProbHit(config.hit_probability);
  tree_->setProbMiss(config.miss_probability);
  tree_->setClampingThresMin(config.min_probability);
  tree_->setClampingThresMax(config.max_probability);
}

OctoMap3D::~OctoMap3D() = default;

std::size_t OctoMap3D::insert(const std::vector<common::LidarPoint>& points, double origin_x,
                              double origin_y, double origin_z, double min_range) {
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y) || !std::isfinite(origin_z)) return 0;
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  const double min_range2 = min_range * min_range;
  for (const common::LidarPoint& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double dx = p.x - origin_x;
    const double dy = p.y - origin_y;
    const double dz = p.z - origin_z;
    if (dx * dx + dy * dy + dz * dz < min_range2) continue;
    cloud.push_back(p.x, p.y, p.z);
  }
  if (cloud.size() == 0) return 0;
  tree_->insertPointCloud(
      cloud,
      octomap::point3d(static_cast<float>(origin_x), static_cast<float>(origin_y),
                       static_cast<float>(origin_z)),
      config_.max_range, false, config_.discretize);
  return cloud.size();
}

std::vector<std::array<float, 3>> OctoMap3D::occupiedVoxels() const {
  std::vector<std::array<float, 3>> voxels;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    voxels.push_back({static_cast<float>(it.getX()), static_cast<float>(it.getY()),
                      static_cast<float>(it.getZ())});
  }
  return voxels;
}

double OctoMap3D::occupancyAt(double x, double y, double z) const {
  const octomap::OcTreeNode* node = tree_->search(x, y, z);
  return node == nullptr ? 0.5 : node->getOccupancy();
}

std::size_t OctoMap3D::leafCount() const { return tree_->getNumLeafNodes(); }

std::size_t OctoMap3D::memoryBytes() const { return tree_->memoryUsage(); }

bool OctoMap3D::save(const std::string& path, std::string* error) const {
  // Through a temporary file and a rename: a kill during a save leaves the last saved map whole.
  try {
    common::writeAtomically(path, [this, &path](const std::string& temporary) {
      std::ofstream out(temporary, std::ios::binary);
      if (!out || !tree_->writeBinaryConst(out) || !out.flush()) {
        throw std::runtime_error("cannot write the OctoMap to " + path);
      }
    });
  } catch (const std::runtime_error& failure) {
    *error = failure.what();
    return false;
  }
  return true;
}

bool OctoMap3D::load(const std::string& path, std::string* error) {
  auto tree = std::make_unique<octomap::OcTree>(config_.resolution);
  std::ifstream in(path, std::ios::binary);
  if (!in || !tree->readBinary(in)) {
    *error = "cannot read an OctoMap (.bt) from " + path;
    return false;
  }
  config_.resolution = tree->getResolution();
  tree->setProbHit(config_.hit_probability);
  tree->setProbMiss(config_.miss_probability);
  tree->setClampingThresMin(config_.min_probability);
  tree->setClampingThresMax(config_.max_probability);
  tree_ = std::move(tree);
  return true;
}

}  // namespace lidar_active_slam::mapping
