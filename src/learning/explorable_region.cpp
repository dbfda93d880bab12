#include "lidar_active_slam/learning/explorable_region.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lidar_active_slam::learning {

std::shared_ptr<const mapping::ExplorableRegion> explorableRegion(const sim::GroundTruthMap& truth,
                                                                  double grid_resolution) {
  const double x = truth.origin_x / grid_resolution;
  const double y = truth.origin_y / grid_resolution;
  if (std::fabs(truth.resolution - grid_resolution) > 1e-9 * grid_resolution ||
      std::fabs(x - std::round(x)) > 1e-6 || std::fabs(y - std::round(y)) > 1e-6) {
    throw std::invalid_argument(
        "explorable region: the ground truth (" + std::to_string(truth.resolution) + " m, origin " +
        std::to_string(truth.origin_x) + ", " + std::to_string(truth.origin_y) +
        ") is not on the grid's " + std::to_string(grid_resolution) + " m lattice");
  }
  auto region = std::make_shared<mapping::ExplorableRegion>();
  region->min_x = static_cast<std::int32_t>(std::lround(x));
  region->min_y = static_cast<std::int32_t>(std::lround(y));
  region->width = truth.width;
  region->height = truth.height;
  region->cells.resize(truth.explorable.size());
  for (std::size_t i = 0; i < truth.explorable.size(); ++i) {
    region->cells[i] = truth.explorable[i] == 0 ? 1 : 0;
    region->count += region->cells[i];
  }
  return region;
}

}  // namespace lidar_active_slam::learning
