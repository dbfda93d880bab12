#include "lidar_active_slam/mapping/cell_entropy.hpp"

#include <algorithm>
#include <cmath>

namespace lidar_active_slam::mapping {

double binaryEntropyBits(double probability) {
  const double p = std::clamp(probability, 0.0, 1.0);
  double h = 0.0;
  if (p > 0.0) h -= p * std::log2(p);
  if (p < 1.0) h -= (1.0 - p) * std::log2(1.0 - p);
  return h;
}

CellInformationTable::CellInformationTable(float min_log_odds, float max_log_odds, int samples)
    : min_(std::min(min_log_odds, 0.0F)) {
  const float max = std::max(max_log_odds, 0.0F);
  const int n = std::max(samples, 2);
  const float step = (max - min_) / static_cast<float>(n - 1);
  inverse_step_ = step > 0.0F ? 1.0F / step : 0.0F;
  last_ = static_cast<float>(n - 1);
  table_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double l = static_cast<double>(min_) + static_cast<double>(step) * i;
    table_[static_cast<std::size_t>(i)] = 1.0 - binaryEntropyBits(1.0 / (1.0 + std::exp(-l)));
  }
}

}  // namespace lidar_active_slam::mapping
