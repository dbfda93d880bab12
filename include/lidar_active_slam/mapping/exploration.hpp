#pragma once

#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::mapping {

/// How far exploration has come (paper eq. 12-13).
struct ExplorationStats {
  double explored_area = 0.0;    ///< m^2 of known cells counted by rho (see computeExploration)
  double explorable_area = 0.0;  ///< m^2 the world offers
  double explored_ratio = 0.0;   ///< rho = explored / explorable, in [0, 1]
  double entropy = 0.0;          ///< H(m), eq. 12 with three states: unknown explorable cells
  double unknown_area = 0.0;     ///< the same in m^2 (the unit of the reward, see ExplorationEnv)
};

/// rho and the three-state H(m) of eq. 12, where an unknown cell (p = 0.5) holds one unit and a
/// known (free or occupied) one none, so a cell's whole credit comes with the scan that makes it
/// known. With an explorable region on the grid both sides of rho count the same kind of area:
/// known cells inside the region over the region's cells, and H(m) is the region's unknown cells.
/// Without one (the real robot, which has only an area figure), known cells anywhere are counted
/// against explorable_area, H(m) = explorable cells - known cells clamped at 0, and an
/// explorable_area <= 0 (unknown) gives rho = 0 and H = -known cells (still a valid eq. 14
/// difference).
ExplorationStats computeExploration(const OccupancyGrid2D& grid, double explorable_area);

}  // namespace lidar_active_slam::mapping
