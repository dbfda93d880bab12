#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lidar_active_slam/exploration/frontier_explorer.hpp"
#include "lidar_active_slam/exploration/planning_grid.hpp"
#include "lidar_active_slam/exploration/run_record.hpp"
#include "lidar_active_slam/lio/lio_estimator.hpp"
#include "lidar_active_slam/mapping/occupancy_mapper.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"

namespace lidar_active_slam::exploration {

/// What a planner sees after one step (one LiDAR revolution) of the headless run.
struct ExplorationStep {
  double time = 0.0;  ///< s since the episode start
  sim::Pose2 pose;    ///< ground truth (what the run is scored by)
  /// The pose the mapper and the planner use: the ground truth, or with the LIO its estimate
  /// (start composed with odom -> base_link; the start until it has one).
  sim::Pose2 estimate;
  sim::Twist2 twist;
  const common::LidarScan* scan = nullptr;  ///< sensor frame
  CellRect changed;                         ///< grid cells this scan may have changed
  bool collision = false;
  std::string collided_with;
};

/// The simulator, the mapper fed with ground-truth poses (or, with a LioConfig, with the
/// LiDAR-inertial odometry's estimate from the simulated VLP-16 and IMU) and the explored-area
/// bookkeeping of the paper's evaluation (rho over the explorable area, always against the
/// ground truth), behind a reset/step shape.
class HeadlessExploration {
 public:
  /// With `lio`, every sweep and the IMU readings before it go through a lio::LioEstimator,
  /// whose pose places the scans in the map and drives the planner; the robot is held still
  /// until the estimator has initialised (it needs init_duration s of rest).
  HeadlessExploration(const sim::SimConfig& sim, const mapping::OccupancyMapperConfig& mapper,
                      const std::optional<lio::LioConfig>& lio = std::nullopt);

  /// Starts an episode. explorable_area > 0 replaces the ground truth's (the explored area then
  /// counts inside the world's bounds). Throws std::invalid_argument for a start in an obstacle.
  void reset(std::shared_ptr<const sim::World> world, const sim::Pose2& start, std::uint64_t seed,
             double explorable_area);
  const ExplorationStep& step(const sim::Twist2& command);

  /// Known area inside the explorable area (or the world's bounds), m^2; computed on demand.
  double exploredArea() const;
  double explorableArea() const { return explorable_area_; }
  const mapping::OccupancyMapper& mapper() const { return *mapper_; }
  const sim::SimEnvironment& sim() const { return sim_; }
  const sim::GroundTruthMap& groundTruth() const { return truth_; }
  const sim::SimConfig& simConfig() const { return sim_config_; }
  bool usesLio() const { return lio_ != nullptr; }
  /// False while the LIO has no pose yet (the robot is held still; the planner is not asked).
  bool localised() const { return localised_; }
  /// The estimator (nullptr without the LIO).
  const lio::LioEstimator* lio() const { return lio_.get(); }
  /// m between the estimate and the ground truth in the plane: now, and the largest this episode.
  double poseError() const { return pose_error_; }
  double poseErrorMax() const { return pose_error_max_; }
  /// Sweeps the LIO tracked (or recovered) this episode.
  std::size_t lioTracked() const { return lio_tracked_; }

 private:
  sim::SimConfig sim_config_;
  mapping::OccupancyMapperConfig mapper_config_;
  sim::SimEnvironment sim_;
  std::unique_ptr<mapping::OccupancyMapper> mapper_;
  sim::GroundTruthMap truth_;
  std::vector<float> weight_;  ///< explorable m^2 per mapper cell of the truth's extent
  std::int32_t weight_x0_ = 0, weight_y0_ = 0;
  int weight_w_ = 0, weight_h_ = 0;
  double explorable_area_ = 0.0;
  sim::Pose2 previous_pose_;  ///< the mapped pose (ground truth or estimate) of the last sweep
  std::unique_ptr<lio::LioEstimator> lio_;
  sim::Pose2 start_;
  bool localised_ = true;
  double pose_error_ = 0.0;
  double pose_error_max_ = 0.0;
  std::size_t lio_tracked_ = 0;
  ExplorationStep last_;
  common::LidarScan scan_;
  std::vector<common::LidarPoint> world_points_;
};

/// A planner under evaluation: one command per step.
class ExplorationAgent {
 public:
  virtual ~ExplorationAgent() = default;
  virtual void reset(const HeadlessExploration& env) = 0;
  virtual sim::Twist2 decide(const HeadlessExploration& env, const ExplorationStep& step) = 0;
  /// True when the agent has nothing left to do (the run may end early).
  virtual bool finished() const { return false; }
};

/// The nearest-frontier explorer on the mapper's grid (the same FrontierExplorer as frontier_node).
class FrontierAgent : public ExplorationAgent {
 public:
  explicit FrontierAgent(const FrontierExplorerConfig& config);
  void reset(const HeadlessExploration& env) override;
  sim::Twist2 decide(const HeadlessExploration& env, const ExplorationStep& step) override;
  bool finished() const override { return explorer_.done(); }
  const FrontierExplorer& explorer() const { return explorer_; }
  /// Where every change of the explorer's state and every note go (nullptr: nowhere; also stderr
  /// when LAS_EXPLORER_DEBUG is set). Not owned.
  void setLog(std::FILE* log) { log_ = log; }
  const PlanningGrid& grid() const { return *grid_; }

 private:
  FrontierExplorerConfig config_;
  FrontierExplorer explorer_;
  std::unique_ptr<PlanningGrid> grid_;
  bool debug_ = false;  ///< LAS_EXPLORER_DEBUG set: every change of state on stderr
  /// LAS_TRACK_DEBUG set: every decision's tracks and the people's true positions on stderr.
  bool track_debug_ = false;
  std::FILE* log_ = nullptr;
  ExplorerState last_state_ = ExplorerState::kIdle;
};

/// One run's outcome (a row of Table III's inputs).
struct EpisodeResult {
  bool success = false;
  double time = 0.0;  ///< s of sim time at the end (time to success when successful)
  double trajectory_length = 0.0;
  double explored_area = 0.0;
  double explorable_area = 0.0;
  double rho = 0.0;
  int collisions = 0;
  std::string hit;    ///< what was hit
  std::string ended;  ///< success | collision | time limit | done (no frontier left)
  double decision_ms_median = 0.0;
  double wall_s = 0.0;
  sim::Pose2 start;
  bool lio = false;               ///< the run was driven by the LIO's estimate
  double pose_error_final = 0.0;  ///< m, LIO estimate against the ground truth at the end
  double pose_error_max = 0.0;    ///< m, the largest over the run
};

struct EpisodeOptions {
  double time_limit = 600.0;       ///< s of sim time
  double success_ratio = 0.9;      ///< rho of success (eq. 11)
  double sample_period = 1.0;      ///< s between explored-area samples in the record
  bool stop_when_finished = true;  ///< end when the agent says it is done
  double progress_period = 50.0;   ///< s of sim time between progress calls
  std::function<void(double time, double rho)> progress;  ///< optional
};

/// Runs one episode to success, collision or the time limit, recording into `record`.
EpisodeResult runEpisode(HeadlessExploration* env, ExplorationAgent* agent,
                         const EpisodeOptions& options, RunRecord* record);

/// A seeded collision-free start on the truth map's free cells (`clearance` m from anything).
sim::Pose2 randomStart(const sim::GroundTruthMap& occupancy_truth, double clearance,
                       std::uint64_t seed);

}  // namespace lidar_active_slam::exploration
