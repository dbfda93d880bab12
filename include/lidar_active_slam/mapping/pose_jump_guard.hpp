#pragma once

#include <string>

#include "lidar_active_slam/mapping/local_map.hpp"

namespace lidar_active_slam::mapping {

/// When a pose is a jump rather than motion (between two consecutive scans).
struct PoseJumpConfig {
  double max_translation = 2.0;  ///< m between consecutive scans (20 m/s at 10 Hz)
  double max_rotation = 1.0;     ///< rad between consecutive scans
  int confirm_scans = 3;         ///< consistent scans after a jump that make it a re-localisation
  std::string validate() const;
};

/// Keeps one bad odometry estimate out of the map: a scan whose pose jumped from the last accepted
/// one is refused, unless `confirm_scans` consecutive scans agree with the new place, in which case
/// the odometry re-localised and the map follows it from there.
class PoseJumpGuard {
 public:
  enum class Verdict { kAccepted, kJumpRefused, kRelocalised };

  explicit PoseJumpGuard(const PoseJumpConfig& config) : config_(config) {}
  Verdict check(const RobotPose& pose);
  void reset() { has_last_ = false, candidates_ = 0; }

 private:
  bool isJump(const RobotPose& from, const RobotPose& to) const;

  PoseJumpConfig config_;
  bool has_last_ = false;
  RobotPose last_;
  RobotPose candidate_;
  int candidates_ = 0;
};

}  // namespace lidar_active_slam::mapping
