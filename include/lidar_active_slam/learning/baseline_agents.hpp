#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "lidar_active_slam/learning/trainer.hpp"
#include "lidar_active_slam/nn/dual_branch_network.hpp"

namespace lidar_active_slam::learning {

/// Uniformly random actions on the 9 x 9 grid (the lower bound of Table III-style comparisons).
class RandomAgent : public Teacher {
 public:
  explicit RandomAgent(std::uint64_t seed) : rng_(seed) {}
  void reset(const ExplorationEnv&) override {}
  std::pair<int, int> act(ExplorationEnv& env) override;

 private:
  std::mt19937_64 rng_;
};

/// A reactive wall avoider on the depth image: for every angular action the clearance (nearest
/// return of the beams at and above the horizon) around the heading it turns to in one second,
/// the clearest one (the straightest on ties), as fast as a third of that clearance allows.
class ReactiveAgent : public Teacher {
 public:
  void reset(const ExplorationEnv&) override {}
  std::pair<int, int> act(ExplorationEnv& env) override;
};

/// The trained policy as it acts on the robot: mean weights (no noise), argmax linear action,
/// beta-consistency on the angular one (policy_node's default beta 0.05).
class GreedyPolicyAgent : public Teacher {
 public:
  /// Throws std::invalid_argument / nn::WeightFileError for a card or weights that do not load.
  /// `action_mask`: act with the environment's safety action mask (ExplorationEnv::actionMask);
  /// unset: as the card says (`action_mask`).
  GreedyPolicyAgent(const std::string& model_card, double beta,
                    std::optional<bool> action_mask = std::nullopt);
  /// Acts with fresh NoisyNet noise each decision from this seed (as policy_node's `noisy`)
  /// instead of the mean weights.
  void setNoise(std::uint64_t seed);
  void reset(const ExplorationEnv&) override { previous_ = -1; }
  std::pair<int, int> act(ExplorationEnv& env) override;
  const nn::ModelCard& card() const { return network_->card(); }
  bool masked() const { return masked_; }
  /// Decisions the mask changed, and those where it allowed nothing (the stop action).
  long maskedDecisions() const { return masked_decisions_; }
  long allMaskedDecisions() const { return all_masked_decisions_; }
  /// Writes a CSV row per decision to `out` (nullptr: none): the header once with
  /// writeTraceHeader, then step, time, pose, speed, unmasked and taken action indices, how the
  /// choice was changed, and how many actions the mask allowed. For diagnosing stalls.
  void setTrace(std::ostream* out, int run) {
    trace_ = out;
    trace_run_ = run;
  }
  static void writeTraceHeader(std::ostream& out);

 private:
  std::ostream* trace_ = nullptr;
  int trace_run_ = 0;
  std::unique_ptr<nn::DualBranchQNetwork> network_;
  double beta_;
  bool noisy_ = false;
  std::mt19937_64 noise_rng_;
  bool masked_ = false;
  int previous_ = -1;
  long masked_decisions_ = 0;
  long all_masked_decisions_ = 0;
};

/// The horizontal distance (m) of the nearest return within +-half_angle of straight ahead that is
/// not ground (higher than ground_clearance above the floor), in a depth image whose rows span
/// highest (row 0) .. lowest elevation (rad) from a sensor mount_height above the floor; infinity
/// when none. Where an agent is when it collides: did the image show what it hit?
double nearestObstacleAhead(const encoding::DepthImage& image, double lowest, double highest,
                            double mount_height, double half_angle, double ground_clearance = 0.05);

/// One evaluation run (Table III's columns).
struct AgentRun {
  bool success = false;  ///< rho > 0.9 without a collision
  bool collision = false;
  double time = 0.0;         ///< s of sim time at the end (to rho > 0.9 on a success)
  double path_length = 0.0;  ///< m
  double explored_area = 0.0;
  double explored_ratio = 0.0;
  double extrinsic_return = 0.0;
  int steps = 0;
  // Where a run ended in a collision: what, how fast, and what the depth image showed.
  std::string collided_with;       ///< the obstacle's name ("" without a collision)
  double collision_command = 0.0;  ///< m/s commanded in the colliding step
  double collision_speed = 0.0;    ///< m/s driven when it was chosen (the step before)
  double collision_turn = 0.0;     ///< rad/s commanded in the colliding step
  double nearest_ahead = 0.0;      ///< m, nearestObstacleAhead (+-45 deg) when it chose that step
  double nearest_ahead_1s = 0.0;   ///< m, the same 10 steps (1 s) earlier
  double nearest_around = 0.0;     ///< m, the same all around (+-180 deg) when it chose that step
};

/// Runs `agent` on `env` (already reset) until the episode ends.
AgentRun runAgent(ExplorationEnv* env, Teacher* agent);

}  // namespace lidar_active_slam::learning
