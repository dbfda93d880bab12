#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "lidar_active_slam/exploration/frontier_explorer.hpp"
#include "lidar_active_slam/exploration/planning_grid.hpp"
#include "lidar_active_slam/learning/trainer.hpp"

namespace lidar_active_slam::learning {

/// The index of the table value nearest to `value` (the first one on ties).
int nearestAction(const std::vector<double>& table, double value);

/// The nearest-frontier explorer (the same FrontierExplorer as frontier_node and evaluate) as a
/// demonstrator on ExplorationEnv: its velocity command each step, converted to the nearest
/// entries of the card's 9 x 9 action grid (linear actions start at 0.1 m/s, so its turns on the
/// spot become slow forward turns).
class FrontierTeacher : public Teacher {
 public:
  explicit FrontierTeacher(const exploration::FrontierExplorerConfig& config = {});
  void reset(const ExplorationEnv& env) override;
  std::pair<int, int> act(ExplorationEnv& env) override;
  /// Advice only while the explorer follows a path to a frontier driving forwards: its stops
  /// (blocked, idle, done), its recoveries (backing off, which the grid cannot express) and its
  /// turns on the spot are not. A turn on the spot in a state the agent brought about points
  /// along a path the agent is not on; imitated, it taught run dagger_seed1j to spin on the spot
  /// (1072 of 1500 greedy decisions at 0 m/s and +60 deg/s on a held-out world). On a guided
  /// card (the path is in the agent's map) its turns on the spot while following are advice too.
  bool lastActIsAdvice() const override { return advice_; }
  /// The velocities of the last decision before conversion.
  double lastLinear() const { return linear_; }
  double lastAngular() const { return angular_; }

 private:
  /// The decision as the card's action indices; sets the advice flag (`guided`: the decision is
  /// the card's guide's, whose path the agent sees).
  std::pair<int, int> adopt(const ExplorationEnv& env, const exploration::ExplorerDecision& d,
                            bool guided);

  exploration::FrontierExplorerConfig config_;
  exploration::FrontierExplorer explorer_;
  std::unique_ptr<exploration::PlanningGrid> grid_;
  std::vector<common::LidarPoint> sensor_points_;
  double linear_ = 0.0;
  double angular_ = 0.0;
  bool advice_ = false;
};

}  // namespace lidar_active_slam::learning
