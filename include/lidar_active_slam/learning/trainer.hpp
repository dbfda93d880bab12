#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "lidar_active_slam/learning/dqn_loss.hpp"
#include "lidar_active_slam/learning/exploration_env.hpp"
#include "lidar_active_slam/learning/replay_buffer.hpp"
#include "lidar_active_slam/learning/running_stats.hpp"
#include "lidar_active_slam/learning/trainer_config.hpp"
#include "lidar_active_slam/learning/training_log.hpp"
#include "lidar_active_slam/nn/adam.hpp"
#include "lidar_active_slam/nn/dual_branch_network.hpp"
#include "lidar_active_slam/nn/feature_network.hpp"

namespace lidar_active_slam::learning {

/// A teacher for demonstrations: the action (indices into the card's tables) it would take in
/// the environment's current state. The frontier planner converted to the 9 x 9 grid is one.
class Teacher {
 public:
  virtual ~Teacher() = default;
  virtual void reset(const ExplorationEnv& env) = 0;
  virtual std::pair<int, int> act(ExplorationEnv& env) = 0;
  /// Whether the last act() is advice worth imitating in a state the agent brought about (with
  /// teacher_labels): a teacher that is stuck, recovering or finished says so here.
  virtual bool lastActIsAdvice() const { return true; }
};

/// How one finished episode went (the running figures and the CSV log average these).
struct EpisodeSummary {
  double extrinsic_return = 0.0;
  double explored_area = 0.0;
  double explored_ratio = 0.0;
  int steps = 0;
  bool success = false;
  bool collision = false;
};

/// Seconds spent in each part of training (the profile the README reports).
struct TrainingProfile {
  double env_step = 0.0;       ///< simulator, mapper, encoder, observation stacks
  double act_forward = 0.0;    ///< the actor's Q forward (and RND bonus)
  double teacher = 0.0;        ///< the teacher's decisions (demonstrations and advice)
  double world_reset = 0.0;    ///< world generation and env resets
  double replay = 0.0;         ///< storing frames and transitions, sampling and decoding batches
  double learn_forward = 0.0;  ///< three batched forwards (online s', target s', online s)
  double learn_backward = 0.0;
  double optimiser = 0.0;   ///< Adam and the target sync
  double rnd_update = 0.0;  ///< the RND predictor's forward, backward and step
  double evaluation = 0.0;
  double checkpoint = 0.0;
  double phase_wall = 0.0;  ///< wall time of the act/learn phases (both threads)
};

/// Algorithm 1 on ExplorationEnv: K environments act with the noisy online network (eq. 7 when
/// configured), their n-step transitions go to prioritised replay, the learner minimises eq. 10
/// with double-DQN targets (eq. 9) and syncs the target network every N_t updates; RND (eq. 6)
/// adds an intrinsic reward on the next depth stack. Work goes in phases: the actors step
/// K environments with the weights of the phase start while the learner runs its updates on the
/// replay of the phase start; the new experience joins the replay when both are done. So one and
/// two threads give the same numbers for a seed (two threads: actors on one core, learner on the
/// other).
class Trainer {
 public:
  /// `output` is the run folder (created). Throws std::invalid_argument for a bad config, card or
  /// weights.
  Trainer(const TrainerConfig& config, const std::string& output);
  ~Trainer();

  /// Continues from the checkpoint in `dir` (its checkpoint.safetensors): weights, optimiser,
  /// counters, RND statistics, random streams. The replay buffer starts empty again and fills to
  /// learning_starts before the next update.
  void resume(const std::string& dir);
  /// Makes one teacher per environment; they demonstrate in the episodes that start during the
  /// first demonstration_steps iterations of each run(), a resumed one included (its replay starts
  /// empty, so the demonstrations go into it again), and in demonstration_episode_fraction of the
  /// later ones, and advise on the agent's steps with teacher_labels; without one,
  /// demonstration_steps, demonstration_episode_fraction and teacher_labels are ignored.
  void setTeacherFactory(std::function<std::unique_ptr<Teacher>()> factory);

  /// Trains until config.iterations, until `stop_after_seconds` of wall time (0: no limit) or
  /// until a file named STOP appears in the run folder (it is removed); saves a checkpoint then;
  /// prints the progress line to `progress` every `print_seconds`.
  void run(double stop_after_seconds = 0.0, std::ostream* progress = nullptr,
           double print_seconds = 10.0);

  /// Writes checkpoint.safetensors (everything resume needs) and online.safetensors (weights
  /// that match the card) into the run folder.
  void saveCheckpoint();
  /// Greedy episodes (mean weights, no noise) on held-out seeds; returns their summaries.
  std::vector<EpisodeSummary> evaluate(int episodes);

  long iteration() const { return iteration_; }
  long updates() const { return updates_; }
  long episodes() const { return episodes_; }
  const TrainingProfile& profile() const { return profile_; }
  nn::DualBranchQNetwork& online() { return *online_; }
  const TrainerConfig& config() const { return config_; }
  const PrioritisedReplay& replay() const { return *replay_; }
  /// The profile as "part seconds share" lines.
  std::string profileReport() const;

 private:
  struct Actor;
  struct PendingFrame {
    FrameId id;
    std::vector<float> depth;
    std::vector<float> map;
  };
  struct UpdateStats {
    double loss = 0.0, margin_loss = 0.0, td = 0.0, q = 0.0, rnd_loss = 0.0, grad_norm = 0.0;
  };

  void startEpisode(Actor* actor);
  /// One environment step of `actor` (acting, stepping, frames, n-step, bookkeeping).
  void actorStep(Actor* actor);
  void actPhase(int steps);
  void learnPhase(int updates);
  UpdateStats update();
  double intrinsicBonus(const nn::Tensor& depth_stack, Actor* actor);
  void flushPending();
  void writeLogRow();
  void maybeEvaluate();
  /// `people`: walking people in its corridors (0 for the held-out evaluation worlds).
  std::shared_ptr<const sim::World> trainingWorld(std::uint64_t seed, double size, int people = 0);

  TrainerConfig config_;
  std::string output_;
  nn::ModelCard card_;
  std::unique_ptr<nn::DualBranchQNetwork> online_;
  std::unique_ptr<nn::DualBranchQNetwork> target_;
  std::unique_ptr<nn::DualBranchQNetwork> actor_net_;  // the online weights of the phase start
  std::unique_ptr<nn::Adam> adam_;
  std::unique_ptr<nn::FeatureNetwork> rnd_target_;
  std::unique_ptr<nn::FeatureNetwork> rnd_predictor_;
  std::unique_ptr<nn::FeatureNetwork> rnd_actor_;  // the predictor of the phase start
  std::unique_ptr<nn::Adam> rnd_adam_;
  nn::Tensor obs_mean_, obs_var_, obs_count_;  // RND observation statistics (checkpointed)
  RunningMeanStd obs_stats_;
  std::unique_ptr<IntrinsicRewardNormaliser> intrinsic_norm_;
  std::unique_ptr<PrioritisedReplay> replay_;
  std::vector<std::unique_ptr<Actor>> actors_;
  std::function<std::unique_ptr<Teacher>()> teacher_factory_;
  std::unique_ptr<nn::FeatureNetwork> rnd_target_actor_;  // the fixed target, for the actors
  long phase_steps_ = 0;
  long round_robin_ = 0;
  nn::Tensor batch_depth_, batch_map_, batch_next_depth_, batch_next_map_, rnd_input_;
  nn::Tensor grad_linear_, grad_angular_;
  std::map<std::pair<std::uint64_t, long>, std::shared_ptr<const sim::World>> eval_worlds_;
  double last_log_wall_ = 0.0;
  long last_log_iteration_ = 0, last_log_updates_ = 0;
  double steps_per_second_ = 0.0, updates_per_second_ = 0.0;
  std::mt19937_64 learner_rng_;
  std::mt19937_64 actor_rng_;

  // Experience of the running phase, joined into the replay after it.
  std::vector<PendingFrame> pending_frames_;
  std::vector<Transition> pending_transitions_;
  std::vector<float> pending_observations_;  // RND statistics input
  FrameId next_frame_id_ = 0;

  long iteration_ = 0;
  long updates_ = 0;
  long episodes_ = 0;
  long world_counter_ = 0;
  long iterations_at_start_ = 0;
  std::deque<EpisodeSummary> recent_;
  std::deque<UpdateStats> recent_updates_;
  std::vector<double> recent_intrinsic_;
  TrainingProfile profile_;
  std::chrono::steady_clock::time_point started_;
  long last_log_ = -1, last_eval_ = 0, last_checkpoint_ = 0;
  std::unique_ptr<CsvLog> log_;
  std::unique_ptr<CsvLog> eval_log_;
  std::unique_ptr<ExplorationEnv> eval_env_;
};

/// A path from the config: as given when it exists, else under the source tree.
std::string resolvePath(const std::string& path);

}  // namespace lidar_active_slam::learning
