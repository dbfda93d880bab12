#pragma once

#include <cmath>
#include <cstdint>

namespace lidar_active_slam::mapping {

/// floor() to int for |value| < 2^31, without the libm call x86-64 makes for std::floor when
/// SSE4.1 is not assumed; the same value std::floor gives.
inline std::int32_t floorToInt(double value) {
  const auto truncated = static_cast<std::int32_t>(value);
  return truncated - static_cast<std::int32_t>(value < truncated);
}

/// The cells a 2D free-space ray crosses, as a digital line through the real segment (not from
/// cell centre to cell centre, which makes all rays that end in one cell identical and leaves
/// gaps in a fan of rays): the start and end cells, plus one cell per column of the major axis in
/// between, taken where the segment crosses the column's centre. Coordinates are in cells relative
/// to the sensor's cell. The minor coordinate is fixed point (32 fractional bits), so a loop that
/// adds `slope` and one that multiplies it give the same cells exactly.
struct RayLine {
  static constexpr int kFractionBits = 32;
  std::int32_t start_x = 0, start_y = 0, end_x = 0, end_y = 0;
  bool x_major = true;
  int step = 1;            ///< +-1 along the major axis
  std::int32_t first = 0;  ///< major coordinate of the first intermediate column
  int columns = 0;         ///< intermediate columns (may be 0)
  std::int64_t minor = 0;  ///< minor coordinate at the first column's centre, fixed point
  std::int64_t slope = 0;  ///< minor change per column, fixed point

  RayLine(double x0, double y0, double x1, double y1) {
    start_x = floorToInt(x0);
    start_y = floorToInt(y0);
    end_x = floorToInt(x1);
    end_y = floorToInt(y1);
    const double dx = x1 - x0;
    const double dy = y1 - y0;
    x_major = std::fabs(dx) >= std::fabs(dy);
    const double major0 = x_major ? x0 : y0;
    const double minor0 = x_major ? y0 : x0;
    const double major_delta = x_major ? dx : dy;
    const double minor_delta = x_major ? dy : dx;
    const std::int32_t major_start = x_major ? start_x : start_y;
    const std::int32_t major_end = x_major ? end_x : end_y;
    step = major_end < major_start ? -1 : 1;
    const int span = (major_end - major_start) * step;
    columns = span > 1 ? span - 1 : 0;
    if (columns == 0) return;
    first = major_start + step;
    const double gradient = minor_delta / major_delta;
    const double scale = static_cast<double>(std::int64_t{1} << kFractionBits);
    minor = std::llround((minor0 + (first + 0.5 - major0) * gradient) * scale);
    slope = std::llround(gradient * step * scale);
  }
  static std::int32_t cellOf(std::int64_t fixed) {
    return static_cast<std::int32_t>(fixed >> kFractionBits);
  }
};

}  // namespace lidar_active_slam::mapping
