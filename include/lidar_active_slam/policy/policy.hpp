#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/policy/observation_stack.hpp"

namespace lidar_active_slam::policy {

/// The policy's settings; defaults are the paper's deployment values.
struct PolicyConfig {
  std::string model_card;  ///< YAML model card path (required)
  std::string weights;     ///< safetensors path; empty: the card's `weights` beside it
  double beta = 0.05;      ///< eq. 7 threshold, the end of the training schedule
  bool noisy = false;      ///< act with fresh NoisyNet noise each decision
  int noise_seed = 1;      ///< seed of that noise
  /// m/s; 0 (the default): no cap, the card's full action table is executed. A positive value is
  /// an explicit safety cap (e.g. 0.8 among people): actions above it are executed at the cap,
  /// and the decision reports both the chosen and the executed velocity.
  double max_linear_speed = 0.0;
  std::string linear_precision = "fp32";  ///< fp32 | int8 storage of the branches' Linear layers

  /// Empty, or a sentence naming the bad field and its value.
  std::string validate() const;
};

/// One decision of the policy (eq. 3 and 7).
struct Decision {
  bool ok = false;
  std::string reason;  ///< why there is no decision when !ok
  nn::QValues q;
  int linear_index = 0;
  int angular_index = 0;
  double chosen_linear_velocity = 0.0;  ///< m/s, the action table's value at linear_index
  double linear_velocity = 0.0;         ///< m/s executed: the chosen one, capped when a cap is set
  double angular_velocity = 0.0;        ///< rad/s (chosen and executed)
  bool speed_capped = false;            ///< the cap lowered the chosen linear velocity
  bool kept_previous_turn = false;
  bool masked = false;      ///< the safety action mask changed the choice
  bool all_masked = false;  ///< the mask allowed nothing: the stop action was taken
  double inference_ms = 0.0;
};

/// The dual-branch D3QN policy: model card + weights, the observation stacks, the action tables,
/// beta-consistency over the previous turn. Construction refuses (throws) a bad model with the
/// reason: an unreadable or inconsistent card, weights that do not match it, NaN weights.
class Policy {
 public:
  explicit Policy(const PolicyConfig& config);

  ObservationStack& observations() { return observations_; }
  /// Decides from the current stacks; never throws. `allowed`: the safety action mask
  /// (exploration::ActionMasker, linear-major), or empty for none; a mask of the wrong size
  /// gives no decision.
  Decision decide(const std::vector<std::uint8_t>& allowed = {});
  /// The action taken when the mask allows nothing: the slowest linear action, the smallest turn.
  int stopLinearIndex() const { return stop_linear_; }
  int stopAngularIndex() const { return stop_angular_; }
  /// Forgets the stacks and the previous turn (after an input gap).
  void reset();

  const nn::ModelCard& card() const { return network_.card(); }
  nn::DualBranchQNetwork& network() { return network_; }

 private:
  PolicyConfig config_;
  nn::DualBranchQNetwork network_;
  ObservationStack observations_;
  std::mt19937_64 noise_rng_;
  int previous_angular_ = -1;
  int stop_linear_ = 0;
  int stop_angular_ = 0;
};

}  // namespace lidar_active_slam::policy
