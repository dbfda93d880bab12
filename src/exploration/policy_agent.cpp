#include "lidar_active_slam/exploration/policy_agent.hpp"

namespace lidar_active_slam::exploration {

namespace {

policy::PolicyConfig policyConfig(const std::string& card) {
  policy::PolicyConfig config;
  config.model_card = card;
  return config;
}

}  // namespace

PolicyAgent::PolicyAgent(const std::string& model_card)
    : policy_(policyConfig(model_card)), encoder_(encoding::DepthImageConfig{}) {}

void PolicyAgent::reset(const HeadlessExploration& /*env*/) { policy_.reset(); }

sim::Twist2 PolicyAgent::decide(const HeadlessExploration& env, const ExplorationStep& step) {
  encoder_.encode(*step.scan, &depth_);
  frame_.height = depth_.height;
  frame_.width = depth_.width;
  frame_.values = depth_.range;
  policy_.observations().depth.push(frame_);
  mapping::RobotPose robot;
  robot.x = step.estimate.x;
  robot.y = step.estimate.y;
  robot.yaw = step.estimate.yaw;
  env.mapper().localMap(robot, &local_map_);
  frame_.height = local_map_.size;
  frame_.width = local_map_.size;
  frame_.values = local_map_.cells;
  policy_.observations().map.push(frame_);
  const policy::Decision d = policy_.decide();
  if (!d.ok) return sim::Twist2{};  // never drive blind
  return sim::Twist2{d.linear_velocity, d.angular_velocity};
}

}  // namespace lidar_active_slam::exploration
