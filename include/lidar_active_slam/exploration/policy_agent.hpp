#pragma once

#include <string>

#include "lidar_active_slam/encoding/depth_image_encoder.hpp"
#include "lidar_active_slam/exploration/headless_exploration.hpp"
#include "lidar_active_slam/mapping/local_map.hpp"
#include "lidar_active_slam/policy/policy.hpp"

namespace lidar_active_slam::exploration {

/// The D3QN policy as an evaluation agent: the scan's depth image and the mapper's local map go
/// into its stacks, one decision per step (what policy_node does on ROS).
class PolicyAgent : public ExplorationAgent {
 public:
  /// Throws std::invalid_argument for a model card (and weights beside it) that do not load.
  explicit PolicyAgent(const std::string& model_card);
  void reset(const HeadlessExploration& env) override;
  sim::Twist2 decide(const HeadlessExploration& env, const ExplorationStep& step) override;

 private:
  policy::Policy policy_;
  encoding::DepthImageEncoder encoder_;
  encoding::DepthImage depth_;
  mapping::LocalMap local_map_;
  policy::Frame frame_;
};

}  // namespace lidar_active_slam::exploration
