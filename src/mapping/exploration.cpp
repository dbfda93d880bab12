#include "lidar_active_slam/mapping/exploration.hpp"

#include <algorithm>

namespace lidar_active_slam::mapping {

ExplorationStats computeExploration(const OccupancyGrid2D& grid, double explorable_area) {
  ExplorationStats stats;
  stats.explored_area = grid.knownArea();
  stats.explorable_area = explorable_area > 0.0 ? explorable_area : 0.0;
  const double cell_area = grid.resolution() * grid.resolution();
  if (explorable_area > 0.0) {
    stats.explored_ratio = std::clamp(stats.explored_area / explorable_area, 0.0, 1.0);
    stats.entropy = std::max(0.0, explorable_area / cell_area - grid.informationBits());
  } else {
    stats.entropy = -grid.informationBits();
  }
  return stats;
}

}  // namespace lidar_active_slam::mapping
