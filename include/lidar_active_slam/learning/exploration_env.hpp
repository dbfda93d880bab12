#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "lidar_active_slam/common/lidar_scan.hpp"
#include "lidar_active_slam/encoding/depth_image_encoder.hpp"
#include "lidar_active_slam/exploration/action_mask.hpp"
#include "lidar_active_slam/exploration/frontier_guide.hpp"
#include "lidar_active_slam/mapping/occupancy_mapper.hpp"
#include "lidar_active_slam/nn/model_card.hpp"
#include "lidar_active_slam/nn/tensor.hpp"
#include "lidar_active_slam/policy/observation_stack.hpp"
#include "lidar_active_slam/sim/environment.hpp"
#include "lidar_active_slam/sim/ground_truth_map.hpp"

namespace lidar_active_slam::learning {

/// The paper's reward (eq. 11-14) with Table I's values.
struct RewardConfig {
  double finish_reward = 30.0;      ///< R_finish, when rho > finish_ratio
  double collision_reward = -30.0;  ///< R_collision
  double finish_ratio = 0.9;        ///< rho that ends the episode as a success
  double lambda1 = 0.5;             ///< weight of R_map (m^2 of newly known explorable area)
  double lambda2 = 0.02;            ///< weight of R_control
  double lambda3 = 1.0;             ///< R_control = v cos(lambda3 v w)
  std::string validate() const;
};

/// Everything ExplorationEnv needs besides the world and the model card; defaults in the struct.
struct ExplorationEnvConfig {
  sim::SimConfig sim = trainingSimConfig();
  mapping::OccupancyMapperConfig mapper = defaultMapperConfig();
  sim::GroundTruthMapConfig ground_truth;  ///< resolution and band are taken from the mapper
  RewardConfig reward;
  int max_steps = 500;       ///< Table I's episode length
  int start_attempts = 200;  ///< random starts tried before reset gives up
  double start_clearance =
      0.45;  ///< m, a random start keeps this from obstacles (body corner 0.42)
  /// The safety action mask's footprint, margin and braking (actionMask()); whether an agent
  /// uses the mask is the model card's `action_mask` (or the agent's override).
  exploration::ActionMaskConfig action_mask;
  /// Whether every step keeps its returns at obstacle height for actionMask(): unset, when the
  /// card asks for the mask (`action_mask: true`); set true where an agent masks a card that does
  /// not (compare_policies --action-mask on), false to save the work.
  std::optional<bool> remember_returns;
  /// The explorer of the guide, for a card with `inputs.map.guide: frontier_path`.
  exploration::FrontierExplorerConfig guide;

  /// Empty when valid, else a sentence naming the bad field and its value.
  std::string validate() const;

  /// The simulator of training: the VLP-16 with one firing per depth-image column (16 x 256 rays,
  /// the depth image's own resolution) instead of 1800; everything else as sim_node.
  static sim::SimConfig trainingSimConfig();
  /// occupancy_node's mapper without the OctoMap (the policy never sees it).
  static mapping::OccupancyMapperConfig defaultMapperConfig();
};

/// Why an episode ended.
enum class EpisodeEnd { kRunning, kCollision, kFinished, kStepLimit };
const char* toString(EpisodeEnd end);

/// What the trainer and the evaluator want to know about a step besides the reward.
struct StepInfo {
  int step = 0;                    ///< steps taken in this episode (1 after the first step)
  double time = 0.0;               ///< s of sim time since the reset
  double explored_ratio = 0.0;     ///< rho: known explorable area / explorable area
  double explored_area = 0.0;      ///< m^2 of known cells inside the explorable area
  double explorable_area = 0.0;    ///< m^2, ground truth
  double entropy = 0.0;            ///< H(m): m^2 of explorable area still unknown (eq. 12)
  double path_length = 0.0;        ///< m driven (ground truth) since the reset
  double commanded_linear = 0.0;   ///< m/s of the chosen action
  double commanded_angular = 0.0;  ///< rad/s
  double linear_velocity = 0.0;    ///< m/s executed at the end of the step
  double angular_velocity = 0.0;   ///< rad/s executed at the end of the step
  double reward_map = 0.0;         ///< R_map = H(m_{t-1}) - H(m_t), m^2
  double reward_control = 0.0;     ///< R_control = v cos(lambda3 v w) of the chosen action
  bool collision = false;
  std::string collided_with;  ///< name of what was hit
  sim::Pose2 pose;            ///< ground truth at the end of the step
};

struct EnvStep {
  double reward = 0.0;
  bool done = false;
  EpisodeEnd end = EpisodeEnd::kRunning;
  StepInfo info;
};

/// Sum of eq. 11: collision first (a run that ends in a collision is no success), then finish,
/// otherwise lambda1 R_map + lambda2 R_control.
double episodeReward(const RewardConfig& config, bool collision, double explored_ratio,
                     double reward_map, double reward_control);
/// R_control of eq. 14.
double controlReward(const RewardConfig& config, double linear, double angular);

/// The paper's environment (section III, IV-A) on the headless simulator: an action goes in, the
/// observation the robot's policy would see, the reward eq. 11-14 and the episode end come out.
/// The observation is built by the code policy_node's inputs come from: DepthImageEncoder
/// (depth_image_node), OccupancyMapper and extractLocalMap (occupancy_node), ObservationStack
/// (policy_node). Deterministic: the same world, seed and actions give bit-identical results.
/// Not thread-safe; distinct instances may run on distinct threads.
class ExplorationEnv {
 public:
  /// Throws std::invalid_argument when the config or the card is unusable.
  ExplorationEnv(const ExplorationEnvConfig& config, const nn::ModelCard& card);

  /// A new episode at a random collision-free pose among the cells reachable from the world's
  /// start (its start, or (0, 0) without one), random heading (paper IV-A). Throws
  /// std::invalid_argument when no free start is found.
  void reset(std::shared_ptr<const sim::World> world, std::uint64_t seed);
  /// A new episode at this pose (std::invalid_argument where the body would overlap something).
  void reset(std::shared_ptr<const sim::World> world, const sim::Pose2& start, std::uint64_t seed);

  /// One 0.1 s control period with the card's linear_actions[linear_index] and
  /// angular_actions[angular_index]. Throws std::out_of_range for a bad index and std::logic_error
  /// after the episode has ended.
  EnvStep step(int linear_index, int angular_index);

  /// The network inputs (channels, height, width) of the card, newest frame in channel 0.
  const nn::Tensor& depthObservation() { return observations_.depth.tensor(); }
  const nn::Tensor& mapObservation() { return observations_.map.tensor(); }

  /// The safety action mask now (linear-major, 1 = allowed): the swept path of every action of
  /// the card against the occupied cells of the grid near the robot and the returns at obstacle
  /// height of the last recent_scans scans, from the speed driven now
  /// (exploration::ActionMasker). Needs the remembered returns (rememberReturns()): where they
  /// are off, a call right after a reset turns them on (the memory then holds what it would have,
  /// the reset's scan), a later one throws std::logic_error.
  std::vector<std::uint8_t> actionMask();
  /// Whether steps keep their returns for the action mask (config().remember_returns, else the
  /// card's action_mask).
  bool remembersReturns() const { return remember_returns_; }
  const exploration::ActionMasker& actionMasker() const { return masker_; }
  /// The guide's explorer decision on the current observation, for a card with a guide (its
  /// path is in the map observation); nullptr for a card without.
  const exploration::ExplorerDecision* guideDecision() const {
    return guide_ ? &guide_->decision() : nullptr;
  }

  const StepInfo& info() const { return info_; }
  bool done() const { return end_ != EpisodeEnd::kRunning; }
  const nn::ModelCard& card() const { return card_; }
  const ExplorationEnvConfig& config() const { return config_; }
  const sim::SimEnvironment& simulator() const { return sim_; }
  const mapping::OccupancyMapper& mapper() const { return *mapper_; }
  const sim::GroundTruthMap& groundTruth() const { return *ground_truth_; }
  /// The last scan, de-skewed: world-frame points (x, y, z), times and rings kept.
  const std::vector<common::LidarPoint>& deskewedScan() const { return deskewed_world_; }
  const encoding::DepthImage& depthImage() const { return depth_image_; }
  const mapping::LocalMap& localMap() const { return local_map_; }

 private:
  struct PoseSample {
    double time;
    sim::Pose2 pose;
  };
  void prepareWorld(const std::shared_ptr<const sim::World>& world, const sim::Pose2& anchor);
  void startEpisode();
  /// One control period: ticks the simulator until the revolution completes, keeping the pose of
  /// every tick for the de-skew.
  common::LidarScan runPeriod(const sim::Twist2& command);
  void observe(const common::LidarScan& scan);
  /// The scan's returns at obstacle height into the action mask's memory.
  void rememberReturns();
  sim::Pose2 poseAt(double time) const;

  ExplorationEnvConfig config_;
  nn::ModelCard card_;
  sim::SimEnvironment sim_;
  std::unique_ptr<mapping::OccupancyMapper> mapper_;
  encoding::DepthImageEncoder encoder_;
  policy::ObservationStack observations_;
  exploration::ActionMasker masker_;
  std::unique_ptr<exploration::FrontierGuide> guide_;  ///< with a card's guide only
  std::vector<float> mask_points_;
  bool remember_returns_ = false;
  std::shared_ptr<const sim::World> world_;
  std::shared_ptr<const sim::GroundTruthMap> ground_truth_;
  std::shared_ptr<const mapping::ExplorableRegion> region_;
  std::vector<std::uint32_t> reachable_cells_;  ///< ground-truth cells a start may be drawn from
  std::vector<PoseSample> tick_poses_;
  std::vector<common::LidarPoint> deskewed_world_;
  common::LidarScan deskewed_sensor_;
  encoding::DepthImage depth_image_;
  mapping::LocalMap local_map_;
  policy::Frame depth_frame_;
  policy::Frame map_frame_;
  StepInfo info_;
  EpisodeEnd end_ = EpisodeEnd::kRunning;
  double unknown_area_ = 0.0;  ///< H(m_{t-1}) in m^2
  double episode_start_time_ = 0.0;
};

}  // namespace lidar_active_slam::learning
