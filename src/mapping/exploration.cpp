#include "lidar_active_slam/mapping/exploration.hpp"

#include <algorithm>

namespace lidar_active_slam::mapping {

ExplorationStats computeExploration(const OccupancyGrid2D& grid, double explorable_area) {
  ExplorationStats stats;
  const double cell_area = grid.resolution() * grid.resolution();
  if (const ExplorableRegion* region = grid.explorableRegion()) {
    const auto known = static_cast<double>(grid.knownExplorableCells());
    const auto cells = static_cast<double>(region->count);
    stats.explored_area = known * cell_area;
    stats.explorable_area = cells * cell_area;
    stats.explored_ratio = cells > 0.0 ? known / cells : 0.0;
    stats.entropy = cells - known;
  } else {
    const auto known = static_cast<double>(grid.knownCells());
    stats.explored_area = known * cell_area;
    stats.explorable_area = explorable_area > 0.0 ? explorable_area : 0.0;
    if (explorable_area > 0.0) {
      stats.explored_ratio = std::clamp(stats.explored_area / explorable_area, 0.0, 1.0);
      stats.entropy = std::max(0.0, explorable_area / cell_area - known);
    } else {
      stats.entropy = -known;
    }
  }
  stats.unknown_area = stats.entropy * cell_area;
  return stats;
}

}  // namespace lidar_active_slam::mapping
