#include "lidar_active_slam/sim/grid_visibility.hpp"

#include <cmath>
#include <limits>

namespace lidar_active_slam::sim {

void markVisibleCells(const std::vector<std::int8_t>& blocked, int width, int height, double x,
                      double y, double range_cells, int rays, std::vector<std::uint8_t>* visible) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (int k = 0; k < rays; ++k) {
    const double angle = 2.0 * M_PI * k / rays;
    const double dx = std::cos(angle);
    const double dy = std::sin(angle);
    int c = static_cast<int>(std::floor(x));
    int r = static_cast<int>(std::floor(y));
    const int step_c = dx > 0 ? 1 : -1;
    const int step_r = dy > 0 ? 1 : -1;
    // Ray length to the next vertical / horizontal cell boundary, and per cell crossed.
    const double delta_c = std::fabs(dx) > 1e-12 ? std::fabs(1.0 / dx) : kInfinity;
    const double delta_r = std::fabs(dy) > 1e-12 ? std::fabs(1.0 / dy) : kInfinity;
    double next_c = std::fabs(dx) > 1e-12 ? ((dx > 0 ? c + 1 - x : x - c) * delta_c) : kInfinity;
    double next_r = std::fabs(dy) > 1e-12 ? ((dy > 0 ? r + 1 - y : y - r) * delta_r) : kInfinity;
    double travelled = 0.0;
    while (c >= 0 && r >= 0 && c < width && r < height && travelled <= range_cells) {
      const std::size_t i = static_cast<std::size_t>(r) * width + c;
      (*visible)[i] = 1;
      if (blocked[i] != 0) break;
      if (next_c < next_r) {
        travelled = next_c;
        next_c += delta_c;
        c += step_c;
      } else {
        travelled = next_r;
        next_r += delta_r;
        r += step_r;
      }
    }
  }
}

}  // namespace lidar_active_slam::sim
