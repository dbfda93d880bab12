#include "lidar_active_slam/exploration/policy_agent.hpp"

#include <cmath>

namespace lidar_active_slam::exploration {

namespace {

policy::PolicyConfig policyConfig(const std::string& card) {
  policy::PolicyConfig config;
  config.model_card = card;
  return config;
}

}  // namespace

PolicyAgent::PolicyAgent(const std::string& model_card, std::optional<bool> action_mask,
                         const ActionMaskConfig& mask_config, bool people_guard,
                         const StallFallbackConfig& stall_fallback)
    : policy_(policyConfig(model_card)),
      encoder_(encoding::DepthImageConfig{}),
      masked_(action_mask.value_or(policy_.card().action_mask)),
      masker_(mask_config, policy_.card().linear_actions, policy_.card().angular_actions),
      people_guard_(people_guard),
      stall_fallback_(stall_fallback.enabled),
      stall_(stall_fallback) {
  masker_.relaxWhenTrapped(policy_.card().anti_stall);
  if (policy_.card().guided() || people_guard_ || stall_fallback_) {
    guide_ = std::make_unique<FrontierGuide>(FrontierExplorerConfig{});
  }
}

void PolicyAgent::reset(const HeadlessExploration& /*env*/) {
  policy_.reset();
  masker_.forgetReturns();
  if (guide_) guide_->reset();
  stall_.reset();
}

sim::Twist2 PolicyAgent::decide(const HeadlessExploration& env, const ExplorationStep& step) {
  const Pose2D at{step.estimate.x, step.estimate.y, step.estimate.yaw};
  if (guide_) {
    std::vector<Point2> obstacles;
    if (step.scan != nullptr) {
      const Eigen::Vector3d& mount = env.simConfig().lidar.mount_xyz;
      obstacles = scanObstacles(step.scan->points, mount.x(), mount.y(), mount.z(),
                                guide_->explorer().config());
    }
    guide_->update(step.time, at, env.mapper().grid(), &step.changed, obstacles);
  }
  encoder_.encode(*step.scan, &depth_);
  if (guide_ && policy_.card().depth_input.guide == "frontier_bearing") {
    const Eigen::Vector3d& mount = env.simConfig().lidar.mount_xyz;
    const double c = std::cos(at.yaw);
    const double s = std::sin(at.yaw);
    guide_->drawBearing(
        Pose2D{at.x + c * mount.x() - s * mount.y(), at.y + s * mount.x() + c * mount.y(), at.yaw},
        static_cast<float>(-policy_.card().depth_input.normalisation.divide_by), depth_.width,
        depth_.range.data());
  }
  frame_.height = depth_.height;
  frame_.width = depth_.width;
  frame_.values = depth_.range;
  policy_.observations().depth.push(frame_);
  mapping::RobotPose robot;
  robot.x = step.estimate.x;
  robot.y = step.estimate.y;
  robot.yaw = step.estimate.yaw;
  env.mapper().localMap(robot, &local_map_);
  if (guide_ && policy_.card().map_input.guide == "frontier_path") {
    guide_->draw(at, local_map_.size / policy_.card().map_input.height, &local_map_);
  }
  frame_.height = local_map_.size;
  frame_.width = local_map_.size;
  frame_.values = local_map_.cells;
  policy_.observations().map.push(frame_);
  std::vector<std::uint8_t> allowed;
  if (masked_) {
    mask_points_.clear();
    if (step.scan != nullptr) {
      const Eigen::Vector3d& mount = env.simConfig().lidar.mount_xyz;
      appendObstaclePoints(step.scan->points, masker_.config().filter, mount.x(), mount.y(),
                           mount.z(), &mask_points_);
    }
    // Into the world frame, remembered as ExplorationEnv does.
    const double c = std::cos(step.pose.yaw);
    const double s = std::sin(step.pose.yaw);
    for (std::size_t i = 0; i + 1 < mask_points_.size(); i += 2) {
      const double bx = mask_points_[i];
      const double by = mask_points_[i + 1];
      mask_points_[i] = static_cast<float>(step.pose.x + c * bx - s * by);
      mask_points_[i + 1] = static_cast<float>(step.pose.y + s * bx + c * by);
    }
    masker_.rememberReturns(mask_points_);
    masker_.setObstacles(env.mapper().grid(), step.pose.x, step.pose.y, step.pose.yaw, {});
    allowed = masker_.allowed(std::abs(step.twist.linear));
  }
  const policy::Decision d = policy_.decide(allowed);
  masked_decisions_ += d.masked ? 1 : 0;
  all_masked_decisions_ += d.all_masked ? 1 : 0;
  if (!d.ok) return sim::Twist2{};  // never drive blind
  if (stall_.update(step.time, step.estimate.x, step.estimate.y)) {
    // The explorer's own command, its people layer already in it.
    ++fallback_decisions_;
    return sim::Twist2{guide_->decision().linear, guide_->decision().angular};
  }
  if (!people_guard_) return sim::Twist2{d.linear_velocity, d.angular_velocity};
  const DodgeCommand guarded =
      guide_->explorer().guardAgainstPeople(d.linear_velocity, d.angular_velocity, at);
  if (guarded.dodged) {
    ++dodged_decisions_;
  } else if (guarded.linear != d.linear_velocity) {
    ++slowed_decisions_;
  }
  return sim::Twist2{guarded.linear, guarded.angular};
}

}  // namespace lidar_active_slam::exploration
