#include "lidar_active_slam/learning/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "lidar_active_slam/nn/checkpoint.hpp"
#include "lidar_active_slam/policy/beta_consistency.hpp"
#include "lidar_active_slam/sim/training_world.hpp"

namespace lidar_active_slam::learning {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Adds the time of a scope to a profile entry.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* sink) : sink_(sink), start_(Clock::now()) {}
  ~ScopedTimer() { *sink_ += secondsSince(start_); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* sink_;
  Clock::time_point start_;
};

void copyQ(const nn::BatchQValues& from, BranchQ* to) {
  to->batch = from.batch;
  to->linear_actions = from.linear.dim(1);
  to->angular_actions = from.angular.dim(1);
  to->linear.assign(from.linear.data(), from.linear.data() + from.linear.size());
  to->angular.assign(from.angular.data(), from.angular.data() + from.angular.size());
}

void fillTensor(nn::Tensor* t, std::vector<int> shape, const std::vector<float>& values) {
  t->reshape(std::move(shape));
  std::memcpy(t->data(), values.data(), values.size() * sizeof(float));
}

std::string rngState(const std::mt19937_64& rng) {
  std::ostringstream out;
  out << rng;
  return out.str();
}

void restoreRng(const std::string& text, std::mt19937_64* rng) {
  std::istringstream in(text);
  in >> *rng;
  if (!in) throw std::invalid_argument("checkpoint: a random stream state does not parse");
}

// Training world seeds stay below evaluation_seed; evaluation uses evaluation_seed + i.
std::uint64_t trainingSeed(const TrainerConfig& c, long counter) {
  const std::uint64_t span = std::max<std::uint64_t>(1, c.evaluation_seed - 1);
  return 1 + (c.seed * 7919ULL + static_cast<std::uint64_t>(counter) * 104729ULL) % span;
}

}  // namespace

std::string resolvePath(const std::string& path) {
  if (path.empty() || std::filesystem::exists(path)) return path;
#ifdef LAS_SOURCE_DIR
  const std::filesystem::path in_source = std::filesystem::path(LAS_SOURCE_DIR) / path;
  if (std::filesystem::exists(in_source)) return in_source.string();
#endif
  return path;
}

struct Trainer::Actor {
  std::size_t index = 0;
  std::unique_ptr<ExplorationEnv> env;
  std::shared_ptr<const sim::World> world;
  int world_episodes = 0;
  FrameIdStack stack;
  NStepAccumulator nstep{1, 0.99};
  int previous_angular = -1;
  EpisodeSummary episode;
  std::unique_ptr<Teacher> teacher;
  bool demonstrating = false;
};

Trainer::Trainer(const TrainerConfig& config, const std::string& output)
    : config_(config),
      output_(output),
      learner_rng_(config.seed * 2 + 1),
      actor_rng_(config.seed * 2 + 2) {
  const std::string error = config_.validate();
  if (!error.empty()) throw std::invalid_argument("trainer config: " + error);
  std::filesystem::create_directories(output_);
  card_ = nn::ModelCard::fromFile(resolvePath(config_.model_card));
  online_ = std::make_unique<nn::DualBranchQNetwork>(card_);
  if (config_.initial_weights.empty()) {
    online_->initialise(config_.seed);
  } else {
    online_->loadWeights(resolvePath(config_.initial_weights));
  }
  online_->setNoisy(config_.noisy_acting);
  target_ = std::make_unique<nn::DualBranchQNetwork>(*online_);
  actor_net_ = std::make_unique<nn::DualBranchQNetwork>(*online_);
  nn::AdamConfig adam;
  adam.learning_rate = config_.learning_rate;
  adam.beta1 = config_.adam_beta1;
  adam.beta2 = config_.adam_beta2;
  adam.epsilon = config_.adam_epsilon;
  adam.max_gradient_norm = config_.gradient_clip;
  adam_ = std::make_unique<nn::Adam>(adam);
  adam_->addGroup({"online", online_->parameters(), 0.0});

  const std::size_t depth_values = static_cast<std::size_t>(card_.depth_input.channels) *
                                   card_.depth_input.height * card_.depth_input.width;
  if (config_.rnd) {
    const nn::ModelCard rnd_card = nn::ModelCard::fromFile(resolvePath("models/rnd.yaml"));
    rnd_target_ = std::make_unique<nn::FeatureNetwork>(rnd_card);
    rnd_target_->initialise(config_.seed * 31 + 7);
    rnd_predictor_ = std::make_unique<nn::FeatureNetwork>(rnd_card);
    rnd_predictor_->initialise(config_.seed * 31 + 8);
    rnd_actor_ = std::make_unique<nn::FeatureNetwork>(*rnd_predictor_);
    rnd_target_actor_ = std::make_unique<nn::FeatureNetwork>(*rnd_target_);
    nn::AdamConfig rnd_adam = adam;
    rnd_adam.learning_rate = config_.rnd_learning_rate;
    rnd_adam_ = std::make_unique<nn::Adam>(rnd_adam);
    rnd_adam_->addGroup({"rnd", rnd_predictor_->parameters(), 0.0});
    obs_stats_ = RunningMeanStd(depth_values);
    intrinsic_norm_ = std::make_unique<IntrinsicRewardNormaliser>(
        static_cast<std::size_t>(config_.environments), config_.gamma);
  }

  FrameShape shape;
  shape.depth_height = card_.depth_input.height;
  shape.depth_width = card_.depth_input.width;
  shape.map_height = card_.map_input.height;
  shape.map_width = card_.map_input.width;
  shape.depth_min = static_cast<float>(card_.depth_input.normalisation.clamp_min);
  shape.depth_max = static_cast<float>(card_.depth_input.normalisation.clamp_max);
  shape.map_min = static_cast<float>(card_.map_input.normalisation.clamp_min);
  shape.map_max = static_cast<float>(card_.map_input.normalisation.clamp_max);
  replay_ =
      std::make_unique<PrioritisedReplay>(shape, static_cast<std::size_t>(config_.replay_capacity),
                                          config_.per_alpha, config_.per_epsilon);

  ExplorationEnvConfig env_config;
  env_config.max_steps = config_.episode_steps;
  for (int k = 0; k < config_.environments; ++k) {
    auto actor = std::make_unique<Actor>();
    actor->index = static_cast<std::size_t>(k);
    actor->env = std::make_unique<ExplorationEnv>(env_config, card_);
    actor->nstep = NStepAccumulator(config_.n_step, config_.gamma);
    actors_.push_back(std::move(actor));
  }
  eval_env_ = std::make_unique<ExplorationEnv>(env_config, card_);
  std::ofstream(std::filesystem::path(output_) / "config.yaml") << toYaml(config_);
}

Trainer::~Trainer() = default;

void Trainer::setTeacherFactory(std::function<std::unique_ptr<Teacher>()> factory) {
  teacher_factory_ = std::move(factory);
  for (auto& actor : actors_) actor->teacher = teacher_factory_ ? teacher_factory_() : nullptr;
}

std::shared_ptr<const sim::World> Trainer::trainingWorld(std::uint64_t seed, double size,
                                                         int people) {
  // The paper's kind of training place (Fig. 3) at the curriculum's size, both sides.
  sim::TrainingWorldConfig world = sim::trainingWorldConfig(seed, size, size);
  world.pedestrians = people;
  return std::make_shared<const sim::World>(sim::generateTrainingWorld(world));
}

void Trainer::startEpisode(Actor* actor) {
  ScopedTimer timer(&profile_.world_reset);
  const long iteration = iteration_ + phase_steps_;
  if (!actor->world || actor->world_episodes >= config_.episodes_per_world) {
    const std::uint64_t seed = trainingSeed(config_, world_counter_++);
    actor->world = trainingWorld(seed, config_.worldSize(iteration), config_.peopleInWorld(seed));
    actor->world_episodes = 0;
  }
  ++actor->world_episodes;
  actor->env->reset(actor->world, trainingSeed(config_, world_counter_++) ^ 0x5DEECE66DULL);
  actor->stack.clear();
  actor->nstep.clear();
  actor->previous_angular = -1;
  actor->episode = EpisodeSummary{};
  // The first demonstration_steps iterations of this run(): a resumed run, whose replay starts
  // empty, is seeded with demonstrations again.
  actor->demonstrating =
      actor->teacher && iteration - iterations_at_start_ < config_.demonstration_steps;
  if (actor->teacher && !actor->demonstrating && config_.demonstration_episode_fraction > 0.0) {
    actor->demonstrating = std::uniform_real_distribution<double>(0.0, 1.0)(actor_rng_) <
                           config_.demonstration_episode_fraction;
  }
  if (actor->demonstrating || (actor->teacher && config_.teacher_labels)) {
    actor->teacher->reset(*actor->env);
  }
  PendingFrame frame{next_frame_id_++, {}, {}};
  const nn::Tensor& d = actor->env->depthObservation();
  const nn::Tensor& m = actor->env->mapObservation();
  frame.depth.assign(d.data(), d.data() + replay_->shape().depthSize());
  frame.map.assign(m.data(), m.data() + replay_->shape().mapSize());
  actor->stack.push(frame.id);
  pending_frames_.push_back(std::move(frame));
}

double Trainer::intrinsicBonus(const nn::Tensor& depth_stack, Actor* actor) {
  pending_observations_.insert(pending_observations_.end(), depth_stack.data(),
                               depth_stack.data() + depth_stack.size());
  nn::Tensor x(depth_stack);
  obs_stats_.normalise(x.data(), 1, static_cast<float>(config_.rnd_observation_clip));
  const nn::Tensor prediction = rnd_actor_->forward(x);
  const nn::Tensor& target = rnd_target_actor_->forward(x);
  double sum = 0.0;
  for (std::size_t i = 0; i < target.size(); ++i) {
    const double e = static_cast<double>(prediction[i]) - target[i];
    sum += e * e;
  }
  const double raw = sum / static_cast<double>(target.size());
  recent_intrinsic_.push_back(raw);
  return intrinsic_norm_->normalise(actor->index, raw);
}

void Trainer::actorStep(Actor* actor) {
  ExplorationEnv& env = *actor->env;
  const long iteration = iteration_ + phase_steps_;
  int a1 = 0;
  int a2 = 0;
  std::pair<int, int> advice{-1, -1};
  if (actor->demonstrating) {
    ScopedTimer timer(&profile_.teacher);
    std::tie(a1, a2) = actor->teacher->act(env);
  } else if (actor->teacher && config_.teacher_labels) {
    ScopedTimer timer(&profile_.teacher);
    advice = actor->teacher->act(env);
    if (!actor->teacher->lastActIsAdvice()) advice = {-1, -1};
  }
  if (!actor->demonstrating) {
    ScopedTimer timer(&profile_.act_forward);
    if (config_.noisy_acting) actor_net_->resampleNoise(actor_rng_);
    const nn::QValues& q = actor_net_->forward(env.depthObservation(), env.mapObservation());
    // beta 0 is plain argmax (a kept turn needs a positive margin).
    const double beta = config_.beta_consistency
                            ? policy::betaSchedule(iteration, config_.beta_start, config_.beta_end,
                                                   config_.beta_iterations)
                            : 0.0;
    const policy::ActionChoice choice = policy::selectAction(
        q.linear, q.angular, config_.beta_consistency ? actor->previous_angular : -1, beta,
        env.card().action_mask ? env.actionMask() : std::vector<std::uint8_t>{},
        env.actionMasker().stopLinear(), env.actionMasker().stopAngular(), env.card().anti_stall);
    a1 = choice.linear;
    a2 = choice.angular;
  }
  actor->previous_angular = a2;
  const StackIds state = actor->stack.ids();
  EnvStep result;
  {
    ScopedTimer timer(&profile_.env_step);
    result = env.step(a1, a2);
  }
  PendingFrame frame{next_frame_id_++, {}, {}};
  const nn::Tensor& d = env.depthObservation();
  const nn::Tensor& m = env.mapObservation();
  frame.depth.assign(d.data(), d.data() + replay_->shape().depthSize());
  frame.map.assign(m.data(), m.data() + replay_->shape().mapSize());
  actor->stack.push(frame.id);
  pending_frames_.push_back(std::move(frame));
  double reward = result.reward;
  if (config_.rnd) {
    ScopedTimer timer(&profile_.act_forward);
    reward += config_.rnd_weight * intrinsicBonus(d, actor);
  }
  const bool terminal = result.end == EpisodeEnd::kCollision || result.end == EpisodeEnd::kFinished;
  const bool episode_end = result.done || result.info.step >= config_.episode_steps;
  std::vector<Transition> out =
      actor->nstep.push(state, a1, a2, reward, actor->stack.ids(), terminal, episode_end,
                        actor->demonstrating, advice);
  pending_transitions_.insert(pending_transitions_.end(), out.begin(), out.end());
  ++phase_steps_;

  EpisodeSummary& e = actor->episode;
  e.extrinsic_return += result.reward;
  e.explored_area = result.info.explored_area;
  e.explored_ratio = result.info.explored_ratio;
  e.steps = result.info.step;
  e.success = result.end == EpisodeEnd::kFinished;
  e.collision = result.end == EpisodeEnd::kCollision;
  if (episode_end) {
    recent_.push_back(e);
    while (recent_.size() > 20) recent_.pop_front();
    ++episodes_;
    if (config_.rnd) intrinsic_norm_->endEpisode(actor->index);
    startEpisode(actor);
  }
}

void Trainer::actPhase(int steps) {
  for (int s = 0; s < steps; ++s) {
    Actor* actor = actors_[static_cast<std::size_t>(round_robin_ % config_.environments)].get();
    ++round_robin_;
    actorStep(actor);
  }
}

Trainer::UpdateStats Trainer::update() {
  const int batch_size = config_.batch_size;
  const double progress =
      std::min(1.0, static_cast<double>(iteration_) / static_cast<double>(config_.iterations));
  const double per_beta = config_.per_beta + (config_.per_beta_final - config_.per_beta) * progress;
  ReplayBatch batch;
  {
    ScopedTimer timer(&profile_.replay);
    batch = replay_->sample(static_cast<std::size_t>(batch_size), per_beta, learner_rng_);
    const nn::InputSpec& di = card_.depth_input;
    const nn::InputSpec& mi = card_.map_input;
    fillTensor(&batch_depth_, {batch_size, di.channels, di.height, di.width}, batch.depth);
    fillTensor(&batch_next_depth_, {batch_size, di.channels, di.height, di.width},
               batch.next_depth);
    fillTensor(&batch_map_, {batch_size, mi.channels, mi.height, mi.width}, batch.map);
    fillTensor(&batch_next_map_, {batch_size, mi.channels, mi.height, mi.width}, batch.next_map);
  }
  BranchQ online_next, target_next, online;
  {
    ScopedTimer timer(&profile_.learn_forward);
    // Eq. 9: fresh noise eps for the online network, eps- for the target network.
    if (config_.noisy_acting) {
      online_->resampleNoise(learner_rng_);
      target_->resampleNoise(learner_rng_);
    }
    copyQ(online_->forwardBatch(batch_next_depth_, batch_next_map_), &online_next);
    copyQ(target_->forwardBatch(batch_next_depth_, batch_next_map_), &target_next);
    copyQ(online_->forwardBatch(batch_depth_, batch_map_), &online);  // last: backward uses it
  }
  DqnLossWeights weights;
  weights.alpha1 = config_.loss_alpha1;
  weights.alpha2 = config_.loss_alpha2;
  weights.alpha3 = config_.loss_alpha3;
  weights.margin = config_.margin;
  weights.margin_weight = config_.margin_weight;
  const DqnTargetsInput input{&batch.linear_action, &batch.angular_action, &batch.reward,
                              &batch.discount,      &batch.weights,        &batch.demonstration,
                              &batch.expert_linear, &batch.expert_angular};
  const DqnLossResult loss = doubleDqnLoss(online, online_next, target_next, input, weights);
  UpdateStats stats;
  {
    ScopedTimer timer(&profile_.learn_backward);
    fillTensor(&grad_linear_, {batch_size, online.linear_actions}, loss.gradient.linear);
    fillTensor(&grad_angular_, {batch_size, online.angular_actions}, loss.gradient.angular);
    adam_->zeroGradients();
    online_->backward(grad_linear_, grad_angular_);
  }
  {
    ScopedTimer timer(&profile_.optimiser);
    stats.grad_norm = adam_->step();
    ++updates_;
    if (updates_ % config_.target_sync_updates == 0) target_->copyWeightsFrom(*online_);
  }
  {
    ScopedTimer timer(&profile_.replay);
    std::vector<float> priorities = loss.td;
    for (std::size_t k = 0; k < priorities.size(); ++k) {
      if (batch.demonstration[k] != 0) {
        priorities[k] += static_cast<float>(config_.demonstration_priority_bonus);
      }
    }
    replay_->updatePriorities(batch.indices, priorities);
  }
  stats.loss = loss.loss;
  stats.margin_loss = loss.margin_loss;
  double td = 0.0, q = 0.0;
  for (int k = 0; k < batch_size; ++k) {
    td += loss.td[static_cast<std::size_t>(k)];
    q += online.linear[static_cast<std::size_t>(k * online.linear_actions +
                                                batch.linear_action[static_cast<std::size_t>(k)])];
  }
  stats.td = td / batch_size;
  stats.q = q / batch_size;
  if (config_.rnd) {
    ScopedTimer timer(&profile_.rnd_update);
    // Eq. 6 on the next depth stacks, normalised as the actors normalise them.
    rnd_input_ = batch_next_depth_;
    obs_stats_.normalise(rnd_input_.data(), static_cast<std::size_t>(batch_size),
                         static_cast<float>(config_.rnd_observation_clip));
    const nn::Tensor& p = rnd_predictor_->forwardBatch(rnd_input_);
    const std::vector<float> prediction(p.data(), p.data() + p.size());
    const nn::Tensor& t = rnd_target_->forwardBatch(rnd_input_);
    const std::vector<float> target(t.data(), t.data() + t.size());
    std::vector<float> gradient, per_sample;
    stats.rnd_loss = rndLoss(prediction, target, batch_size, &gradient, &per_sample);
    nn::Tensor g({batch_size, static_cast<int>(prediction.size() / batch_size)});
    std::memcpy(g.data(), gradient.data(), gradient.size() * sizeof(float));
    rnd_adam_->zeroGradients();
    rnd_predictor_->backward(g);
    rnd_adam_->step();
  }
  return stats;
}

void Trainer::learnPhase(int updates) {
  for (int u = 0; u < updates; ++u) {
    recent_updates_.push_back(update());
    while (recent_updates_.size() > 200) recent_updates_.pop_front();
  }
}

void Trainer::flushPending() {
  ScopedTimer timer(&profile_.replay);
  for (const PendingFrame& f : pending_frames_) {
    const FrameId id = replay_->addFrames(f.depth.data(), f.map.data());
    if (id != f.id) throw std::logic_error("trainer: frame ids out of step");
  }
  for (const Transition& t : pending_transitions_) replay_->add(t);
  if (config_.rnd && !pending_observations_.empty()) {
    obs_stats_.update(pending_observations_.data(),
                      pending_observations_.size() / obs_stats_.dimension());
  }
  pending_frames_.clear();
  pending_transitions_.clear();
  pending_observations_.clear();
  iteration_ += phase_steps_;
  phase_steps_ = 0;
}

std::vector<EpisodeSummary> Trainer::evaluate(int episodes) {
  ScopedTimer timer(&profile_.evaluation);
  actor_net_->copyWeightsFrom(*online_);
  actor_net_->setNoisy(false);
  std::vector<EpisodeSummary> out;
  const double size = config_.worldSize(iteration_);
  const long size_key = std::lround(size * 10.0);
  for (int i = 0; i < episodes; ++i) {
    const std::uint64_t seed = config_.evaluation_seed + static_cast<std::uint64_t>(i);
    auto& world = eval_worlds_[{seed, size_key}];
    if (!world) world = trainingWorld(seed, size);
    eval_env_->reset(world, seed);
    EpisodeSummary e;
    int previous = -1;
    while (!eval_env_->done()) {
      const nn::QValues& q =
          actor_net_->forward(eval_env_->depthObservation(), eval_env_->mapObservation());
      const policy::ActionChoice choice = policy::selectAction(
          q.linear, q.angular, config_.beta_consistency ? previous : -1,
          config_.beta_consistency ? config_.beta_end : 0.0,
          eval_env_->card().action_mask ? eval_env_->actionMask() : std::vector<std::uint8_t>{},
          eval_env_->actionMasker().stopLinear(), eval_env_->actionMasker().stopAngular(),
          eval_env_->card().anti_stall);
      const int a1 = choice.linear;
      const int a2 = choice.angular;
      previous = a2;
      const EnvStep r = eval_env_->step(a1, a2);
      e.extrinsic_return += r.reward;
      e.explored_area = r.info.explored_area;
      e.explored_ratio = r.info.explored_ratio;
      e.steps = r.info.step;
      e.success = r.end == EpisodeEnd::kFinished;
      e.collision = r.end == EpisodeEnd::kCollision;
      if (r.info.step >= config_.episode_steps) break;
    }
    out.push_back(e);
  }
  actor_net_->setNoisy(config_.noisy_acting);
  return out;
}

void Trainer::maybeEvaluate() {
  if (config_.evaluation_episodes == 0 || iteration_ - last_eval_ < config_.evaluation_interval) {
    return;
  }
  last_eval_ = iteration_;
  const std::vector<EpisodeSummary> results = evaluate(config_.evaluation_episodes);
  double ret = 0, area = 0, ratio = 0, success = 0, collision = 0, steps = 0;
  for (const EpisodeSummary& e : results) {
    ret += e.extrinsic_return;
    area += e.explored_area;
    ratio += e.explored_ratio;
    success += e.success ? 1 : 0;
    collision += e.collision ? 1 : 0;
    steps += e.steps;
  }
  const double n = static_cast<double>(results.size());
  if (!eval_log_) {
    eval_log_ = std::make_unique<CsvLog>(
        (std::filesystem::path(output_) / "evaluation.csv").string(),
        std::vector<std::string>{"iteration", "world_size", "episodes", "eval_return",
                                 "eval_explored_area", "eval_explored_ratio", "eval_success",
                                 "eval_collision", "eval_steps"});
  }
  eval_log_->write({static_cast<double>(iteration_), config_.worldSize(iteration_), n, ret / n,
                    area / n, ratio / n, success / n, collision / n, steps / n});
}

void Trainer::writeLogRow() {
  if (!log_) {
    log_ = std::make_unique<CsvLog>((std::filesystem::path(output_) / "training.csv").string(),
                                    std::vector<std::string>{"iteration",
                                                             "updates",
                                                             "episodes",
                                                             "wall_seconds",
                                                             "steps_per_second",
                                                             "updates_per_second",
                                                             "loss",
                                                             "margin_loss",
                                                             "td_error",
                                                             "q_mean",
                                                             "grad_norm",
                                                             "rnd_loss",
                                                             "intrinsic_bonus",
                                                             "avg_return",
                                                             "avg_explored_area",
                                                             "avg_explored_ratio",
                                                             "success_rate",
                                                             "collision_rate",
                                                             "beta",
                                                             "per_beta",
                                                             "replay_size",
                                                             "world_size"});
  }
  const double wall = secondsSince(started_);
  const double dt = wall - last_log_wall_;
  if (dt > 0.0) {
    steps_per_second_ = static_cast<double>(iteration_ - last_log_iteration_) / dt;
    updates_per_second_ = static_cast<double>(updates_ - last_log_updates_) / dt;
  }
  last_log_wall_ = wall;
  last_log_iteration_ = iteration_;
  last_log_updates_ = updates_;
  UpdateStats u;
  for (const UpdateStats& s : recent_updates_) {
    u.loss += s.loss;
    u.margin_loss += s.margin_loss;
    u.td += s.td;
    u.q += s.q;
    u.grad_norm += s.grad_norm;
    u.rnd_loss += s.rnd_loss;
  }
  const double nu = std::max<double>(1.0, static_cast<double>(recent_updates_.size()));
  EpisodeSummary e;
  double success = 0.0, collision = 0.0;
  for (const EpisodeSummary& s : recent_) {
    e.extrinsic_return += s.extrinsic_return;
    e.explored_area += s.explored_area;
    e.explored_ratio += s.explored_ratio;
    success += s.success ? 1 : 0;
    collision += s.collision ? 1 : 0;
  }
  const double ne = recent_.empty() ? std::nan("") : static_cast<double>(recent_.size());
  double intrinsic = 0.0;
  for (double b : recent_intrinsic_) intrinsic += b;
  intrinsic =
      recent_intrinsic_.empty() ? 0.0 : intrinsic / static_cast<double>(recent_intrinsic_.size());
  recent_intrinsic_.clear();
  const double progress =
      std::min(1.0, static_cast<double>(iteration_) / static_cast<double>(config_.iterations));
  log_->write({static_cast<double>(iteration_),
               static_cast<double>(updates_),
               static_cast<double>(episodes_),
               wall,
               steps_per_second_,
               updates_per_second_,
               u.loss / nu,
               u.margin_loss / nu,
               u.td / nu,
               u.q / nu,
               u.grad_norm / nu,
               u.rnd_loss / nu,
               intrinsic,
               e.extrinsic_return / ne,
               e.explored_area / ne,
               e.explored_ratio / ne,
               success / ne,
               collision / ne,
               config_.beta_consistency
                   ? policy::betaSchedule(iteration_, config_.beta_start, config_.beta_end,
                                          config_.beta_iterations)
                   : 0.0,
               config_.per_beta + (config_.per_beta_final - config_.per_beta) * progress,
               static_cast<double>(replay_->size()),
               config_.worldSize(iteration_)});
}

void Trainer::run(double stop_after_seconds, std::ostream* progress, double print_seconds) {
  started_ = Clock::now();
  iterations_at_start_ = iteration_;
  last_log_iteration_ = iteration_;
  last_log_updates_ = updates_;
  last_log_wall_ = 0.0;
  for (auto& actor : actors_) {
    if (actor->stack.empty()) startEpisode(actor.get());
  }
  double last_print = -1e9;
  const int steps = config_.phase_updates * config_.steps_per_update;
  while (iteration_ < config_.iterations) {
    actor_net_->copyWeightsFrom(*online_);
    if (config_.rnd) rnd_actor_->copyWeightsFrom(*rnd_predictor_);
    const bool learn = replay_->size() >= static_cast<std::size_t>(config_.learning_starts);
    const Clock::time_point phase_start = Clock::now();
    if (config_.threads == 2 && learn) {
      std::thread actors([this, steps] { actPhase(steps); });
      learnPhase(config_.phase_updates);
      actors.join();
    } else {
      actPhase(steps);
      if (learn) learnPhase(config_.phase_updates);
    }
    profile_.phase_wall += secondsSince(phase_start);
    flushPending();
    if (iteration_ / config_.log_interval != last_log_) {
      last_log_ = iteration_ / config_.log_interval;
      writeLogRow();
    }
    maybeEvaluate();
    if (iteration_ - last_checkpoint_ >= config_.checkpoint_interval) {
      last_checkpoint_ = iteration_;
      saveCheckpoint();
    }
    const double wall = secondsSince(started_);
    if (progress != nullptr && wall - last_print >= print_seconds) {
      last_print = wall;
      ProgressFigures f;
      f.iteration = iteration_;
      f.iterations = config_.iterations;
      f.iterations_at_start = iterations_at_start_;
      f.elapsed_seconds = wall;
      f.episodes = episodes_;
      double r = 0.0, a = 0.0;
      for (const EpisodeSummary& e : recent_) {
        r += e.extrinsic_return;
        a += e.explored_area;
      }
      const double ne = std::max<double>(1.0, static_cast<double>(recent_.size()));
      f.average_reward = r / ne;
      f.explored_area = a / ne;
      double l = 0.0;
      for (const UpdateStats& s : recent_updates_) l += s.loss;
      f.loss = l / std::max<double>(1.0, static_cast<double>(recent_updates_.size()));
      f.steps_per_second = steps_per_second_;
      f.updates_per_second = updates_per_second_;
      *progress << progressLine(f) << '\n' << std::flush;
    }
    if (stop_after_seconds > 0.0 && wall >= stop_after_seconds) break;
    // A file named STOP in the run folder ends the run at the next phase, with a checkpoint.
    const std::filesystem::path stop = std::filesystem::path(output_) / "STOP";
    if (std::filesystem::exists(stop)) {
      std::filesystem::remove(stop);
      break;
    }
  }
  saveCheckpoint();
}

void Trainer::saveCheckpoint() {
  ScopedTimer timer(&profile_.checkpoint);
  nn::Checkpoint ck;
  ck.addParameters("online", online_->parameters());
  ck.addParameters("target", target_->parameters());
  ck.addOptimiser("adam", adam_.get());
  if (config_.rnd) {
    ck.addParameters("rnd_target", rnd_target_->parameters());
    ck.addParameters("rnd_predictor", rnd_predictor_->parameters());
    ck.addOptimiser("rnd_adam", rnd_adam_.get());
    const std::size_t d = obs_stats_.dimension();
    obs_mean_ = nn::Tensor({static_cast<int>(d)});
    obs_var_ = nn::Tensor({static_cast<int>(d)});
    for (std::size_t i = 0; i < d; ++i) {
      obs_mean_[i] = static_cast<float>(obs_stats_.mean()[i]);
      obs_var_[i] = static_cast<float>(obs_stats_.variance()[i]);
    }
    ck.addTensor("rnd_observation_mean", &obs_mean_);
    ck.addTensor("rnd_observation_variance", &obs_var_);
    std::ostringstream s;
    s.precision(17);
    s << obs_stats_.count() << ' ' << intrinsic_norm_->stats().count() << ' '
      << intrinsic_norm_->stats().mean()[0] << ' ' << intrinsic_norm_->stats().variance()[0];
    ck.metadata()["rnd_statistics"] = s.str();
  }
  ck.metadata()["iteration"] = std::to_string(iteration_);
  ck.metadata()["updates"] = std::to_string(updates_);
  ck.metadata()["episodes"] = std::to_string(episodes_);
  ck.metadata()["world_counter"] = std::to_string(world_counter_);
  ck.metadata()["round_robin"] = std::to_string(round_robin_);
  ck.metadata()["learner_rng"] = rngState(learner_rng_);
  ck.metadata()["actor_rng"] = rngState(actor_rng_);
  ck.metadata()["model_card"] = config_.model_card;
  const std::filesystem::path dir(output_);
  const std::string tmp = (dir / "checkpoint.safetensors.tmp").string();
  ck.save(tmp);
  std::filesystem::rename(tmp, dir / "checkpoint.safetensors");
  online_->saveWeights((dir / "online.safetensors.tmp").string());
  std::filesystem::rename(dir / "online.safetensors.tmp", dir / "online.safetensors");
  std::ofstream(dir / "profile.txt") << profileReport();
  // The counters beside the weights: what a resume from committed weights alone needs.
  std::ofstream state(dir / "state.txt");
  for (const char* key : {"iteration", "updates", "episodes", "world_counter", "round_robin"}) {
    state << key << ' ' << ck.metadata()[key] << '\n';
  }
}

void Trainer::resume(const std::string& dir) {
  const std::filesystem::path folder(dir);
  if (!std::filesystem::exists(folder / "checkpoint.safetensors")) {
    // Committed weights only (the full checkpoint is not committed): the online and target
    // networks start from them, the counters from state.txt; Adam's moments and the RND
    // statistics start afresh.
    std::ifstream state(folder / "state.txt");
    if (!std::filesystem::exists(folder / "online.safetensors") || !state) {
      throw std::invalid_argument("resume: " + dir +
                                  " holds neither checkpoint.safetensors nor online.safetensors "
                                  "with state.txt");
    }
    online_->loadWeights((folder / "online.safetensors").string());
    target_->copyWeightsFrom(*online_);
    actor_net_->copyWeightsFrom(*online_);
    std::string key;
    long value = 0;
    while (state >> key >> value) {
      if (key == "iteration") iteration_ = value;
      if (key == "updates") updates_ = value;
      if (key == "episodes") episodes_ = value;
      if (key == "world_counter") world_counter_ = value;
      if (key == "round_robin") round_robin_ = value;
    }
    last_eval_ = iteration_;
    last_checkpoint_ = iteration_;
    last_log_ = iteration_ / config_.log_interval;
    return;
  }
  nn::Checkpoint ck;
  ck.addParameters("online", online_->parameters());
  ck.addParameters("target", target_->parameters());
  ck.addOptimiser("adam", adam_.get());
  const std::size_t d = config_.rnd ? obs_stats_.dimension() : 0;
  if (config_.rnd) {
    ck.addParameters("rnd_target", rnd_target_->parameters());
    ck.addParameters("rnd_predictor", rnd_predictor_->parameters());
    ck.addOptimiser("rnd_adam", rnd_adam_.get());
    obs_mean_ = nn::Tensor({static_cast<int>(d)});
    obs_var_ = nn::Tensor({static_cast<int>(d)});
    ck.addTensor("rnd_observation_mean", &obs_mean_);
    ck.addTensor("rnd_observation_variance", &obs_var_);
  }
  ck.load((std::filesystem::path(dir) / "checkpoint.safetensors").string());
  const auto meta = [&](const char* key) {
    const auto it = ck.metadata().find(key);
    if (it == ck.metadata().end()) {
      throw std::invalid_argument("checkpoint in " + dir + " lacks '" + key + "'");
    }
    return it->second;
  };
  iteration_ = std::stol(meta("iteration"));
  updates_ = std::stol(meta("updates"));
  episodes_ = std::stol(meta("episodes"));
  world_counter_ = std::stol(meta("world_counter"));
  round_robin_ = std::stol(meta("round_robin"));
  restoreRng(meta("learner_rng"), &learner_rng_);
  restoreRng(meta("actor_rng"), &actor_rng_);
  if (config_.rnd) {
    std::istringstream s(meta("rnd_statistics"));
    double obs_count = 0, count = 0, mean = 0, var = 0;
    s >> obs_count >> count >> mean >> var;
    std::vector<double> m(d), v(d);
    for (std::size_t i = 0; i < d; ++i) {
      m[i] = obs_mean_[i];
      v[i] = obs_var_[i];
    }
    obs_stats_.restore(obs_count, m, v);
    intrinsic_norm_->stats().restore(count, {mean}, {var});
    rnd_actor_->copyWeightsFrom(*rnd_predictor_);
  }
  actor_net_->copyWeightsFrom(*online_);
  last_eval_ = iteration_;
  last_checkpoint_ = iteration_;
  last_log_ = iteration_ / config_.log_interval;
}

std::string Trainer::profileReport() const {
  const std::vector<std::pair<const char*, double>> parts = {
      {"env_step", profile_.env_step},
      {"act_forward", profile_.act_forward},
      {"teacher", profile_.teacher},
      {"world_reset", profile_.world_reset},
      {"replay", profile_.replay},
      {"learn_forward", profile_.learn_forward},
      {"learn_backward", profile_.learn_backward},
      {"optimiser", profile_.optimiser},
      {"rnd_update", profile_.rnd_update},
      {"evaluation", profile_.evaluation},
      {"checkpoint", profile_.checkpoint}};
  double total = 0.0;
  for (const auto& p : parts) total += p.second;
  std::ostringstream out;
  out << "# seconds per part (both threads summed; phase wall " << profile_.phase_wall
      << " s), iteration " << iteration_ << ", updates " << updates_ << '\n';
  for (const auto& p : parts) {
    char line[96];
    std::snprintf(line, sizeof(line), "%-15s %10.1f s %6.1f %%\n", p.first, p.second,
                  total > 0.0 ? 100.0 * p.second / total : 0.0);
    out << line;
  }
  return out.str();
}

}  // namespace lidar_active_slam::learning
