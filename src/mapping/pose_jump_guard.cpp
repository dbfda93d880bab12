#include "lidar_active_slam/mapping/pose_jump_guard.hpp"

#include <cmath>
#include <sstream>

#include "lidar_active_slam/common/config_error.hpp"

namespace lidar_active_slam::mapping {

std::string PoseJumpConfig::validate() const {
  if (!std::isfinite(max_translation) || max_translation <= 0.0) {
    return common::badValue("max_pose_jump", max_translation, "must be > 0 m");
  } else if (!std::isfinite(max_rotation) || max_rotation <= 0.0) {
    return common::badValue("max_pose_rotation_jump", max_rotation, "must be > 0 rad");
  } else if (confirm_scans < 1 || confirm_scans > 1000) {
    return common::badValue("pose_jump_confirm_scans", confirm_scans, "must be in [1, 1000]");
  }
  return "";
}

bool PoseJumpGuard::isJump(const RobotPose& from, const RobotPose& to) const {
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  const double dz = to.z - from.z;
  const double turn = std::remainder(to.yaw - from.yaw, 2.0 * M_PI);
  return std::sqrt(dx * dx + dy * dy + dz * dz) > config_.max_translation ||
         std::fabs(turn) > config_.max_rotation;
}

PoseJumpGuard::Verdict PoseJumpGuard::check(const RobotPose& pose) {
  if (!has_last_ || !isJump(last_, pose)) {
    has_last_ = true;
    last_ = pose;
    candidates_ = 0;
    return Verdict::kAccepted;
  }
  candidates_ = candidates_ > 0 && !isJump(candidate_, pose) ? candidates_ + 1 : 1;
  candidate_ = pose;
  if (candidates_ <= config_.confirm_scans) return Verdict::kJumpRefused;
  last_ = pose;
  candidates_ = 0;
  return Verdict::kRelocalised;
}

}  // namespace lidar_active_slam::mapping
