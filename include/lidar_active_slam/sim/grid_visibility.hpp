#pragma once

#include <cstdint>
#include <vector>

namespace lidar_active_slam::sim {

/// Marks in *visible the cells of a row-major grid that a planar range sensor at cell coordinates
/// (x, y) sees: `rays` rays evenly spread over 360 deg, each walked cell by cell (Amanatides-Woo)
/// up to range_cells and stopped by the first cell with blocked[i] != 0 (which it marks too).
void markVisibleCells(const std::vector<std::int8_t>& blocked, int width, int height, double x,
                      double y, double range_cells, int rays, std::vector<std::uint8_t>* visible);

}  // namespace lidar_active_slam::sim
