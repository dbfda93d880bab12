#pragma once

#include <limits>
#include <string>

namespace lidar_active_slam::exploration {

/// The explorer taking over from a policy that has stalled (beyond the paper): when the robot has
/// not moved `distance` m from where it was for `window` s (turning on the spot, a trap, a
/// standstill), the guide's own decision drives for `takeover` s, then the policy again.
struct StallFallbackConfig {
  bool enabled = false;
  double window = 15.0;    ///< s
  double distance = 0.5;   ///< m
  double takeover = 10.0;  ///< s
  /// Empty when usable, else "field = value: rule".
  std::string validate() const;
};

/// The stall clock of StallFallbackConfig: update() once per decision with the robot's position
/// says whether the explorer drives this decision.
class StallWatch {
 public:
  /// Throws std::invalid_argument when config.validate() complains.
  explicit StallWatch(const StallFallbackConfig& config);
  /// A time before the previous update's (a simulator reset, a bag loop) starts afresh.
  bool update(double now, double x, double y);
  /// A new episode: the clock starts at the next update.
  void reset();
  long takeovers() const { return takeovers_; }

 private:
  StallFallbackConfig config_;
  double anchor_x_ = 0.0;
  double anchor_y_ = 0.0;
  double anchor_time_ = -1.0;     ///< s; < 0: set at the next update
  double takeover_until_ = -1.0;  ///< s
  double last_update_ = -std::numeric_limits<double>::infinity();
  long takeovers_ = 0;
};

}  // namespace lidar_active_slam::exploration
