#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lidar_active_slam::learning {

/// Every hyperparameter of the trainer (Algorithm 1), defaults from Table I; where the paper gives
/// a value it stands beside the field, [this project] marks what the paper leaves open. The
/// Table II variants and the efficient variant are YAML files in config/ that override fields.
struct TrainerConfig {
  // Model and run.
  std::string model_card = "models/compact.yaml";  ///< paper: models/paper.yaml (Fig. 2)
  std::string initial_weights;  ///< safetensors to start from; empty: seeded initialisation
  unsigned long seed = 1;       ///< the run's seed (networks, noise, worlds, sampling)
  long iterations = 400000;     ///< environment steps t of Algorithm 1 (Table I: 400k)
  int episode_steps = 500;      ///< steps before an episode is cut off (Table I: 500)

  // Q learning (eq. 9, 10).
  int batch_size = 64;              ///< Table I: 64
  double gamma = 0.99;              ///< Table I: 0.99
  double learning_rate = 1e-4;      ///< Adam (Table I: 1e-4)
  double adam_beta1 = 0.9;          ///< [this project] Adam's usual
  double adam_beta2 = 0.999;        ///< [this project]
  double adam_epsilon = 1.5e-4;     ///< [this project] Rainbow's (lr 6.25e-5, eps 1.5e-4) scale
  double loss_alpha1 = 0.4;         ///< eq. 10, linear branch (paper: 0.4)
  double loss_alpha2 = 0.4;         ///< eq. 10, angular branch (paper: 0.4)
  double loss_alpha3 = 0.2;         ///< eq. 10, branch agreement (paper: 0.2)
  long target_sync_updates = 1000;  ///< N_t, updates between target syncs [paper: not given]
  double gradient_clip = 10.0;      ///< global L2 norm clip, 0 = off [this project]
  int n_step = 1;                   ///< paper: 1 (plain TD); the efficient variant uses 3
  int steps_per_update = 1;         ///< env steps per learner update (paper: 1)
  long learning_starts = 1000;      ///< transitions before the first update (Algorithm 1's M)

  // Prioritised replay (eq. 8).
  long replay_capacity = 100000;  ///< transitions [paper: not given]
  double per_alpha = 0.6;         ///< a (Table I: 0.6)
  double per_beta = 0.4;          ///< b (Table I: 0.4)
  double per_beta_final = 0.4;    ///< b at the end of training, linear (paper: no annealing)
  double per_epsilon = 1e-3;      ///< e of p = |delta| + e [paper: not given]

  // Acting.
  bool noisy_acting = true;       ///< NoisyNet exploration (paper: yes)
  bool beta_consistency = false;  ///< eq. 7 while acting (Table II "+ beta")
  double beta_start = 0.001;      ///< paper: 0.001
  double beta_end = 0.05;         ///< paper: 0.05
  long beta_iterations = 200000;  ///< paper: 2e5
  int environments = 1;           ///< K environments stepped in turn [this project]
  int threads = 1;  ///< 1 or 2 (actors and learner in parallel); the same numbers either way
  int phase_updates =
      1;  ///< updates per act/learn phase; acting weights lag by up to this (paper: 1)
  int episodes_per_world = 4;  ///< episodes (new random starts) in one world before a new one
  /// [this project] People walking loops in the corridors of a training world (sim::Pedestrians):
  /// each world gets seed % (pedestrians + 1) of them, so 0 .. pedestrians in turn; 0: none
  /// (paper). The held-out evaluation worlds stay without people.
  int pedestrians = 0;

  // RND (eq. 6).
  bool rnd = false;                   ///< intrinsic reward (Table II "-RND")
  double rnd_weight = 1.0;            ///< weight of the normalised bonus against extrinsic reward
  double rnd_learning_rate = 1e-4;    ///< Adam of the predictor [paper: not given]
  int rnd_features = 128;             ///< output width of target and predictor [this project]
  double rnd_observation_clip = 5.0;  ///< normalised observations clipped to +- this (Burda)

  // Demonstrations (DQfD-style, [this project]).
  long demonstration_steps = 0;  ///< teacher (frontier planner) steps put into replay first
  double margin = 0.8;           ///< large-margin l(a_E, a) of DQfD
  double margin_weight = 1.0;    ///< weight of the margin loss on demonstration samples
  double demonstration_priority_bonus = 1.0;  ///< added to |delta| of demonstrations (DQfD e_d)
  /// After the first demonstration_steps: the chance that an episode is the teacher's again (so
  /// demonstrations stay in the replay as the agent's experience overwrites the first ones).
  double demonstration_episode_fraction = 0.0;
  /// DAgger: the teacher also advises on every step the agent takes (its action in the agent's
  /// state), and the margin loss pulls the agent towards that advice; the agent still acts.
  bool teacher_labels = false;

  // Worlds: a curriculum of procedural world sizes, by iteration [this project].
  std::vector<double> curriculum_world_sizes = {20.0};  ///< m across (15 .. 400)
  std::vector<long> curriculum_until = {};  ///< iteration where each size but the last ends

  // Bookkeeping.
  long evaluation_interval = 2000;         ///< iterations between evaluations (issue: 2000)
  int evaluation_episodes = 5;             ///< held-out procedural seeds per evaluation (issue: 5)
  unsigned long evaluation_seed = 900000;  ///< first held-out seed (training seeds stay below)
  long checkpoint_interval = 2000;         ///< iterations between checkpoints
  long log_interval = 100;                 ///< iterations between CSV rows

  /// Empty, or a sentence naming the first bad field and its value.
  std::string validate() const;
  /// The world size for an iteration.
  double worldSize(long iteration) const;
  /// The people of the training world with this seed: seed % (pedestrians + 1).
  int peopleInWorld(std::uint64_t world_seed) const;
};

/// Reads a YAML file of overrides into a default TrainerConfig; throws std::invalid_argument naming
/// the file and the key for an unknown key, a value of the wrong type or a config that does not
/// validate.
TrainerConfig loadTrainerConfig(const std::string& path);
TrainerConfig parseTrainerConfig(const std::string& yaml, const std::string& source);
/// The config as YAML (every field), for the run folder.
std::string toYaml(const TrainerConfig& config);

}  // namespace lidar_active_slam::learning
