#pragma once

#include <algorithm>
#include <cmath>

namespace lidar_active_slam::common {

constexpr float kPiF = 3.14159265358979323846F;

/// atan2 to within 3e-7 rad, branch-free so that loops over points vectorise. It uses the
/// polynomial of Abramowitz & Stegun 4.4.49 for atan on [0, 1] (|error| <= 2e-8) after folding
/// the plane into the first octant. Returns 0 for (0, 0), as std::atan2 does.
inline float fastAtan2(float y, float x) {
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const float hi = std::max(ax, ay);
  const float lo = std::min(ax, ay);
  // For (0, 0) lo is 0 too, so the floor on the divisor gives atan 0 without a branch.
  const float a = lo / std::max(hi, 1e-30F);
  const float s = a * a;
  float p = 0.0028662257F;
  p = p * s - 0.0161657367F;
  p = p * s + 0.0429096138F;
  p = p * s - 0.0752896400F;
  p = p * s + 0.1065626393F;
  p = p * s - 0.1420889944F;
  p = p * s + 0.1999355085F;
  p = p * s - 0.3333314528F;
  float r = a + a * s * p;
  r = ay > ax ? 0.5F * kPiF - r : r;
  r = x < 0.0F ? kPiF - r : r;
  return y < 0.0F ? -r : r;
}

}  // namespace lidar_active_slam::common
