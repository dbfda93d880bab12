#pragma once

#include <cstdint>
#include <vector>

namespace lidar_active_slam::mapping {

/// Binary entropy of one cell in bits (paper eq. 12): -p log2 p - (1 - p) log2 (1 - p). An unknown
/// cell (p = 0.5) carries one unit, a fully known one (p = 0 or 1) none.
double binaryEntropyBits(double probability);

/// The information one cell holds, 1 - H(cell), in fixed point (kInformationOne = one bit), looked
/// up from its log-odds. Integers make the incrementally maintained map sum exactly equal to a full
/// recomputation however many updates it has seen; the table (linear interpolation over the clamp
/// range) keeps the per-cell cost to a few nanoseconds instead of an exp and two logs.
class CellInformationTable {
 public:
  static constexpr std::int64_t kInformationOne = std::int64_t{1} << 30;

  CellInformationTable(float min_log_odds, float max_log_odds, int samples = 4096);

  /// Fixed-point 1 - H(p(log_odds)); log_odds outside the table range are clamped to it.
  std::int64_t information(float log_odds) const {
    if (log_odds == 0.0F) return 0;  // never observed: exactly nothing known
    float position = (log_odds - min_) * inverse_step_;
    position = position < 0.0F ? 0.0F : position;
    position = position > last_ ? last_ : position;
    const auto index = static_cast<int>(position);
    const int next = index + 1 < static_cast<int>(table_.size()) ? index + 1 : index;
    const double fraction = static_cast<double>(position) - index;
    const double value = table_[index] + fraction * (table_[next] - table_[index]);
    return static_cast<std::int64_t>(value * static_cast<double>(kInformationOne) + 0.5);
  }

 private:
  float min_;
  float inverse_step_;
  float last_;
  std::vector<double> table_;  ///< 1 - H at evenly spaced log-odds
};

}  // namespace lidar_active_slam::mapping
