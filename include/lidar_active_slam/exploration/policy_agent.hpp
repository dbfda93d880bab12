#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lidar_active_slam/encoding/depth_image_encoder.hpp"
#include "lidar_active_slam/exploration/action_mask.hpp"
#include "lidar_active_slam/exploration/frontier_guide.hpp"
#include "lidar_active_slam/exploration/headless_exploration.hpp"
#include "lidar_active_slam/exploration/stall_watch.hpp"
#include "lidar_active_slam/mapping/local_map.hpp"
#include "lidar_active_slam/policy/policy.hpp"

namespace lidar_active_slam::exploration {

/// The D3QN policy as an evaluation agent: the scan's depth image and the mapper's local map go
/// into its stacks, one decision per step (what policy_node does on ROS).
class PolicyAgent : public ExplorationAgent {
 public:
  /// Throws std::invalid_argument for a model card (and weights beside it) that do not load.
  /// `action_mask`: act with the safety action mask (ActionMasker on the mapper's grid and the
  /// step's scan, as ExplorationEnv::actionMask); unset: as the card says.
  /// `people_guard` (beyond the paper): the guide's people layer over every command
  /// (FrontierExplorer::guardAgainstPeople: slow near walking people, step out of their way); a
  /// card without a guide gets a FrontierGuide for it. `stall_fallback`: see StallFallbackConfig
  /// (throws std::invalid_argument when it does not validate).
  explicit PolicyAgent(const std::string& model_card,
                       std::optional<bool> action_mask = std::nullopt,
                       const ActionMaskConfig& mask_config = ActionMaskConfig{},
                       bool people_guard = false,
                       const StallFallbackConfig& stall_fallback = StallFallbackConfig{});
  /// Decisions the mask changed, and those where it allowed nothing.
  long maskedDecisions() const { return masked_decisions_; }
  long allMaskedDecisions() const { return all_masked_decisions_; }
  /// Decisions the people guard replaced (a dodge) or slowed.
  long dodgedDecisions() const { return dodged_decisions_; }
  long slowedDecisions() const { return slowed_decisions_; }
  bool peopleGuard() const { return people_guard_; }
  /// Decisions the explorer drove (the stall fallback), and how often it took over.
  long fallbackDecisions() const { return fallback_decisions_; }
  long fallbackTakeovers() const { return stall_.takeovers(); }
  void reset(const HeadlessExploration& env) override;
  sim::Twist2 decide(const HeadlessExploration& env, const ExplorationStep& step) override;

 private:
  policy::Policy policy_;
  encoding::DepthImageEncoder encoder_;
  encoding::DepthImage depth_;
  mapping::LocalMap local_map_;
  policy::Frame frame_;
  bool masked_ = false;
  ActionMasker masker_;
  std::unique_ptr<FrontierGuide> guide_;  ///< for a guided card or the people guard
  std::vector<float> mask_points_;
  long masked_decisions_ = 0;
  long all_masked_decisions_ = 0;
  bool people_guard_ = false;
  long dodged_decisions_ = 0;
  long slowed_decisions_ = 0;
  bool stall_fallback_ = false;
  StallWatch stall_;
  long fallback_decisions_ = 0;
};

}  // namespace lidar_active_slam::exploration
