#pragma once

#include "lidar_active_slam/mapping/occupancy_grid.hpp"

namespace lidar_active_slam::mapping {

/// How far exploration has come (paper eq. 12-13).
struct ExplorationStats {
  double explored_area = 0.0;    ///< m^2 of known (free or occupied) cells
  double explorable_area = 0.0;  ///< m^2 the world offers
  double explored_ratio = 0.0;   ///< rho = explored / explorable, clamped to [0, 1]
  double entropy = 0.0;          ///< H(m) in bits, >= 0
};

/// H(m) = sum over the cells of the explorable area of the binary entropy in bits (eq. 12): a
/// never-observed cell counts 1, so H = explorable cells - the grid's information sum. Cells
/// observed outside the explorable area would drive this below zero; it is clamped at 0.
/// An explorable_area <= 0 (unknown) gives rho = 0 and H = -information (still a valid reward
/// difference, since eq. 14 only uses H(m_{t-1}) - H(m_t)).
ExplorationStats computeExploration(const OccupancyGrid2D& grid, double explorable_area);

}  // namespace lidar_active_slam::mapping
