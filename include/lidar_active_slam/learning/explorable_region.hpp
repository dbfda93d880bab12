#pragma once

#include <memory>

#include "lidar_active_slam/mapping/occupancy_grid.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"

namespace lidar_active_slam::learning {

/// The ground truth's explorable cells as a region of the occupancy grid. The ground truth must
/// lie on the grid's lattice: the same resolution and an origin on a multiple of it (as
/// computeGroundTruthMap places it); std::invalid_argument otherwise.
std::shared_ptr<const mapping::ExplorableRegion> explorableRegion(const sim::GroundTruthMap& truth,
                                                                  double grid_resolution);

}  // namespace lidar_active_slam::learning
