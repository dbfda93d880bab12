#include "lidar_active_slam/exploration/stall_watch.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::exploration {

std::string StallFallbackConfig::validate() const {
  if (!(window > 0.0) || !std::isfinite(window)) {
    return common::badValue("window", window, "must be > 0 s");
  }
  if (!(distance > 0.0) || !std::isfinite(distance)) {
    return common::badValue("distance", distance, "must be > 0 m");
  }
  if (!(takeover > 0.0) || !std::isfinite(takeover)) {
    return common::badValue("takeover", takeover, "must be > 0 s");
  }
  return "";
}

StallWatch::StallWatch(const StallFallbackConfig& config) : config_(config) {
  const std::string why = config_.validate();
  if (!why.empty()) throw std::invalid_argument("stall fallback: " + why);
}

void StallWatch::reset() {
  anchor_time_ = -1.0;
  takeover_until_ = -1.0;
  last_update_ = -std::numeric_limits<double>::infinity();
}

bool StallWatch::update(double now, double x, double y) {
  if (!config_.enabled) return false;
  // Time going back (a simulator reset, a bag loop) starts the clock afresh.
  if (now < last_update_) reset();
  last_update_ = now;
  if (now < takeover_until_) return true;
  if (takeover_until_ >= 0.0 || anchor_time_ < 0.0 ||
      std::hypot(x - anchor_x_, y - anchor_y_) > config_.distance) {
    // A takeover just ended, a new episode, or progress: the stall clock starts again here.
    takeover_until_ = -1.0;
    anchor_x_ = x;
    anchor_y_ = y;
    anchor_time_ = now;
    return false;
  }
  if (now - anchor_time_ < config_.window) return false;
  takeover_until_ = now + config_.takeover;
  ++takeovers_;
  return true;
}

}  // namespace lidar_active_slam::exploration
